#pragma once
/// The MPS operators as point functions: each computes the value at one particle i from its neighbour row,
/// with the one distance test of its weight. The loops that apply them over the particles live with the
/// stages.
#include <cmath>
#include <limits>
#include <span>

#include "mps/core/types.hpp"
#include "mps/neighbors/neighbor_list.hpp"
#include "mps/operators/weight.hpp"

namespace mps {

/// Read-only view of what every point operator needs: positions, a neighbour list and a weight.
template <int Dim>
struct Stencil {
  std::span<const Vec<Dim>> x;
  NeighborView neighbors;
  Weight w;
};

/// Accepts every neighbour.
struct AnyNeighbor {
  bool operator()(Index) const { return true; }
};

/// Particle number density n_i = sum_{j != i} w_ij (Koshizuka & Oka 1996).
template <int Dim>
Real number_density_at(Index i, const Stencil<Dim>& s) {
  Real n = 0;
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    const Real r2 = (s.x[j] - xi).squaredNorm();
    if (s.w.within(r2)) n += s.w(std::sqrt(r2));
  }
  return n;
}

/// Laplacian sum_j (phi_j - phi_i) w_ij over accepted neighbours; multiply by 2d / (lambda n0) for <lap
/// phi>_i (Koshizuka & Oka 1996). `T` is a scalar or a vector.
template <int Dim, class T, class Accept = AnyNeighbor>
T laplacian_sum_at(Index i, const Stencil<Dim>& s, std::span<const T> phi, Accept accept = {}) {
  T sum = phi[i] * Real(0);
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    if (!accept(j)) continue;
    const Real r2 = (s.x[j] - xi).squaredNorm();
    if (s.w.within(r2)) sum += (phi[j] - phi[i]) * s.w(std::sqrt(r2));
  }
  return sum;
}

/// Divergence <div u>_i = d / n0 * sum_j (u_j - u_i) . r_ij / |r_ij|^2 w_ij over accepted neighbours.
template <int Dim, class Accept = AnyNeighbor>
Real divergence_at(Index i, const Stencil<Dim>& s, std::span<const Vec<Dim>> u, Real n0, Accept accept = {}) {
  Real sum = 0;
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    if (!accept(j)) continue;
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (s.w.within(r2)) sum += (u[j] - u[i]).dot(r) / r2 * s.w(std::sqrt(r2));
  }
  return Dim / n0 * sum;
}

/// n_i and <div u>_i over one row in one pass, each neighbour's weight computed once: the values of
/// number_density_at and divergence_at (radius and row of `s`, reference n0 `n0_div`) to the bit, for the
/// divergence-free terms, which need both at the same positions.
struct DensityAndDivergence {
  Real density = 0;
  Real divergence = 0;
};

template <int Dim>
DensityAndDivergence density_and_divergence_at(Index i, const Stencil<Dim>& s, std::span<const Vec<Dim>> u,
                                               Real n0_div) {
  Real n = 0, sum = 0;
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (!s.w.within(r2)) continue;
    const Real wij = s.w(std::sqrt(r2));
    n += wij;
    sum += (u[j] - u[i]).dot(r) / r2 * wij;
  }
  return {n, Dim / n0_div * sum};
}

/// Which pressure the gradient subtracts from P_j.
enum class GradientReference {
  minimum,  ///< Phat_i, the smallest pressure among i and its neighbours (paper Eq. 2): keeps particles apart
  own,      ///< P_i: the consistent form, exact for linear fields with the corrective matrix
};

/// Smallest pressure among i and its accepted neighbours within the kernel radius (Phat_i of paper Eq. 2).
template <int Dim, class Accept = AnyNeighbor>
Real minimum_pressure_at(Index i, const Stencil<Dim>& s, std::span<const Real> p, Accept accept = {}) {
  Real lowest = p[i];
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    if (!accept(j)) continue;
    if (s.w.within((s.x[j] - xi).squaredNorm())) lowest = std::min(lowest, p[j]);
  }
  return lowest;
}

/// Gradient sum g_i = sum_j (P_j - P_ref) r_ij / |r_ij|^2 w_ij over accepted neighbours; the zeroth-order
/// gradient (paper Eq. 2) is d / n0 * g_i, the high-order one (Eq. 3) C_i g_i.
template <int Dim, class Accept = AnyNeighbor>
Vec<Dim> gradient_sum_at(Index i, const Stencil<Dim>& s, std::span<const Real> p, Real p_ref,
                         Accept accept = {}) {
  Vec<Dim> sum = Vec<Dim>::Zero();
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    if (!accept(j)) continue;
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (s.w.within(r2)) sum += ((p[j] - p_ref) / r2 * s.w(std::sqrt(r2))) * r;
  }
  return sum;
}

/// Moment matrix M_i = sum_j w_ij (r_ij / |r_ij|) (x) (r_ij / |r_ij|) over accepted neighbours; its inverse
/// is the corrective matrix C_i of the high-order gradient (paper Eq. 4, Wang et al. 2017).
template <int Dim, class Accept = AnyNeighbor>
Mat<Dim> moment_matrix_at(Index i, const Stencil<Dim>& s, Accept accept = {}) {
  Mat<Dim> m = Mat<Dim>::Zero();
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    if (!accept(j)) continue;
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (s.w.within(r2)) m += (s.w(std::sqrt(r2)) / r2) * (r * r.transpose());
  }
  return m;
}

/// Neighbourhood centroid deviation |sum_j w_ij r_ij| / sum_j w_ij (Tsukamoto et al. 2016) and the neighbour
/// count.
struct CentroidDeviation {
  Real deviation = 0;  ///< [m]
  Index neighbors = 0;
};

template <int Dim, class Accept = AnyNeighbor>
CentroidDeviation centroid_deviation_at(Index i, const Stencil<Dim>& s, Accept accept = {}) {
  Vec<Dim> moment = Vec<Dim>::Zero();
  Real total = 0;
  Index count = 0;
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    if (!accept(j)) continue;
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (!s.w.within(r2)) continue;
    const Real wij = s.w(std::sqrt(r2));
    moment += wij * r;
    total += wij;
    ++count;
  }
  return {total > 0 ? moment.norm() / total : std::numeric_limits<Real>::infinity(), count};
}

}  // namespace mps
