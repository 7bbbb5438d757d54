#pragma once
/// Uniform grid of cells over the particles' bounding box (counting sort); the search structure of every
/// neighbour query. It never owns the particle data: it holds indices into the positions it was built from.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/core/types.hpp"

namespace mps {

template <int Dim>
class CellList {
 public:
  using Coord = std::array<int, Dim>;

  /// Bins points[0, points.size()) into cells of side `cell_size` covering their bounding box.
  void build(std::span<const Vec<Dim>> points, Real cell_size) {
    cell_size_ = cell_size;
    const Index n = static_cast<Index>(points.size());
    // the bounding box, one part per thread (minima and maxima are exact in any order)
    std::vector<Vec<Dim>> lows(thread_count(), Vec<Dim>::Constant(std::numeric_limits<Real>::max()));
    std::vector<Vec<Dim>> highs(thread_count(), Vec<Dim>::Constant(std::numeric_limits<Real>::lowest()));
    const int parts = parallel_chunks(n, [&](Index begin, Index end, int t) {
      Vec<Dim> lo = lows[t], hi = highs[t];
      for (Index i = begin; i < end; ++i) lo = lo.cwiseMin(points[i]), hi = hi.cwiseMax(points[i]);
      lows[t] = lo, highs[t] = hi;
    });
    lower_ = lows[0];
    Vec<Dim> upper = highs[0];
    for (int t = 1; t < parts; ++t) lower_ = lower_.cwiseMin(lows[t]), upper = upper.cwiseMax(highs[t]);
    if (n == 0) lower_.setZero(), upper.setZero();
    for (int d = 0; d < Dim; ++d)
      dims_[d] = static_cast<int>(std::floor((upper[d] - lower_[d]) / cell_size_)) + 1;
    // the axis with the fewest cells varies fastest, the longest one slowest: neighbours then sit within a
    // few short rows of cells, so that index distances between neighbours (the matrix bandwidth) stay small
    for (int d = 0; d < Dim; ++d) axis_[d] = d;
    std::stable_sort(axis_.begin(), axis_.end(), [&](int u, int v) { return dims_[u] < dims_[v]; });
    Index total = 1;
    for (int d : axis_) {
      stride_[d] = total;
      total *= dims_[d];
    }
    cell_of_particle_.resize(n);
    parallel_for(n, [&](Index i) { cell_of_particle_[i] = linear(coord_of(points[i])); });
    // counting sort; the order within a cell is the particle order, so a sorted set stays sorted
    group_by_key(cell_of_particle_, total, start_, sorted_);
  }

  /// Tells the list that the particles were renumbered in its own sorted order (new index k = sorted()[k]).
  void renumber_in_sorted_order() {
    std::vector<Index> cells(sorted_.size());
    parallel_for(n_points(), [&](Index k) {
      cells[k] = cell_of_particle_[sorted_[k]];
      sorted_[k] = k;
    });
    cell_of_particle_ = std::move(cells);
  }

  /// Particle indices in cell-major order (the axis with the fewest cells fastest, see axis_order()).
  std::span<const Index> sorted() const { return sorted_; }
  Real cell_size() const { return cell_size_; }
  Index n_cells() const { return static_cast<Index>(start_.size()) - 1; }
  Index n_points() const { return static_cast<Index>(sorted_.size()); }

  /// Cell coordinates of a point, clamped to the grid.
  Coord coord_of(const Vec<Dim>& x) const {
    Coord c;
    for (int d = 0; d < Dim; ++d)
      c[d] = std::clamp(static_cast<int>(std::floor((x[d] - lower_[d]) / cell_size_)), 0, dims_[d] - 1);
    return c;
  }

  /// Calls f(j) for every point in the cells that overlap the box [lo, hi] (a superset of the points inside
  /// it).
  template <class F>
  void for_each_in_box(const Vec<Dim>& lo, const Vec<Dim>& hi, F&& f) const {
    if (sorted_.empty()) return;
    for (int d = 0; d < Dim; ++d)
      if (hi[d] < lower_[d] - cell_size_ || lo[d] > lower_[d] + dims_[d] * cell_size_) return;
    const Coord a = coord_of(lo), b = coord_of(hi);
    for_each_row(a, b, [&](Index first, Index last) {
      for (Index k = first; k < last; ++k) f(sorted_[k]);
    });
  }

  /// Calls g(first, last) for each run of cells along the fastest axis within `reach` cells of the cell of x:
  /// the points of a run are the contiguous range [first, last) of sorted().
  template <class G>
  void for_each_run_near(const Vec<Dim>& x, int reach, G&& g) const {
    const Coord c = coord_of(x);
    Coord a, b;
    for (int d = 0; d < Dim; ++d)
      a[d] = std::max(0, c[d] - reach), b[d] = std::min(dims_[d] - 1, c[d] + reach);
    for_each_row(a, b, g);
  }

  /// Calls g(first, last) for each run of cells along the fastest axis in the block [a, b]: the points of a
  /// run are the contiguous range [first, last) of sorted().
  template <class G>
  void for_each_row(const Coord& a, const Coord& b, G&& g) const {
    const int fast = axis_[0];
    Coord c = a;
    while (true) {
      c[fast] = a[fast];
      const Index row_first = linear(c);
      g(start_[row_first], start_[row_first + (b[fast] - a[fast]) + 1]);
      int d = 1;
      for (; d < Dim; ++d) {
        const int axis = axis_[d];
        if (++c[axis] <= b[axis]) break;
        c[axis] = a[axis];
      }
      if (d == Dim) return;
    }
  }

  /// The axes from the fastest-varying in the cell order to the slowest.
  const std::array<int, Dim>& axis_order() const { return axis_; }

 private:
  Index linear(const Coord& c) const {
    Index k = 0;
    for (int d = 0; d < Dim; ++d) k += c[d] * stride_[d];
    return k;
  }

  Real cell_size_ = 1;
  Vec<Dim> lower_ = Vec<Dim>::Zero();
  std::array<int, Dim> dims_{};
  std::array<Index, Dim> stride_{};
  std::array<int, Dim> axis_{};          // axes from the fastest-varying to the slowest
  std::vector<Index> start_;             // first sorted index of each cell, size n_cells + 1
  std::vector<Index> sorted_;            // point indices in cell order
  std::vector<Index> cell_of_particle_;  // linear cell of each point
};

}  // namespace mps
