#pragma once
/// A compressed sparse row matrix owned by the project, viewable as an Eigen sparse matrix without a copy.
/// The columns of a row are not sorted (they come in the order of the nested neighbour list): fine for
/// products and for Eigen's iterative solvers; convert to an Eigen matrix (which sorts) before anything that
/// needs order.
#include <vector>

#include <Eigen/SparseCore>

#include "mps/core/types.hpp"

namespace mps {

using SparseMatrix = Eigen::SparseMatrix<Real, Eigen::RowMajor, Index>;

struct CsrMatrix {
  Index n = 0;                   ///< rows = columns
  std::vector<Index> row_start;  ///< size n + 1
  std::vector<Index> column;  ///< each row: its diagonal first, then the other columns, each once, unordered
  std::vector<Real> value;

  Index n_nonzeros() const { return row_start.empty() ? 0 : row_start.back(); }
  /// Eigen view over the same arrays (valid while this matrix is not modified).
  Eigen::Map<const SparseMatrix> eigen() const {
    return {n, n, n_nonzeros(), row_start.data(), column.data(), value.data()};
  }
};

}  // namespace mps
