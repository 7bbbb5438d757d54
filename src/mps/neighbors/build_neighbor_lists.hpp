#pragma once
/// Two sweeps over the cell list that fill the nested neighbour list of several radii.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/neighbors/cell_list.hpp"
#include "mps/neighbors/neighbor_list.hpp"

namespace mps {

namespace detail {

/// Sorts [first, last) in increasing order; linear in the length plus the number of inversions, so fast on
/// the nearly sorted segments of a list rebuilt before the particles are renumbered (the cells are visited
/// in the order of the last renumbering).
inline void insertion_sort(Index* first, Index* last) {
  for (Index* i = first + (first != last); i < last; ++i) {
    const Index v = *i;
    Index* j = i;
    for (; j > first && *(j - 1) > v; --j) *j = *(j - 1);
    *j = v;
  }
}

/// The two sweeps for a compile-time number of radii, so that the per-level counters and write pointers live
/// in registers: every candidate updates all of them without a branch.
template <int Levels, int Dim, class RowFilter>
void build_nested_lists(const CellList<Dim>& cells, std::span<const Vec<Dim>> x, RowFilter&& has_row,
                        NeighborList& list, bool sort_rows) {
  const Index n = static_cast<Index>(x.size());
  const int reach = static_cast<int>(std::ceil(list.radius.back() / cells.cell_size() - 1e-12));
  std::array<Real, Levels> radius2{};
  for (int k = 0; k < Levels; ++k) radius2[k] = list.radius[k] * list.radius[k];
  const Index* sorted = cells.sorted().data();
  // first sweep: within[k] counts the candidates inside radius k (i itself included, then removed); the
  // count of each level goes to level_end (all levels but the last), the row length to offset
  list.offset.assign(n + 1, 0);
  list.level_end.resize(Levels - 1);
  for (auto& e : list.level_end) e.assign(n, 0);
  parallel_for(n, [&](Index i) {
    if (!has_row(i)) return;
    const Vec<Dim> xi = x[i];
    std::array<Index, Levels> within{};
    cells.for_each_run_near(xi, reach, [&](Index first, Index last) {
      for (Index k = first; k < last; ++k) {
        const Real r2 = (x[sorted[k]] - xi).squaredNorm();
        for (int l = 0; l < Levels; ++l) within[l] += r2 < radius2[l];
      }
    });
    for (int l = 0; l + 1 < Levels; ++l)
      list.level_end[l][i] = within[l] - 1 - (l > 0 ? within[l - 1] - 1 : 0);
    list.offset[i + 1] = within[Levels - 1] - 1;
  });
  for (Index i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
  resize_for_overwrite(list.index, static_cast<std::size_t>(list.offset[n]));
  // second sweep: each candidate is written at every level's next free place of a per-thread row buffer,
  // and that place advances for the level it belongs to; the buffer is then copied into the row
  parallel_chunks(n, [&](Index begin, Index end, int) {
    std::vector<Index> buffer;
    for (Index i = begin; i < end; ++i) {
      std::array<Index, Levels + 1> start{};
      start[0] = list.offset[i];
      for (int l = 0; l + 1 < Levels; ++l) {
        start[l + 1] = start[l] + list.level_end[l][i];
        list.level_end[l][i] = start[l + 1];
      }
      start[Levels] = list.offset[i + 1];
      if (!has_row(i)) continue;  // an empty row: every segment ends where it starts
      // segment l of the buffer starts at start[l] - start[0] + l (one spare place per segment)
      buffer.resize(static_cast<std::size_t>(start[Levels] - start[0] + Levels));
      std::array<Index*, Levels> out{};
      for (int l = 0; l < Levels; ++l) out[l] = buffer.data() + (start[l] - start[0]) + l;
      const Vec<Dim> xi = x[i];
      cells.for_each_run_near(xi, reach, [&](Index first, Index last) {
        for (Index k = first; k < last; ++k) {
          const Index j = sorted[k];
          const Real r2 = (x[j] - xi).squaredNorm();
          const bool other = j != i;
          for (int l = 0; l < Levels; ++l) {
            *out[l] = j;
            out[l] += other && r2 < radius2[l] && (l == 0 || r2 >= radius2[l > 0 ? l - 1 : 0]);
          }
        }
      });
      for (int l = 0; l < Levels; ++l) {
        const Index* from = buffer.data() + (start[l] - start[0]) + l;
        Index* to = list.index.data() + start[l];
        std::copy(from, from + (start[l + 1] - start[l]), to);
        if (sort_rows) insertion_sort(to, to + (start[l + 1] - start[l]));
      }
    }
  });
}

}  // namespace detail

/// Fills `list` (its increasing `radius` set, 1 to 4 radii) for the rows i in [0, n) with `has_row(i)`, from
/// a cell list built over the same points. The first sweep counts each row's neighbours per radius, the
/// second writes them in place, so that no list is ever held twice (it is the largest array of a run).
/// Candidates are tested with the strict test |r_ij|^2 < radius^2. Each segment of a row comes out in
/// increasing index order when the points were renumbered in cell order; pass `sort_rows` otherwise.
template <int Dim, class RowFilter>
void build_neighbor_lists(const CellList<Dim>& cells, std::span<const Vec<Dim>> x, RowFilter&& has_row,
                          NeighborList& list, bool sort_rows) {
  switch (list.radius.size()) {
    case 1:
      return detail::build_nested_lists<1>(cells, x, has_row, list, sort_rows);
    case 2:
      return detail::build_nested_lists<2>(cells, x, has_row, list, sort_rows);
    case 3:
      return detail::build_nested_lists<3>(cells, x, has_row, list, sort_rows);
    case 4:
      return detail::build_nested_lists<4>(cells, x, has_row, list, sort_rows);
    default:
      throw std::invalid_argument("1 to 4 neighbour radii");
  }
}

}  // namespace mps
