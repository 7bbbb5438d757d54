#pragma once
/// The wave makers of a run: every wall and dummy particle of a wall with a prescribed motion is placed where
/// the motion has it at a time, with the wall's velocity there (which the viscous term, the divergence of the
/// divergence-free terms and the collisions then see like any particle's velocity).
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "mps/boundary/wall.hpp"
#include "mps/core/parallel.hpp"
#include "mps/core/particle_set.hpp"
#include "mps/core/state_archive.hpp"
#include "mps/operators/surface_elevation.hpp"

namespace mps {

template <int Dim>
class MovingWalls {
 public:
  MovingWalls() = default;

  /// The walls of a case (a wall's index is its particles' group) and the particles, with the walls where
  /// they were built (at s = 0): their positions are the rest positions of the motions.
  MovingWalls(std::span<const Wall<Dim>> walls, const ParticleSet<Dim>& p) {
    bool any = false;
    for (const auto& w : walls) {
      motion_of_group_.push_back(w.motion);
      any = any || w.motion.has_value();
    }
    if (!any) {
      motion_of_group_.clear();
      return;
    }
    rest_.assign(p.size(), Vec<Dim>::Zero());
    for (Index i = 0; i < p.size(); ++i)
      if (moves(p, i)) rest_[p.id[i]] = p.position[i];
  }

  /// True when no wall moves.
  bool empty() const { return motion_of_group_.empty(); }

  /// Active absorption: for every wave maker that absorbs, the elevation at time t at its gauge, which moves
  /// with the paddle (`surface_height` over the fluid within the absorption's half width, as a water-level
  /// gauge reads it, minus the still level), and from it the paddle's correction at t + dt
  /// (Absorption::advance). Call once a step, before `place` at t + dt.
  void absorb(const ParticleSet<Dim>& p, Real t, Real dt, Real l0) {
    for (const auto& motion : motion_of_group_) {
      if (!motion || !motion->law.absorption) continue;
      Absorption& a = *motion->law.absorption;
      Vec<Dim> at = Vec<Dim>::Zero();
      at[0] = a.gauge_x + motion->law.value(t) * motion->direction[0];
      const Real top = surface_height(p, at, a.half_width, 2 * a.half_width, l0, heights_);
      a.advance(motion->law, t, dt, std::isfinite(top) ? top - a.level : 0);  // a dry gauge: no wave
    }
  }

  /// The absorbing wave makers' corrections (checkpoints).
  void save_state(StateWriter& w) const {
    w.section("moving walls");
    for (const auto& motion : motion_of_group_)
      if (motion && motion->law.absorption) {
        const Absorption& a = *motion->law.absorption;
        w.put_vector(a.times), w.put_vector(a.corrections), w.put(a.velocity), w.put(a.error);
        w.put_vector(a.recent_times), w.put_vector(a.recent_errors);
      }
  }
  void load_state(StateReader& r) {
    r.section("moving walls");
    for (const auto& motion : motion_of_group_)
      if (motion && motion->law.absorption) {
        Absorption& a = *motion->law.absorption;
        r.get_vector(a.times), r.get_vector(a.corrections), r.get(a.velocity), r.get(a.error);
        r.get_vector(a.recent_times), r.get_vector(a.recent_errors);
      }
  }

  /// Places the moving walls' particles at time t [s].
  void place(ParticleSet<Dim>& p, Real t) const {
    if (empty()) return;
    parallel_for(p.n_active(), [&](Index i) {
      if (!moves(p, i)) return;
      const auto [x, v] = motion_of_group_[p.group[i]]->place(rest_[p.id[i]], t);
      p.position[i] = x;
      p.velocity[i] = v;
    });
  }

 private:
  bool moves(const ParticleSet<Dim>& p, Index i) const {
    const ParticleKind k = p.kind[i];
    const auto g = p.group[i];
    return (k == ParticleKind::wall || k == ParticleKind::dummy) && g >= 0 &&
           g < static_cast<std::int32_t>(motion_of_group_.size()) && motion_of_group_[g].has_value();
  }

  std::vector<std::optional<WallMotion<Dim>>> motion_of_group_;  ///< by wall index; empty when nothing moves
  std::vector<Vec<Dim>> rest_;                                   ///< rest position by particle id
  std::vector<Real> heights_;                                    ///< work space of `absorb`
};

}  // namespace mps
