#pragma once
/// The pressure gradient of the correction stage: zeroth order (paper Eq. 2) or with the corrective matrix of
/// Wang et al. 2017 (paper Eqs. 3-4), falling back to zeroth order where the moment matrix is badly
/// conditioned.
#include <Eigen/Eigenvalues>

#include "mps/operators/point_operators.hpp"

namespace mps {

enum class GradientMethod {
  zeroth_order,  ///< d / n0 sum_j (P_j - Phat_i) r_ij / |r_ij|^2 w_ij (paper Eq. 2)
  corrected,  ///< C_i sum_j (P_j - Phat_i) r_ij / |r_ij|^2 w_ij, C_i = [sum_j w_ij rhat rhat^T]^-1 (Eqs. 3-4)
};

struct GradientSettings {
  GradientMethod method = GradientMethod::corrected;
  GradientReference reference = GradientReference::minimum;  ///< Phat_i (the paper) or P_i (consistent form)
  /// The corrected form is used where the smallest eigenvalue of the moment matrix is at least this fraction
  /// of its value n0 / d for a fully surrounded particle (a guard against nearly singular matrices; a
  /// particle of a flat free surface has 0.5); elsewhere the zeroth-order form is used.
  Real min_eigenvalue = 0.05;
  /// Particles on the free surface always use the zeroth-order form: their moment matrix is one-sided, and
  /// the corrected form would double the push along the normal (validation.md). Until issue 14 the code used
  /// a threshold of 0.85 instead, which also sent the rows under the surface to the zeroth order and damped
  /// waves.
  bool surface_fallback = true;
};

/// Smallest eigenvalue of a symmetric matrix.
template <int Dim>
Real smallest_eigenvalue(const Mat<Dim>& m) {
  Eigen::SelfAdjointEigenSolver<Mat<Dim>> eig;
  eig.computeDirect(m, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()[0];  // ascending
}

/// Gradient at particle i and whether it fell back from the corrected to the zeroth-order form.
template <int Dim>
struct GradientResult {
  Vec<Dim> gradient;
  bool fell_back = false;
};

/// <grad P>_i over the neighbours accepted by `accept` (the particles that carry pressure).
template <int Dim, class Accept>
GradientResult<Dim> pressure_gradient_at(Index i, const Stencil<Dim>& s, std::span<const Real> p, Real n0,
                                         const GradientSettings& g, Accept accept, bool on_surface = false) {
  const Real p_ref = g.reference == GradientReference::minimum ? minimum_pressure_at(i, s, p, accept) : p[i];
  const Vec<Dim> sum = gradient_sum_at(i, s, p, p_ref, accept);
  if (g.method == GradientMethod::zeroth_order) return {(Dim / n0) * sum, false};
  if (on_surface && g.surface_fallback) return {(Dim / n0) * sum, true};
  const Mat<Dim> m = moment_matrix_at(i, s, accept);
  if (!(smallest_eigenvalue<Dim>(m) >= g.min_eigenvalue * n0 / Dim)) return {(Dim / n0) * sum, true};
  return {m.inverse() * sum, false};
}

}  // namespace mps
