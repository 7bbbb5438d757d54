#pragma once
/// The pressure gradient of the correction stage: zeroth order (paper Eq. 2) or with the corrective matrix of
/// Wang et al. 2017 (paper Eqs. 3-4), falling back to zeroth order where the moment matrix is badly
/// conditioned.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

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

/// <grad P>_i over the neighbours accepted by `accept` (the particles that carry pressure). Its two or three
/// sums (Phat_i, the gradient sum, the moment matrix) run over the same neighbours: the row is filtered once
/// into a small buffer (the distance test without a branch; each kept neighbour's weight computed once), and
/// the sums then run over the buffer, in the row's order and with the same expressions as the point operators
/// of point_operators.hpp, so that the result is theirs to the bit. A row too long for the buffer (a crowd of
/// particles) takes the point operators themselves.
template <int Dim, class Accept>
GradientResult<Dim> pressure_gradient_at(Index i, const Stencil<Dim>& s, std::span<const Real> p, Real n0,
                                         const GradientSettings& g, Accept accept, bool on_surface = false) {
  // the result from the gradient sum, with the moment matrix computed only where the corrected form needs it
  const auto finish = [&](const Vec<Dim>& sum, auto&& moment_matrix) -> GradientResult<Dim> {
    if (g.method == GradientMethod::zeroth_order) return {(Dim / n0) * sum, false};
    if (on_surface && g.surface_fallback) return {(Dim / n0) * sum, true};
    const Mat<Dim> m = moment_matrix();
    if (!(smallest_eigenvalue<Dim>(m) >= g.min_eigenvalue * n0 / Dim)) return {(Dim / n0) * sum, true};
    return {m.inverse() * sum, false};
  };
  constexpr std::size_t capacity = 128;  // a 2D row of the 2.1 l0 list holds about 20, a 3D one about 65
  const auto row = s.neighbors.of(i);
  if (row.size() > capacity) {
    const Real p_ref =
        g.reference == GradientReference::minimum ? minimum_pressure_at(i, s, p, accept) : p[i];
    return finish(gradient_sum_at(i, s, p, p_ref, accept), [&] { return moment_matrix_at(i, s, accept); });
  }
  Index kept[capacity];
  Real r2_of[capacity], w_of[capacity];
  std::size_t n = 0;
  const Vec<Dim> xi = s.x[i];
  for (const Index j : row) {
    const Real r2 = (s.x[j] - xi).squaredNorm();
    kept[n] = j;
    r2_of[n] = r2;
    // accept and the distance test as 0 or 1: the row's pattern of kept and dropped neighbours is one no
    // branch predictor learns once the particles are disordered (docs/performance.md)
    n += static_cast<std::size_t>(static_cast<int>(static_cast<bool>(accept(j))) & s.w.within_count(r2));
  }
  for (std::size_t k = 0; k < n; ++k) w_of[k] = s.w(std::sqrt(r2_of[k]));
  Real p_ref = p[i];
  if (g.reference == GradientReference::minimum)
    for (std::size_t k = 0; k < n; ++k) p_ref = std::min(p_ref, p[kept[k]]);
  Vec<Dim> sum = Vec<Dim>::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Vec<Dim> r = s.x[kept[k]] - xi;
    sum += ((p[kept[k]] - p_ref) / r2_of[k] * w_of[k]) * r;
  }
  return finish(sum, [&] {
    Mat<Dim> m = Mat<Dim>::Zero();
    for (std::size_t k = 0; k < n; ++k) {
      const Vec<Dim> r = s.x[kept[k]] - xi;
      m += (w_of[k] / r2_of[k]) * (r * r.transpose());
    }
    return m;
  });
}

}  // namespace mps
