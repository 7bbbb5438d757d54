#pragma once
/// Close-approach collision model (Koshizuka et al. 1998; Lee et al. 2011), on by default: a fluid particle
/// closer than the collision distance to another particle loses the approaching part of their relative
/// velocity, with a restitution coefficient. It is applied to the predicted state, before the pressure
/// solve, as in Lee et al. and PolyMPS.
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "mps/core/parallel.hpp"
#include "mps/core/particle_kind.hpp"
#include "mps/operators/point_operators.hpp"

namespace mps {

struct CollisionSettings {
  /// On by default: without it, pairs of splash particles (both on the free surface, so without pressure)
  /// close in until one becomes an isolated unknown whose pressure throws the other out (docs/validation.md)
  bool enabled = true;
  Real distance = 0.8;     ///< collision distance in units of l0 [-]
  Real restitution = 0.2;  ///< restitution coefficient e [-]
  /// Jacobi passes at most, each on the velocities the last one left, until no pair approaches: one pass
  /// resolves each pair as if alone, so a particle pushed off one neighbour can be pushed into another (at a
  /// moving piston's foot, into the floor: docs/validation.md)
  int passes = 4;
};

/// Velocity change of fluid particle i from its collisions: for every neighbour j closer than `distance` [m]
/// and approaching (v_n = (u_j - u_i) . n < 0, n = r_ij / |r_ij|), du_i = f (1 + e) v_n n, with f = 1/2
/// against another fluid particle (equal masses) and 1 against a wall, dummy or body particle (held fixed).
template <int Dim>
Vec<Dim> collision_velocity_change_at(Index i, std::span<const Vec<Dim>> x, std::span<const Vec<Dim>> u,
                                      std::span<const ParticleKind> kind, NeighborView neighbors,
                                      Real distance, Real restitution, Index& collisions) {
  Vec<Dim> du = Vec<Dim>::Zero();
  const Real d2 = distance * distance;
  for (Index j : neighbors.of(i)) {
    const Vec<Dim> r = x[j] - x[i];
    const Real r2 = r.squaredNorm();
    if (!(r2 < d2) || r2 <= 0) continue;
    const Vec<Dim> n = r / std::sqrt(r2);
    const Real vn = (u[j] - u[i]).dot(n);
    if (vn >= 0) continue;
    const Real share = kind[j] == ParticleKind::fluid ? Real(0.5) : Real(1);
    du += (share * (1 + restitution) * vn) * n;
    ++collisions;
  }
  return du;
}

/// Work space of `apply_collisions`, reused from call to call.
template <int Dim>
struct CollisionScratch {
  std::vector<Vec<Dim>> du;
  std::vector<Index> changed, candidates;
  std::vector<std::uint8_t> marked;
};

/// Applies the collision model to the fluid particles among the first `n`: velocities change by du and
/// positions by dt du, in up to `passes` Jacobi passes. The first pass looks at every fluid particle; each
/// later one only at the particles whose velocity the last pass changed and their fluid neighbours (nothing
/// else can have an approaching pair left), and the passes stop when none collides. Returns the number of
/// colliding pairs seen from the fluid side, over all passes.
template <int Dim>
Index apply_collisions(Index n, std::span<Vec<Dim>> x, std::span<Vec<Dim>> u,
                       std::span<const ParticleKind> kind, NeighborView neighbors, Real distance,
                       Real restitution, Real dt, int passes, CollisionScratch<Dim>& s) {
  s.du.resize(n);
  std::span<const Vec<Dim>> xc(x.data(), x.size()), uc(u.data(), u.size());
  const auto change_at = [&](Index i, Index& c) {
    s.du[i] = kind[i] == ParticleKind::fluid
                  ? collision_velocity_change_at<Dim>(i, xc, uc, kind, neighbors, distance, restitution, c)
                  : Vec<Dim>::Zero();
  };
  Index total = parallel_sum<Index>(n, [&](Index i) -> Index {
    Index c = 0;
    change_at(i, c);
    return c;
  });
  if (total == 0) return 0;
  parallel_for(n, [&](Index i) {
    u[i] += s.du[i];
    x[i] += dt * s.du[i];
  });
  s.changed.clear();
  for (Index i = 0; i < n; ++i)
    if (!s.du[i].isZero()) s.changed.push_back(i);
  s.marked.assign(n, 0);
  for (int pass = 1; pass < passes && !s.changed.empty(); ++pass) {
    s.candidates.clear();
    const auto mark = [&](Index i) {
      if (kind[i] == ParticleKind::fluid && !s.marked[i]) {
        s.marked[i] = 1;
        s.candidates.push_back(i);
      }
    };
    for (Index i : s.changed) {
      mark(i);
      for (Index j : neighbors.of(i)) mark(j);
    }
    const Index m = static_cast<Index>(s.candidates.size());
    const Index found = parallel_sum<Index>(m, [&](Index k) -> Index {
      Index c = 0;
      change_at(s.candidates[k], c);
      return c;
    });
    for (Index i : s.candidates) s.marked[i] = 0;
    if (found == 0) break;
    total += found;
    parallel_for(m, [&](Index k) {
      const Index i = s.candidates[k];
      u[i] += s.du[i];
      x[i] += dt * s.du[i];
    });
    s.changed.clear();
    for (Index i : s.candidates)
      if (!s.du[i].isZero()) s.changed.push_back(i);
  }
  return total;
}

}  // namespace mps
