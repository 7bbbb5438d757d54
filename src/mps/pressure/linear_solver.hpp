#pragma once
/// Linear solvers for the pressure system, behind one small interface.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "mps/core/state_archive.hpp"
#include "mps/pressure/csr_matrix.hpp"

namespace mps {

/// The available solvers, chosen by name in the case (`pressure.solver`).
enum class SolverMethod {
  cg_two_level,     ///< conjugate gradient, Jacobi plus a coarse correction on aggregates of particles
  cg_jacobi,        ///< the project's conjugate gradient with the diagonal (Jacobi) preconditioner
  eigen_cg_jacobi,  ///< Eigen's conjugate gradient with the diagonal preconditioner (the reference)
};

struct SolverSettings {
  SolverMethod method = SolverMethod::cg_two_level;
  Real coarse_cell = 4;     ///< side of the aggregates of the two-level preconditioner, in units of l0
  Index coarse_reuse = 10;  ///< solves one coarse factorisation may serve while the aggregates do not change
  Real tolerance = 1e-8;    ///< relative residual |b - A x| / |b| at which a solve stops
  Index max_iterations = 4000;  ///< a solve that reaches it without converging stops the run
};

/// Outcome of one solve.
struct SolveStats {
  Index iterations = 0;
  Real relative_residual = 0;
  bool converged = true;
  // the coarse level of a two-level solve (zero when it had none)
  Index coarse_aggregates = 0;
  Index coarse_factor_entries = 0;  ///< of the Cholesky factor of E in use
  bool coarse_factorised = false;   ///< E was factorised for this solve (not kept from an earlier one)
  bool coarse_split = false;        ///< its triangular solves ran as two halves (on two threads)
};

/// The aggregates of a two-level preconditioner: the aggregate of each row, numbered 0 .. n_aggregates - 1.
struct CoarseSpace {
  std::span<const Index> aggregate_of_row;
  Index n_aggregates = 0;
  /// Names the set of aggregates (their cells), not the rows in them: equal signatures mean the same coarse
  /// unknowns in the same order, so a solver may keep the coarse factorisation of an earlier solve.
  std::uint64_t signature = 0;
  /// Sizes of the top-level parts of the numbering (nested dissection): no row of an aggregate in
  /// [0, parts[0]) couples to a row of one in [parts[0], parts[0] + parts[1]); the last parts[2] aggregates
  /// separate them. {0, 0, 0} or {n_aggregates, 0, 0} when the numbering is not split.
  std::array<Index, 3> parts{};
};

/// Solves A x = b for a symmetric positive definite A.
class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  /// `x` holds the initial guess on entry (warm start) and the solution on exit; `coarse` is used by the
  /// solvers that have a coarse level and ignored by the others.
  virtual SolveStats solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                           const CoarseSpace& coarse = {}) = 0;
  virtual std::string_view name() const = 0;
  /// What the next solve takes from the earlier ones (a kept coarse factorisation), for checkpoints; nothing
  /// for a solver that keeps nothing.
  virtual void save_state(StateWriter& /*w*/) const {}
  virtual void load_state(StateReader& /*r*/) {}
};

/// The solver named by `settings.method`.
std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings);

std::string_view to_string(SolverMethod m);

}  // namespace mps
