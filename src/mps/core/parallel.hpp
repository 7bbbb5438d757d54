#pragma once
/// Thin OpenMP helpers: parallel loops over particle ranges and the thread count of a run.
#include <omp.h>

#include <algorithm>
#include <span>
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
/// order[start[k] .. start[k + 1]), in increasing item order.
inline void group_by_key(std::span<const Index> key, Index n_keys, std::vector<Index>& start,
                         std::vector<Index>& order) {
  start.assign(n_keys + 1, 0);
  for (Index k : key) ++start[k + 1];
  for (Index k = 0; k < n_keys; ++k) start[k + 1] += start[k];
  order.resize(key.size());
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < key.size(); ++i) order[fill[key[i]]++] = static_cast<Index>(i);
}

}  // namespace mps
