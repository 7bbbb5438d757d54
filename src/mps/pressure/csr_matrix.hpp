#pragma once
/// A symmetric sparse matrix stored as its upper triangle in compressed rows, owned by the project and
/// viewable as an Eigen sparse matrix without a copy.
#include <vector>

#include <Eigen/SparseCore>

#include "mps/core/types.hpp"

namespace mps {

using SparseMatrix = Eigen::SparseMatrix<Real, Eigen::RowMajor, Index>;

/// Row r holds its diagonal first, then the columns c > r of the upper triangle, each once and in no
/// particular order (the order of the neighbour list). Storing half of a symmetric matrix halves the bytes
/// every product must read; the lower triangle is the transpose.
struct CsrMatrix {
  Index n = 0;                   ///< rows = columns
  std::vector<Index> row_start;  ///< size n + 1
  std::vector<Index> column;     ///< per row: the diagonal, then columns above it
  std::vector<Real> value;
  Index bandwidth = 0;  ///< largest c - r over the stored entries

  /// Stored entries (upper triangle and diagonal).
  Index n_stored() const { return row_start.empty() ? 0 : row_start.back(); }
  /// Non-zeros of the whole symmetric matrix.
  Index n_nonzeros() const { return 2 * n_stored() - n; }
  /// Eigen view of the stored upper triangle (valid while this matrix is not modified): use it through
  /// `selfadjointView<Eigen::Upper>()`.
  Eigen::Map<const SparseMatrix> upper() const {
    return {n, n, n_stored(), row_start.data(), column.data(), value.data()};
  }
  /// The whole symmetric matrix as an Eigen matrix with sorted columns (a copy, for tests and checks).
  Eigen::SparseMatrix<Real> full() const {
    const Eigen::SparseMatrix<Real> u = upper();
    Eigen::SparseMatrix<Real> f = u.selfadjointView<Eigen::Upper>();
    return f;
  }
};

}  // namespace mps
