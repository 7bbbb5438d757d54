#pragma once
/// The project's preconditioned conjugate gradient: fused, parallel passes over the CSR matrix and the
/// vectors, with dot products summed over fixed blocks in a fixed order, so that the result does not depend
/// on the number of threads. The preconditioner is Jacobi, optionally with an additive coarse correction on
/// aggregates of particles (M^-1 = D^-1 + Z E^-1 Z^T, Z piecewise constant on the aggregates, E = Z^T A Z
/// factorised by Eigen's sparse Cholesky in the aggregates' nested-dissection order, its triangular solves
/// split over two threads): it removes the smooth pressure modes on which Jacobi-CG stalls.
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/SparseCholesky>

#include "mps/core/spin_barrier.hpp"
#include "mps/pressure/linear_solver.hpp"

namespace mps {

/// q += A v for the symmetric A of `a` (upper triangle stored); returns v . A v. Deterministic: the same bits
/// whatever the number of threads. `partial` is scratch.
Real symmetric_product(const CsrMatrix& a, const Real* v, Real* q, std::vector<Real>& partial);

class ConjugateGradient final : public LinearSolver {
 public:
  ConjugateGradient(const SolverSettings& settings, bool two_level)
      : settings_(settings), two_level_(two_level) {}
  SolveStats solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                   const CoarseSpace& coarse = {}) override;
  /// Whether the last coarse factorisation solves its two halves on two threads (for tests and reports).
  bool coarse_solve_split() const { return coarse_parts_[1] > 0; }
  /// E^-1 Z^T r, the coarse correction of the preconditioner for the matrix `a` and the aggregates `coarse`,
  /// computed as in a solve (for tests); empty when there is no coarse level.
  Eigen::VectorXd coarse_correction(const CsrMatrix& a, const CoarseSpace& coarse, const Eigen::VectorXd& r);
  /// The coarse factorisation kept for the next solves: E, the aggregates it was computed for, the solves it
  /// has served and how its solves are split; load_state factorises E again (the same bits: the
  /// factorisation is sequential).
  void save_state(StateWriter& w) const override;
  void load_state(StateReader& r) override;
  std::string_view name() const override {
    return to_string(two_level_ ? SolverMethod::cg_two_level : SolverMethod::cg_jacobi);
  }

 private:
  /// E = Z^T A Z and its factorisation; false when there is no usable coarse space.
  bool setup_coarse(const CsrMatrix& a, const CoarseSpace& coarse);
  /// Factorises coarse_matrix_ (analysing its pattern first when `analyse`); false when it fails.
  bool factorise_coarse(bool analyse);
  /// rc = Z^T r (over the aggregates' rows, in row order), ec = E^-1 rc; returns rc . ec. Call it from
  /// every thread of a parallel region, after reset_in_region(barrier_): it runs on two threads (see
  /// coarse_ordering.hpp).
  Real coarse_solve_in_region(const Real* r);

  SolverSettings settings_;
  bool two_level_;
  std::vector<Real> inverse_diagonal_, r_, p_, q_, partial_, product_partial_, update_partial_;
  // coarse level
  const Index* aggregate_ = nullptr;
  std::vector<Index> aggregate_start_, aggregate_rows_;
  Eigen::VectorXd rc_, ec_;
  std::vector<std::vector<std::pair<Index, Real>>> coarse_rows_;  ///< row I of E: (J, E_IJ), J increasing
  Eigen::SparseMatrix<Real> coarse_matrix_;
  bool coarse_analysed_ = false;
  std::uint64_t coarse_signature_ = 0;  ///< of the aggregates coarse_factor_ was computed for
  Index coarse_age_ = 0;                ///< solves it has served
  /// factorised in the aggregates' own (nested-dissection) order
  Eigen::SimplicialLLT<Eigen::SparseMatrix<Real>, Eigen::Lower, Eigen::NaturalOrdering<int>> coarse_factor_;
  std::array<Index, 3> coarse_parts_{};  ///< the halves and separator the factor keeps apart (CoarseSpace)
  std::vector<Real> separator_sum_;      ///< the halves' forward terms for the separator's rows
  std::array<Real, 3> coarse_dot_{};     ///< rc . ec over the first half, the second, the separator
  SpinBarrier barrier_;                  ///< the barrier of the passes inside a parallel region
};

}  // namespace mps
