#pragma once
/// Thin OpenMP helpers: parallel loops over particle ranges and the thread count of a run.
#include <omp.h>

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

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

/// Calls f(i) for i in [0, n), split statically over the threads (particles of a thread stay contiguous in
/// memory).
template <class F>
void parallel_for(Index n, F&& f) {
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) f(i);
}

/// The range [begin, end) of [0, n) that thread t of `threads` gets from schedule(static) (GCC's split: the
/// first n % threads threads take one item more), so that a hand-cut loop keeps the items of the others.
inline std::pair<Index, Index> static_chunk(Index n, int t, int threads) {
  const Index q = n / threads, r = n % threads;
  const Index begin = t * q + std::min<Index>(t, r);
  return {begin, begin + q + (t < r ? 1 : 0)};
}

/// Calls f(begin, end, t) once in each thread t of a parallel region, with its range of [0, n) under
/// schedule(static); returns the number of threads the region had.
template <class F>
int parallel_chunks(Index n, F&& f) {
  int threads = 1;
#pragma omp parallel
  {
    const int t = omp_get_thread_num();
#pragma omp single nowait
    threads = omp_get_num_threads();
    const auto [begin, end] = static_chunk(n, t, omp_get_num_threads());
    f(begin, end, t);
  }
  return threads;
}

/// Sum over i in [0, n) of f(i).
template <class T, class F>
T parallel_sum(Index n, F&& f) {
  T total{};
#pragma omp parallel for schedule(static) reduction(+ : total)
  for (Index i = 0; i < n; ++i) total += f(i);
  return total;
}

/// Maximum over i in [0, n) of f(i), or `init` when n is 0.
template <class T, class F>
T parallel_max(Index n, T init, F&& f) {
  T best = init;
#pragma omp parallel for schedule(static) reduction(max : best)
  for (Index i = 0; i < n; ++i) best = std::max(best, f(i));
  return best;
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
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
    Index* mine = place.data() + static_cast<std::size_t>(t) * n_keys;
    std::fill(mine, mine + n_keys, 0);
    const auto [begin, end] = static_chunk(n, t, threads);
    for (Index i = begin; i < end; ++i) ++mine[key[i]];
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
