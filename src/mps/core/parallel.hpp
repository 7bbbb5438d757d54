#pragma once
/// Thin OpenMP helpers: parallel loops over particle ranges (cut at the threads' measured shares,
/// load_balance.hpp) and the thread count of a run.
#include <omp.h>

#include <algorithm>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "mps/core/load_balance.hpp"
#include "mps/core/types.hpp"

namespace mps {

/// Number of threads the parallel loops use.
inline int thread_count() {
  return omp_get_max_threads();
}

/// Sets the number of threads of every later parallel loop (and of Eigen, which reads the same OpenMP
/// setting).
inline void set_thread_count(int n) {
  omp_set_num_threads(std::max(1, n));
}

/// The range [begin, end) of [0, n) that thread t of `threads` gets from schedule(static) (GCC's split: the
/// first n % threads threads take one item more), so that a hand-cut loop keeps the items of the others.
inline std::pair<Index, Index> static_chunk(Index n, int t, int threads) {
  return LoadBalance::static_split(n, t, threads);
}

/// Calls f(begin, end, t) once in each thread t of a parallel region, with its contiguous range of [0, n)
/// (ranges in thread order) at the thread's share of `balance`, which it times; returns the number of threads
/// the region had. Called from serial code only (from inside a region, one call does all of [0, n)).
template <class F>
int parallel_chunks(LoadBalance& balance, Index n, F&& f) {
  if (omp_in_parallel()) {  // inside a region already: one thread does all, and the shares stay untouched
    f(0, n, 0);
    return 1;
  }
  balance.prepare(thread_count());
  int threads = 1;
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), count = omp_get_num_threads();
#pragma omp single nowait
    threads = count;
    const auto [begin, end] = balance.chunk(n, t, count);
    BusyTimer timer(balance, t, count > 1);
    f(begin, end, t);
  }
  return threads;
}

/// The same with the shares of this call site (one LoadBalance per type of f: every lambda is a site).
template <class F>
int parallel_chunks(Index n, F&& f) {
  static LoadBalance balance;
  return parallel_chunks(balance, n, std::forward<F>(f));
}

/// Calls f(i) for i in [0, n), each thread on a contiguous range at its share of this loop (particles of a
/// thread stay contiguous in memory and mostly the same from one run of the loop to the next).
template <class F>
void parallel_for(Index n, F&& f) {
  parallel_chunks(n, [&](Index begin, Index end, int) {
    for (Index i = begin; i < end; ++i) f(i);
  });
}

/// Sum over i in [0, n) of the integers f(i) (exact in any order; floating-point sums go through
/// `ordered_sum`, whose bits do not depend on the split).
template <class T, class F>
T parallel_sum(Index n, F&& f) {
  static_assert(std::is_integral_v<T>, "floating-point sums must not depend on the split: use ordered_sum");
  std::vector<T> part(thread_count(), T{});
  const int threads = parallel_chunks(n, [&](Index begin, Index end, int t) {
    T s{};
    for (Index i = begin; i < end; ++i) s += f(i);
    part[t] = s;
  });
  T total{};
  for (int t = 0; t < threads; ++t) total += part[t];
  return total;
}

/// Maximum over i in [0, n) of f(i), or `init` when n is 0.
template <class T, class F>
T parallel_max(Index n, T init, F&& f) {
  std::vector<T> part(thread_count(), init);
  const int threads = parallel_chunks(n, [&](Index begin, Index end, int t) {
    T best = init;
    for (Index i = begin; i < end; ++i) best = std::max(best, f(i));
    part[t] = best;
  });
  T best = init;
  for (int t = 0; t < threads; ++t) best = std::max(best, part[t]);
  return best;
}

/// Sum over i in [0, n) of f(i), added in blocks of `kOrderedSumBlock` items whose sums are added in block
/// order: the same bits on any number of threads and at any shares.
inline constexpr Index kOrderedSumBlock = 2048;
template <class T, class F>
T ordered_sum(Index n, F&& f) {
  const Index blocks = (n + kOrderedSumBlock - 1) / kOrderedSumBlock;
  std::vector<T> partial(blocks, T{});
  parallel_for(blocks, [&](Index b) {
    T s{};
    for (Index i = b * kOrderedSumBlock, end = std::min(n, i + kOrderedSumBlock); i < end; ++i) s += f(i);
    partial[b] = s;
  });
  T total{};
  for (const T& s : partial) total += s;
  return total;
}

/// Resizes a vector whose content is about to be overwritten entirely: when it must grow, the old storage is
/// freed before the new one is taken (no copy, never both at once) and 5% headroom is kept for the next
/// steps.
template <class T>
void resize_for_overwrite(std::vector<T>& v, std::size_t size) {
  if (v.capacity() < size) {
    std::vector<T>().swap(v);
    v.reserve(size + size / 20);
  }
  v.resize(size);
}

/// Groups the items 0 .. key.size() - 1 by their key in [0, n_keys) (a counting sort): the items of key k are
/// order[start[k] .. start[k + 1]), in increasing item order. Each thread counts and places the items of its
/// range; the places of a key go to the threads in range order, so the result is the same on any number of
/// threads.
inline void group_by_key(std::span<const Index> key, Index n_keys, std::vector<Index>& start,
                         std::vector<Index>& order) {
  const auto n = static_cast<Index>(key.size());
  start.assign(n_keys + 1, 0);
  order.resize(key.size());
  if (thread_count() == 1 || n < 4096) {  // below a few thousand items the region costs more than it saves
    for (Index k : key) ++start[k + 1];
    for (Index k = 0; k < n_keys; ++k) start[k + 1] += start[k];
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (Index i = 0; i < n; ++i) order[fill[key[i]]++] = i;
    return;
  }
  std::vector<Index> place(static_cast<std::size_t>(thread_count()) * n_keys);
  static LoadBalance balance;  // of the items (the two passes over them), timed in the first
  balance.prepare(thread_count());
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
    Index* mine = place.data() + static_cast<std::size_t>(t) * n_keys;
    std::fill(mine, mine + n_keys, 0);
    const auto [begin, end] = balance.chunk(n, t, threads);
    {
      BusyTimer timer(balance, t, threads > 1);
      for (Index i = begin; i < end; ++i) ++mine[key[i]];
    }
#pragma omp barrier
#pragma omp for schedule(static)
    for (Index k = 0; k < n_keys; ++k) {
      Index s = 0;
      for (int u = 0; u < threads; ++u) s += place[static_cast<std::size_t>(u) * n_keys + k];
      start[k + 1] = s;
    }
#pragma omp single
    for (Index k = 0; k < n_keys; ++k) start[k + 1] += start[k];
#pragma omp for schedule(static)
    for (Index k = 0; k < n_keys; ++k) {
      Index at = start[k];
      for (int u = 0; u < threads; ++u) {
        Index& p = place[static_cast<std::size_t>(u) * n_keys + k];
        const Index c = p;
        p = at;
        at += c;
      }
    }
    for (Index i = begin; i < end; ++i) order[mine[key[i]]++] = i;
  }
}

}  // namespace mps
