#pragma once
/// Geometric nested dissection of the cells of a coarse grid: the elimination order of the coarse problem of
/// the two-level preconditioner. Cut along its longest extent, a set of cells splits into two halves and
/// a separator of `width` cell layers between them, so that no cell of one half couples to a cell of the
/// other; the order is the first half, the second half (each dissected the same way), then the separator. A
/// Cholesky factor in this order has no fill between the halves (and, with leaves of 4 cells, within 3% of
/// the fill of Eigen's AMD ordering on the benchmark cases), and its triangular solves split into two
/// independent parts, one per thread, and the separator.
#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "mps/core/types.hpp"

namespace mps {

/// An elimination order and the sizes of its top-level parts: order[0 .. first) is the first half,
/// order[first .. first + second) the second, the rest the separator.
struct Dissection {
  std::vector<Index> order;
  Index first = 0, second = 0, separator = 0;
};

namespace detail {

template <int Dim>
void dissect(std::span<const std::array<long long, Dim>> cell, std::vector<Index>& items, long long width,
             Index leaf, std::vector<Index>& order, Dissection* top) {
  const auto keep = [&] { order.insert(order.end(), items.begin(), items.end()); };
  if (static_cast<Index>(items.size()) <= leaf) return keep();
  std::array<long long, Dim> lo = cell[items[0]], hi = lo;
  for (Index i : items)
    for (int d = 0; d < Dim; ++d) lo[d] = std::min(lo[d], cell[i][d]), hi[d] = std::max(hi[d], cell[i][d]);
  int axis = 0;
  for (int d = 1; d < Dim; ++d)
    if (hi[d] - lo[d] > hi[axis] - lo[axis]) axis = d;
  // the separator starts at the median coordinate along the axis
  std::vector<long long> coordinate(items.size());
  for (std::size_t k = 0; k < items.size(); ++k) coordinate[k] = cell[items[k]][axis];
  std::nth_element(coordinate.begin(), coordinate.begin() + coordinate.size() / 2, coordinate.end());
  const long long cut = coordinate[coordinate.size() / 2];
  std::vector<Index> below, above, separator;
  for (Index i : items) {
    const long long c = cell[i][axis];
    (c < cut ? below : c >= cut + width ? above : separator).push_back(i);
  }
  if (below.empty() || above.empty()) return keep();  // too thin to cut
  items.clear();
  items.shrink_to_fit();
  const std::size_t start = order.size();
  dissect<Dim>(cell, below, width, leaf, order, nullptr);
  const std::size_t middle = order.size();
  dissect<Dim>(cell, above, width, leaf, order, nullptr);
  if (top) {
    top->first = static_cast<Index>(middle - start);
    top->second = static_cast<Index>(order.size() - middle);
    top->separator = static_cast<Index>(separator.size());
  }
  order.insert(order.end(), separator.begin(), separator.end());
}

}  // namespace detail

/// Nested dissection of the cells with integer coordinates `cell`: pieces of up to `leaf` cells keep their
/// given order; a separator is `width` layers of cells thick, enough when cells couple only to cells less
/// than width + 1 layers away. Cells of equal rank keep their given relative order, so the result depends on
/// the cells and their given order only. A set that cannot be cut is all first half.
template <int Dim>
Dissection nested_dissection(std::span<const std::array<long long, Dim>> cell, long long width,
                             Index leaf = 4) {
  Dissection result;
  std::vector<Index> items(cell.size());
  for (std::size_t i = 0; i < cell.size(); ++i) items[i] = static_cast<Index>(i);
  result.order.reserve(cell.size());
  result.first = static_cast<Index>(cell.size());
  detail::dissect<Dim>(cell, items, std::max(1LL, width), leaf, result.order, &result);
  return result;
}

}  // namespace mps
