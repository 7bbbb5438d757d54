#pragma once
/// Particle shifting (Xu et al. 2009; Lind et al. 2012, in the MPS form of Duan et al. 2019): after the
/// correction a fluid particle moves a little down the gradient of the particle concentration, which evens
/// out the disorder that otherwise grows in water at rest (docs/validation.md). Off by default.
#include <cmath>
#include <cstdint>
#include <span>

#include "mps/core/particle_kind.hpp"
#include "mps/operators/point_operators.hpp"

namespace mps {

struct ShiftingSettings {
  /// A of the shift dr_i = -A l0^2 <grad C>_i [-]; 0 turns shifting off
  Real coefficient = 0;
  Real limit = 0.1;  ///< largest shift of one step, in units of l0
};

/// The shift of fluid particle i: dr = -A l0^2 <grad C>_i, with the concentration gradient
/// <grad C>_i = d / n0 sum_j r_ij / |r_ij|^2 w_ij over every neighbour (fluid, wall, dummy, body; zero on a
/// regular lattice, pointing to where the neighbours crowd), at most `limit` l0 long. A free-surface particle
/// does not move (its gradient is that of the missing water above it); a particle with free-surface
/// neighbours moves only along the surface: the part of dr along the outward normal n (the weighted mean
/// direction to those neighbours) is removed, so that shifting neither pulls the surface in nor pushes it
/// out.
template <int Dim>
Vec<Dim> shift_at(Index i, const Stencil<Dim>& s, std::span<const ParticleKind> kind,
                  std::span<const std::uint8_t> surface, Real n0, Real l0, const ShiftingSettings& settings) {
  if (kind[i] != ParticleKind::fluid || surface[i]) return Vec<Dim>::Zero();
  Vec<Dim> gradient = Vec<Dim>::Zero(), outward = Vec<Dim>::Zero();
  const Vec<Dim> xi = s.x[i];
  for (Index j : s.neighbors.of(i)) {
    const Vec<Dim> r = s.x[j] - xi;
    const Real r2 = r.squaredNorm();
    if (!s.w.within(r2) || !(r2 > 0)) continue;
    const Real w = s.w(std::sqrt(r2));
    gradient += (w / r2) * r;
    if (surface[j] && kind[j] == ParticleKind::fluid) outward += w * r;
  }
  Vec<Dim> dr = (-settings.coefficient * l0 * l0 * Dim / n0) * gradient;
  const Real outward_norm = outward.norm();
  if (outward_norm > 0) {
    const Vec<Dim> n = outward / outward_norm;
    dr -= dr.dot(n) * n;
  }
  const Real length = dr.norm(), longest = settings.limit * l0;
  return length > longest ? Vec<Dim>(dr * (longest / length)) : dr;
}

}  // namespace mps
