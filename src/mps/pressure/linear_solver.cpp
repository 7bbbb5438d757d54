#include "mps/pressure/linear_solver.hpp"

#include <Eigen/IterativeLinearSolvers>

#include "mps/pressure/conjugate_gradient.hpp"

namespace mps {

namespace {

/// Eigen's preconditioned conjugate gradient on the stored upper triangle (a self-adjoint view; its product
/// is serial): the reference the project's solvers are checked against.
class EigenJacobiCg final : public LinearSolver {
 public:
  explicit EigenJacobiCg(const SolverSettings& s) {
    cg_.setTolerance(s.tolerance);
    cg_.setMaxIterations(s.max_iterations);
  }

  SolveStats solve(const CsrMatrix& a, const Eigen::VectorXd& b, Eigen::VectorXd& x,
                   const CoarseSpace&) override {
    if (a.n == 0) return {};
    const auto view = a.upper();
    cg_.compute(view);
    x = cg_.solveWithGuess(b, x);
    SolveStats s;
    s.iterations = static_cast<Index>(cg_.iterations());
    s.relative_residual = cg_.error();
    s.converged = cg_.info() == Eigen::Success;
    return s;
  }

  std::string_view name() const override { return to_string(SolverMethod::eigen_cg_jacobi); }

 private:
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Upper, Eigen::DiagonalPreconditioner<Real>> cg_;
};

}  // namespace

std::string_view to_string(SolverMethod m) {
  switch (m) {
    case SolverMethod::cg_two_level:
      return "cg-two-level";
    case SolverMethod::cg_jacobi:
      return "cg-jacobi";
    case SolverMethod::eigen_cg_jacobi:
      return "eigen-cg-jacobi";
  }
  return "unknown";
}

std::unique_ptr<LinearSolver> make_linear_solver(const SolverSettings& settings) {
  switch (settings.method) {
    case SolverMethod::cg_two_level:
      return std::make_unique<ConjugateGradient>(settings, true);
    case SolverMethod::cg_jacobi:
      return std::make_unique<ConjugateGradient>(settings, false);
    case SolverMethod::eigen_cg_jacobi:
      return std::make_unique<EigenJacobiCg>(settings);
  }
  return nullptr;
}

}  // namespace mps
