#pragma once
/// Assembly of the pressure Poisson equation <lap P>_i - alpha rho / dt^2 P_i = source_i in its symmetric
/// positive definite form, one row per particle that carries pressure and is not on the free surface (P is
/// given there: 0, or the extrapolated value of free_surface.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_kind.hpp"
#include "mps/operators/point_operators.hpp"
#include "mps/pressure/coarse_ordering.hpp"
#include "mps/pressure/csr_matrix.hpp"
#include "mps/pressure/linear_solver.hpp"

namespace mps {

/// What assign_aggregates keeps from one call to the next: the occupied cells of the last call, the frame of
/// their keys and their nested-dissection numbering, which serve again while the same cells are occupied
/// (five steps in six on the Lobovsky dam break), and its buffers.
struct AggregateNumbering {
  std::vector<long long> used;      ///< keys of the occupied cells, increasing
  std::vector<long long> frame;     ///< lower corner, extent, axis order and separator width of the keys
  std::vector<Index> renumber;      ///< lexicographic number of a cell -> aggregate
  std::array<Index, 3> parts{};     ///< the dissection's parts
  std::uint64_t signature = 0;      ///< hash of the aggregates' cells in their order
  std::vector<long long> row_cell;  ///< buffers: Dim cell coordinates per row, the key of each row,
  std::vector<long long> key;       ///< the number of each key (dense grid) or row (sparse grid)
  std::vector<Index> number;
};

/// The linear system of one step and the map between its rows and the particles.
struct PressureSystem {
  CsrMatrix matrix;                     ///< A = -(lap - alpha rho / dt^2): symmetric, positive diagonal
  Eigen::VectorXd rhs;                  ///< b = -source
  Eigen::VectorXd solution;             ///< P of the unknowns (initial guess on entry of a solve)
  std::vector<Index> row_of;            ///< particle -> row, -1 for particles without unknown
  std::vector<Index> particle_of;       ///< row -> particle
  std::vector<Index> aggregate_of_row;  ///< coarse aggregate of each row (two-level preconditioner)
  Index n_aggregates = 0;
  std::uint64_t aggregate_signature = 0;   ///< names the set of aggregate cells (CoarseSpace::signature)
  std::array<Index, 3> aggregate_parts{};  ///< CoarseSpace::parts
  AggregateNumbering numbering;            ///< kept by assign_aggregates

  Index n_unknowns() const { return matrix.n; }
  CoarseSpace coarse() const {
    return {aggregate_of_row, n_aggregates, aggregate_signature, aggregate_parts};
  }
};

/// The axes 0, 1, .. in order (the first varies fastest).
template <int Dim>
constexpr std::array<int, Dim> natural_axis_order() {
  std::array<int, Dim> axes{};
  for (int d = 0; d < Dim; ++d) axes[d] = d;
  return axes;
}

/// Groups the rows into aggregates: the rows whose particles lie in the same square (cubic) cell of side
/// `cell` [m], numbered in the nested-dissection order of the cells (coarse_ordering.hpp), its pieces in the
/// lexicographic order of the cells with the axes in the order `axes` (the first fastest), so that the same
/// set of cells gets the same numbering from one step to the next whatever the particle order; the
/// signature hashes that set. `coupling` [m] is the radius within which two rows couple in the matrix (the
/// Laplacian radius): it sets the separators' thickness. Pass the axis order of the particles' cell sort
/// (CellList::axis_order): the aggregates then follow the rows, and a thread that owns a range of rows in
/// the solver owns most of the aggregates over them.
template <int Dim>
void assign_aggregates(std::span<const Vec<Dim>> x, Real cell, Real coupling, PressureSystem& sys,
                       const std::array<int, Dim>& axes = natural_axis_order<Dim>()) {
  const Index rows = sys.n_unknowns();
  AggregateNumbering& kept = sys.numbering;
  sys.aggregate_of_row.resize(rows);
  sys.n_aggregates = 0;
  sys.aggregate_signature = 0;
  sys.aggregate_parts = {};
  if (rows == 0) return;
  // each row's cell, and the box of the cells (one part per thread)
  using Cell = std::array<long long, Dim>;
  kept.row_cell.resize(static_cast<std::size_t>(rows) * Dim);
  long long* row_cell = kept.row_cell.data();
  std::vector<Cell> lows(thread_count()), highs(thread_count());
  const int parts = parallel_chunks(rows, [&](Index begin, Index end, int t) {
    Cell lo, hi;
    lo.fill(std::numeric_limits<long long>::max());
    hi.fill(std::numeric_limits<long long>::lowest());
    for (Index r = begin; r < end; ++r)
      for (int d = 0; d < Dim; ++d) {
        const auto c = static_cast<long long>(std::floor(x[sys.particle_of[r]][d] / cell));
        row_cell[r * Dim + d] = c;
        lo[d] = std::min(lo[d], c), hi[d] = std::max(hi[d], c);
      }
    lows[t] = lo, highs[t] = hi;
  });
  Cell lower = lows[0], upper = highs[0];
  for (int t = 1; t < parts; ++t)
    for (int d = 0; d < Dim; ++d)
      lower[d] = std::min(lower[d], lows[t][d]), upper[d] = std::max(upper[d], highs[t][d]);
  std::array<long long, Dim> stride{};
  long long total = 1;
  for (int d : axes) stride[d] = total, total *= upper[d] - lower[d] + 1;
  kept.key.resize(rows);
  long long* key = kept.key.data();
  parallel_for(rows, [&](Index r) {
    long long k = 0;
    for (int d = 0; d < Dim; ++d) k += stride[d] * (row_cell[r * Dim + d] - lower[d]);
    key[r] = k;
  });
  // the occupied cells in increasing key order, and the lexicographic number of each row's cell
  std::vector<long long> used;
  std::vector<Index>& number = kept.number;  // by key (dense grid) or by row (sparse grid)
  const bool dense = total <= 16LL * rows + 1024;
  if (dense) {
    number.assign(static_cast<std::size_t>(total), -1);
    for (Index r = 0; r < rows; ++r) number[key[r]] = 0;
    used.reserve(kept.used.size() + 64);
    for (long long k = 0; k < total; ++k)
      if (number[k] == 0) {
        number[k] = static_cast<Index>(used.size());
        used.push_back(k);
      }
  } else {  // a sparse coarse grid: number the distinct keys by sorting them
    used.assign(key, key + rows);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    number.resize(rows);
    parallel_for(rows, [&](Index r) {
      number[r] = static_cast<Index>(std::lower_bound(used.begin(), used.end(), key[r]) - used.begin());
    });
  }
  sys.n_aggregates = static_cast<Index>(used.size());
  // renumbered in nested-dissection order; rows with a pair closer than `coupling` are in cells less than
  // ceil(coupling / cell) + 1 layers apart. The same cells in the same frame get the numbering of last time.
  const auto width = static_cast<long long>(std::ceil(coupling / cell - 1e-9));
  std::vector<long long> frame;
  for (int d = 0; d < Dim; ++d) frame.insert(frame.end(), {lower[d], upper[d] - lower[d], axes[d]});
  frame.push_back(width);
  if (used != kept.used || frame != kept.frame) {
    std::vector<Cell> cells(used.size());
    for (std::size_t a = 0; a < used.size(); ++a)
      for (int d = 0; d < Dim; ++d)
        cells[a][d] = lower[d] + (used[a] / stride[d]) % (upper[d] - lower[d] + 1);
    const Dissection dissection = nested_dissection<Dim>(cells, width);
    kept.parts = {dissection.first, dissection.second, dissection.separator};
    kept.renumber.resize(used.size());
    for (std::size_t k = 0; k < used.size(); ++k) kept.renumber[dissection.order[k]] = static_cast<Index>(k);
    // FNV-1a over the absolute cell coordinates of the aggregates, in their order
    std::uint64_t h = 1469598103934665603ULL;
    auto mix = [&](long long v) {
      for (int b = 0; b < 8; ++b)
        h = (h ^ ((static_cast<std::uint64_t>(v) >> (8 * b)) & 0xff)) * 1099511628211ULL;
    };
    for (Index a : dissection.order)
      for (int d = Dim - 1; d >= 0; --d) mix(cells[a][d]);
    kept.signature = h;
    kept.used = std::move(used);
    kept.frame = std::move(frame);
  }
  sys.aggregate_parts = kept.parts;
  sys.aggregate_signature = kept.signature;
  const Index* renumber = kept.renumber.data();
  parallel_for(rows, [&](Index r) { sys.aggregate_of_row[r] = renumber[number[dense ? key[r] : r]]; });
}

/// Coefficients of the assembled equation.
struct PressureEquation {
  Real laplacian_coefficient = 0;  ///< 2d / (lambda n0) of the Laplacian radius [m^-2]
  Real compressibility = 0;        ///< alpha rho / dt^2 [m^-2]
};

/// Builds the system for the first `n` particles. `source[i]` is the PPE source of particle i;
/// `has_unknown(i)` says which particles get a row; `carries_pressure(j)` which neighbours enter the
/// Laplacian (dummies do not). Neighbours without an unknown but with pressure are free-surface particles:
/// Dirichlet, P_j = dirichlet[j] (the right-hand side takes their part), or P_j = 0 when `dirichlet` is
/// empty.
template <int Dim, class HasUnknown, class CarriesPressure>
void assemble_pressure_system(Index n, const Stencil<Dim>& lap, const PressureEquation& eq,
                              std::span<const Real> source, std::span<const Real> guess,
                              HasUnknown&& has_unknown, CarriesPressure&& carries_pressure_j,
                              PressureSystem& sys, std::span<const Real> dirichlet = {}) {
  // rows in particle order (the cell order of the particles keeps the matrix banded): each thread counts the
  // unknowns of its particles, then numbers them from the count of the threads before it
  sys.row_of.resize(n);
  std::vector<Index> first_row(thread_count() + 1, 0);
  static LoadBalance balance;  // of the particles (both passes over them), timed in the first
  balance.prepare(thread_count());
#pragma omp parallel
  {
    const int t = omp_get_thread_num(), threads = omp_get_num_threads();
    const auto [begin, end] = balance.chunk(n, t, threads);
    Index count = 0;
    {
      BusyTimer timer(balance, t, threads > 1);
      for (Index i = begin; i < end; ++i) count += has_unknown(i) ? 1 : 0;
    }
    first_row[t + 1] = count;
#pragma omp barrier
#pragma omp single
    {
      for (int u = 0; u < threads; ++u) first_row[u + 1] += first_row[u];
      sys.particle_of.resize(first_row[threads]);
    }
    Index row = first_row[t];
    for (Index i = begin; i < end; ++i) {
      const bool unknown = has_unknown(i);
      sys.row_of[i] = unknown ? row : -1;
      if (unknown) sys.particle_of[row++] = i;
    }
  }
  const Index rows = static_cast<Index>(sys.particle_of.size());
  CsrMatrix& a = sys.matrix;
  a.n = rows;
  // pass 1: stored entries per row (the diagonal and the columns above it), into row_start[r + 1]
  a.row_start.resize(rows + 1);
  a.row_start[0] = 0;
  parallel_for(rows, [&](Index r) {
    const Index i = sys.particle_of[r];
    const Vec<Dim> xi = lap.x[i];
    Index c = 1;
    for (Index j : lap.neighbors.of(i)) {
      // the column test and the distance test as 0 or 1: no branch to mispredict (docs/performance.md)
      c += static_cast<Index>(sys.row_of[j] > r) & lap.w.within_count((lap.x[j] - xi).squaredNorm());
    }
    a.row_start[r + 1] = c;
  });
  for (Index r = 0; r < rows; ++r) a.row_start[r + 1] += a.row_start[r];
  // the matrix is the largest array of a step and is rewritten entirely: never hold two copies of it
  resize_for_overwrite(a.column, static_cast<std::size_t>(a.row_start.back()));
  resize_for_overwrite(a.value, static_cast<std::size_t>(a.row_start.back()));
  sys.rhs.resize(rows);
  sys.solution.resize(rows);
  // pass 2: coefficients; the diagonal (all pressure-carrying neighbours) first, then the columns above it
  const Real c = eq.laplacian_coefficient;
  a.bandwidth = parallel_max<Index>(rows, Index(0), [&](Index r) {
    const Index i = sys.particle_of[r];
    const Vec<Dim> xi = lap.x[i];
    const Index diagonal_at = a.row_start[r];
    Index at = diagonal_at + 1, band = 0;
    Real diagonal = eq.compressibility, known = 0;
    for (Index j : lap.neighbors.of(i)) {
      if (!carries_pressure_j(j)) continue;
      const Real r2 = (lap.x[j] - xi).squaredNorm();
      if (!lap.w.within(r2)) continue;
      const Real wij = c * lap.w(std::sqrt(r2));
      diagonal += wij;
      const Index col = sys.row_of[j];
      if (col < 0 && !dirichlet.empty()) known += wij * dirichlet[j];
      if (col <= r) continue;
      a.column[at] = col;
      a.value[at] = -wij;
      band = std::max(band, col - r);
      ++at;
    }
    a.column[diagonal_at] = r;
    a.value[diagonal_at] = diagonal;
    sys.rhs[r] = known - source[i];
    sys.solution[r] = guess[i];
    return band;
  });
}

}  // namespace mps
