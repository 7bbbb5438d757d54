#pragma once
/// Free-surface detection: the number-density test, optionally refined by NPCD (Tsukamoto et al. 2016).
#include <cmath>
#include <span>

#include <Eigen/Dense>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_kind.hpp"
#include "mps/operators/point_operators.hpp"

namespace mps {

/// How free-surface particles are found.
enum class FreeSurfaceMethod {
  number_density,  ///< n*_i < beta n0
  npcd,            ///< candidates of the number-density test taken back as inner when their neighbourhood
                   ///< centroid deviation is small (Tsukamoto et al. 2016)
};

/// Where the Dirichlet condition P = 0 of the free surface is put.
enum class SurfacePressure {
  zero,          ///< at the surface particles' centres: P = 0 there (the paper's, and MPS's usual, condition;
                 ///< the column then falls short of rho g h by about rho g l0 / 2)
  extrapolated,  ///< half a spacing beyond them, where the fluid ends: each surface particle gets half a
                 ///< spacing times its inner neighbours' pressure gradient of the last step
                 ///< (extrapolated_surface_pressure)
  hydrostatic,   ///< half a spacing beyond them, with the hydrostatic gradient rho g: each surface particle
                 ///< gets the weight of half a spacing of water along its inward normal
                 ///< (hydrostatic_surface_pressure)
};

struct FreeSurfaceSettings {
  FreeSurfaceMethod method = FreeSurfaceMethod::npcd;
  SurfacePressure pressure = SurfacePressure::zero;
  /// Candidate when n*_i < beta n0 [-].
  Real beta = 0.97;
  /// NPCD: a candidate is taken back as inner when its centroid deviation is below delta l0 [-] ...
  Real npcd_delta = 0.2;
  /// ... it has at least this many neighbours within the number-density radius (a full 2D lattice has 12
  /// within 2.1 l0, a particle of a flat surface 8) ...
  Index npcd_min_neighbors = 8;
  /// ... and its number density is at least this fraction of n0 [-].
  Real npcd_min_density = 0.9;
};

/// Free-surface test of one particle that carries pressure. NPCD refines fluid particles only: the
/// neighbourhood of a wall particle is one-sided by construction (dummies behind it), so above the water line
/// its centroid can look balanced between dummies and fluid, and taking it back as inner would give it a
/// strongly negative pressure that pulls the fluid up the wall. Wall particles keep the number-density test.
template <int Dim>
bool is_free_surface(Index i, ParticleKind kind, const Stencil<Dim>& s, std::span<const Real> number_density,
                     Real n0, Real l0, const FreeSurfaceSettings& fs) {
  if (!(number_density[i] < fs.beta * n0)) return false;
  if (fs.method == FreeSurfaceMethod::number_density || kind != ParticleKind::fluid) return true;
  if (number_density[i] < fs.npcd_min_density * n0) return true;
  const CentroidDeviation c = centroid_deviation_at(i, s);
  return !(c.neighbors >= fs.npcd_min_neighbors && c.deviation < fs.npcd_delta * l0);
}

/// Dirichlet pressure of the free-surface particle i when P = 0 is put where the fluid ends, `offset` [m]
/// beyond the particle's centre (half a spacing: the fluid of a particle reaches l0 / 2 from it), rather than
/// at its centre: P_i = offset G . e, G the weighted least-squares gradient of `p` over the inner neighbours
/// (those `inner(j)` accepts within the stencil's radius) and e the unit vector from x_i to their centroid.
/// It is not clipped at 0: a clip would bias a noisy field's mean upwards (the still tank's wall force came
/// out +2.6% with it, +1.3% without). For a linear field under a flat surface this is the field's exact value
/// at the particle: P = rho g h reaches the surface particles instead of falling short by rho g l0 / 2 under
/// the whole column. The slope comes from the inner particles alone: the step between a surface particle and
/// the row under it is steeper than the field's (the surface particles' zeroth-order gradient, one-sided,
/// needs it to hold them), and extrapolating that step would overshoot. A particle without enough inner
/// neighbours to span the space (a splash) keeps P = 0.
template <int Dim, class Inner>
Real extrapolated_surface_pressure(Index i, const Stencil<Dim>& s, std::span<const Real> p, Real offset,
                                   Inner&& inner) {
  // the inner neighbours within the radius, with their offset from x_i and weight: two sweeps, the second
  // about the centroid the first finds
  const Vec<Dim> xi = s.x[i];
  const auto for_each_inner = [&](auto&& visit) {
    for (Index j : s.neighbors.of(i)) {
      if (!inner(j)) continue;
      const Vec<Dim> r = s.x[j] - xi;
      const Real r2 = r.squaredNorm();
      if (s.w.within(r2)) visit(j, r, s.w(std::sqrt(r2)));
    }
  };
  Vec<Dim> moment = Vec<Dim>::Zero();
  Real total = 0, weighted = 0;
  for_each_inner([&](Index j, const Vec<Dim>& r, Real wij) {
    moment += wij * r;
    weighted += wij * p[j];
    total += wij;
  });
  if (!(total > 0)) return 0;
  const Vec<Dim> c = moment / total;
  const Real mean = weighted / total;
  Mat<Dim> m = Mat<Dim>::Zero();
  Vec<Dim> b = Vec<Dim>::Zero();
  for_each_inner([&](Index j, const Vec<Dim>& r, Real wij) {
    const Vec<Dim> q = r - c;
    m += wij * q * q.transpose();
    b += wij * q * (p[j] - mean);
  });
  // a neighbourhood that does not span the space (all in a line) has no gradient
  const Real scale = s.w.radius * s.w.radius * total;
  if (!(m.determinant() > 1e-6 * std::pow(scale, Dim)) || !(c.norm() > 0)) return 0;
  const Vec<Dim> g = m.ldlt().solve(b);
  return offset * g.dot(c.normalized());
}

/// The pressure of a surface particle i whose P = 0 lies half a spacing (`offset` [m]) beyond it, along the
/// outward normal -e (e the unit vector from x_i towards the weighted centroid of its inner neighbours), with
/// the hydrostatic gradient: P = offset rho max(0, g . e). No step's pressure enters, so nothing of the
/// dynamic field is fed back; for still water under a flat surface it is rho g l0 / 2, the value the column
/// lacks under P = 0 at the particles. An underside (the water above, g . e < 0) and a splash without inner
/// neighbours keep P = 0.
template <int Dim, class Inner>
Real hydrostatic_surface_pressure(Index i, const Stencil<Dim>& s, Real offset, Real density,
                                  const Vec<Dim>& g, Inner&& inner) {
  const Vec<Dim> xi = s.x[i];
  Vec<Dim> moment = Vec<Dim>::Zero();
  for (Index j : s.neighbors.of(i)) {
    if (!inner(j)) continue;
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (s.w.within(r2)) moment += s.w(std::sqrt(r2)) * r;
  }
  if (!(moment.norm() > 0)) return 0;
  return offset * density * std::max(Real(0), g.dot(moment.normalized()));
}

/// Marks the free surface among the first `n` particles (dummies are never marked); returns how many are
/// marked.
template <int Dim>
Index detect_free_surface(Index n, std::span<const ParticleKind> kind, const Stencil<Dim>& s,
                          std::span<const Real> number_density, Real n0, Real l0,
                          const FreeSurfaceSettings& fs, std::span<std::uint8_t> flags) {
  return parallel_sum<Index>(n, [&](Index i) -> Index {
    const bool surface =
        carries_pressure(kind[i]) && is_free_surface(i, kind[i], s, number_density, n0, l0, fs);
    flags[i] = surface ? 1 : 0;
    return surface ? 1 : 0;
  });
}

}  // namespace mps
