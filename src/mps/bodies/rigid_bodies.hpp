#pragma once
/// The floating bodies of a run (docs/architecture.md, "Floating bodies"): each body's particles (kind rigid,
/// group = the body's index) are moved rigidly with it and carry its rigid velocity, which the viscous term,
/// the divergence of the divergence-free terms and the collisions then see like any particle's velocity; the
/// body is moved by the pressure force and moment of the fluid on its surface particles, its weight, and
/// impulses where it touches a wall or another body.
///
/// One step, in the order the semi-implicit step calls it:
///   predict   before the fluid's prediction: every body placed where its velocity takes it,
///             c* = c^n + dt V^n, theta* = theta^n + dt omega^n, so that the pressure solve sees it where the
///             fluid will be;
///   advance   after the correction: F = sum_i F_i, M = sum_i (x_i - c*) x F_i over its surface particles,
///             F_i = sum_f (P_i - d_f n_f . grad P_i) A_f n_f over the faces f of the outline the particle
///             stands behind (A_f the length of face it stands for, n_f the unit normal into the body, d_f
///             its distance behind the face): the pressure just solved, carried from the particle to the
///             surface along the gradient (the first layer sits l0 / 2 inside; without this the buoyancy of a
///             box at its draft of 0.034 m came out 10% low at l0 = 0.005 m); then semi-implicit (symplectic)
///             Euler, V^{n+1} = V^n + dt (F / m + g), omega^{n+1} = omega^n + dt M / I, the contact impulses,
///             and c^{n+1} = c^n + dt V^{n+1}, theta^{n+1} = theta^n + dt omega^{n+1}; the particles placed
///             there.
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "mps/bodies/rigid_body.hpp"
#include "mps/core/parallel.hpp"
#include "mps/core/particle_set.hpp"
#include "mps/core/state_archive.hpp"
#include "mps/neighbors/neighbor_list.hpp"

namespace mps {

/// How contacts between a body and a wall or another body are resolved: at the velocity level, like the
/// fluid's collisions. A body particle closer than `distance` to a wall, dummy or other body's particle and
/// approaching it gets an impulse along the line between them that leaves `restitution` of the approach
/// velocity (Gauss-Seidel over the contacts, `passes` sweeps).
struct ContactSettings {
  Real distance = 0.8;     ///< [m] (the step passes the collision distance times l0)
  Real restitution = 0.2;  ///< [-]
  int passes = 4;
};

template <int Dim>
class RigidBodies {
 public:
  RigidBodies() = default;

  /// The bodies of a case and the particles as built (each body's particles are rigid particles whose group
  /// is its index); `l0` [m] picks the surface particles: those closer than l0 to the body's outline.
  RigidBodies(std::span<const RigidBody<Dim>> bodies, const ParticleSet<Dim>& p, Real l0)
      : bodies_(bodies.begin(), bodies.end()) {
    if (bodies_.empty()) return;
    state_.resize(bodies_.size());
    for (std::size_t b = 0; b < bodies_.size(); ++b) state_[b].centre = bodies_[b].centre;
    offset_.assign(p.size(), Vec<Dim>::Zero());
    area_.assign(p.size(), Vec<Dim>::Zero());
    reach_.assign(p.size(), Mat<Dim>::Zero());
    for (Index i = 0; i < p.size(); ++i)
      if (is_body_particle(p, i)) offset_[p.id[i]] = p.position[i] - bodies_[p.group[i]].centre;
    // each segment's length shared by the particles closer than l0 to it that project onto it
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      const auto& outline = bodies_[b].outline;
      for (std::size_t s = 0; s < outline.size(); ++s) {
        const Vec<Dim> a = outline[s], e = outline[(s + 1) % outline.size()] - a;
        const Real length = e.norm();
        if (!(length > 0)) continue;
        const Vec<Dim> t = e / length;
        Vec<Dim> inward = Vec<Dim>::Zero();  // counter-clockwise outline: the body is on the left
        inward[0] = -t[1];
        inward[1] = t[0];
        std::vector<std::pair<Index, Real>> near;  // particle, distance behind the face
        for (Index i = 0; i < p.size(); ++i) {
          if (!is_body_particle(p, i) || p.group[i] != static_cast<std::int32_t>(b)) continue;
          const Vec<Dim> r = p.position[i] - a;
          const Real u = r.dot(t) / length;
          if (u < 0 || u > 1) continue;
          const Real d = r.dot(inward);
          if (d >= 0 && d < l0) near.push_back({i, d});
        }
        for (const auto& [i, d] : near) {
          const Real share = length / near.size();
          area_[p.id[i]] += share * inward;
          reach_[p.id[i]] += (share * d) * inward * inward.transpose();
        }
      }
    }
  }

  bool empty() const { return bodies_.empty(); }
  std::span<const RigidBody<Dim>> bodies() const { return bodies_; }
  /// Each body's state at the end of the last step (at the start before the first).
  std::span<const BodyState<Dim>> states() const { return state_; }

  /// Each body's state (checkpoints); the rest is the case's.
  void save_state(StateWriter& w) const {
    w.section("bodies");
    w.put<std::uint64_t>(state_.size());
    for (const auto& s : state_) {
      w.put(s.centre), w.put(s.angle), w.put(s.velocity), w.put(s.omega);
      w.put(s.force), w.put(s.moment), w.put(s.acceleration), w.put(s.angular_acceleration);
    }
  }

  void load_state(StateReader& r) {
    r.section("bodies");
    if (r.get<std::uint64_t>() != state_.size())
      throw StateError("the checkpoint holds another number of bodies than the case");
    for (auto& s : state_) {
      r.get(s.centre), r.get(s.angle), r.get(s.velocity), r.get(s.omega);
      r.get(s.force), r.get(s.moment), r.get(s.acceleration), r.get(s.angular_acceleration);
    }
  }

  /// Places every body's particles at its state (at the start of a run).
  void place(ParticleSet<Dim>& p) const { place(p, state_); }

  /// Before the fluid's prediction: each body where its present velocity takes it in dt.
  void predict(ParticleSet<Dim>& p, Real dt) {
    if (empty()) return;
    predicted_ = state_;
    for (auto& s : predicted_) {
      s.centre += dt * s.velocity;
      s.angle += dt * s.omega;
    }
    place(p, predicted_);
  }

  /// After the correction: the fluid's force and moment from the pressure just solved (`gradient(i)` is
  /// grad P at particle i), the bodies' new velocities (`gravity` in force, fluid velocities damped by
  /// `damping` are damped alike), the contacts, and the particles placed at the new positions. Returns the
  /// number of contact impulses.
  template <class Gradient>
  Index advance(ParticleSet<Dim>& p, Real dt, const Vec<Dim>& gravity, Real damping, NeighborView neighbors,
                const ContactSettings& contact, Gradient&& gradient) {
    if (empty()) return 0;
    const std::size_t n_bodies = bodies_.size();
    std::vector<Vec<Dim>> force(n_bodies, Vec<Dim>::Zero());
    std::vector<Real> moment(n_bodies, 0);
    std::vector<Mat<Dim>> rotation(n_bodies, Mat<Dim>::Identity());  // R of each body's predicted angle
    for (std::size_t b = 0; b < n_bodies; ++b) {
      rotation[b](0, 0) = rotation[b](1, 1) = std::cos(predicted_[b].angle);
      rotation[b](1, 0) = std::sin(predicted_[b].angle);
      rotation[b](0, 1) = -rotation[b](1, 0);
    }
    // in particle order, on one thread: the sums' bits do not depend on the thread count
    for (Index i = 0; i < p.n_active(); ++i) {
      if (!is_body_particle(p, i)) continue;
      const Vec<Dim>& a = area_[p.id[i]];
      if (a.isZero() || p.free_surface[i])
        continue;  // a surface particle (dry, or at the water line) carries nothing
      const auto b = p.group[i];
      // A_f n_f and A_f d_f n_f n_f^T turned with the body: R a, R B R^T
      const Mat<Dim>& r = rotation[b];
      const Vec<Dim> f =
          p.pressure[i] * (r * a) - r * reach_[p.id[i]] * r.transpose() * Vec<Dim>(gradient(i));
      force[b] += f;
      moment[b] += cross_z<Dim>(Vec<Dim>(p.position[i] - predicted_[b].centre), f);
    }
    std::vector<BodyState<Dim>> next = state_;
    for (std::size_t b = 0; b < n_bodies; ++b) {
      const RigidBody<Dim>& body = bodies_[b];
      BodyState<Dim>& s = next[b];
      s.force = force[b];
      s.moment = moment[b];
      // (m + m_a) a^{n+1} = F + m g + m_a a^n: an estimate of the added mass m_a = c m taken to the left side
      // (and back, at the last step's acceleration, on the right): unchanged where the acceleration is
      // steady, it stops the explicit coupling from overshooting when the fluid the body drags is heavier
      // than the body
      const Real c = body.added_mass;
      const Vec<Dim> acceleration =
          (force[b] + body.mass * gravity + c * body.mass * s.acceleration) / ((1 + c) * body.mass);
      const Real angular = (moment[b] + c * body.inertia * s.angular_acceleration) / ((1 + c) * body.inertia);
      if (body.free.sway) s.velocity[0] += dt * acceleration[0];
      if (body.free.heave) s.velocity[1] += dt * acceleration[1];
      if (body.free.roll) s.omega += dt * angular;
      s.acceleration = acceleration;
      s.angular_acceleration = angular;
      if (damping > 0) {
        s.velocity *= 1 - damping;
        s.omega *= 1 - damping;
      }
    }
    const Index contacts = resolve_contacts(p, next, neighbors, contact);
    for (std::size_t b = 0; b < n_bodies; ++b) {
      next[b].centre = state_[b].centre + dt * next[b].velocity;
      next[b].angle = state_[b].angle + dt * next[b].omega;
    }
    state_ = std::move(next);
    place(p, state_);
    return contacts;
  }

 private:
  bool is_body_particle(const ParticleSet<Dim>& p, Index i) const {
    return p.kind[i] == ParticleKind::rigid && p.group[i] >= 0 &&
           p.group[i] < static_cast<std::int32_t>(bodies_.size());
  }

  void place(ParticleSet<Dim>& p, std::span<const BodyState<Dim>> states) const {
    parallel_for(p.n_active(), [&](Index i) {
      if (!is_body_particle(p, i)) return;
      const BodyState<Dim>& s = states[p.group[i]];
      const Vec<Dim> r = turn<Dim>(offset_[p.id[i]], s.angle);
      p.position[i] = s.centre + r;
      p.velocity[i] = s.velocity + spin<Dim>(s.omega, r);
    });
  }

  /// Inverse of the effective mass of body b at lever arm r along n, with its held motions.
  Real inverse_mass(std::size_t b, const Vec<Dim>& r, const Vec<Dim>& n) const {
    const RigidBody<Dim>& body = bodies_[b];
    const Real rn = cross_z<Dim>(r, n);
    return ((body.free.sway ? n[0] * n[0] : 0) + (body.free.heave ? n[1] * n[1] : 0)) / body.mass +
           (body.free.roll ? rn * rn / body.inertia : 0);
  }

  void apply_impulse(std::size_t b, BodyState<Dim>& s, const Vec<Dim>& r, const Vec<Dim>& j) const {
    const RigidBody<Dim>& body = bodies_[b];
    if (body.free.sway) s.velocity[0] += j[0] / body.mass;
    if (body.free.heave) s.velocity[1] += j[1] / body.mass;
    if (body.free.roll) s.omega += cross_z<Dim>(r, j) / body.inertia;
  }

  /// Velocity-level impulses where a body particle approaches a wall, dummy or other body's particle closer
  /// than the contact distance (the particles are at the predicted positions).
  Index resolve_contacts(const ParticleSet<Dim>& p, std::vector<BodyState<Dim>>& next, NeighborView neighbors,
                         const ContactSettings& contact) const {
    struct Pair {
      Index i, j;
      std::int32_t body, other;  ///< other: -1 for a wall
      Vec<Dim> n;                ///< unit, from i to j
    };
    std::vector<Pair> pairs;
    const Real d2 = contact.distance * contact.distance;
    for (Index i = 0; i < p.n_active(); ++i) {
      if (!is_body_particle(p, i)) continue;
      for (Index j : neighbors.of(i)) {
        const ParticleKind kj = p.kind[j];
        if (kj == ParticleKind::fluid) continue;
        const bool other_body = is_body_particle(p, j);
        if (other_body && p.group[j] <= p.group[i]) continue;  // its own particles; each pair of bodies once
        if (!other_body && kj == ParticleKind::rigid) continue;
        const Vec<Dim> r = p.position[j] - p.position[i];
        const Real r2 = r.squaredNorm();
        if (!(r2 < d2) || r2 <= 0) continue;
        pairs.push_back({i, j, p.group[i], other_body ? p.group[j] : -1, r / std::sqrt(r2)});
      }
    }
    Index impulses = 0;
    for (int pass = 0; pass < contact.passes; ++pass) {
      Index this_pass = 0;
      for (const Pair& c : pairs) {
        BodyState<Dim>& s = next[c.body];
        const Vec<Dim> ri = p.position[c.i] - predicted_[c.body].centre;
        Vec<Dim> uj = p.velocity[c.j];
        Vec<Dim> rj = Vec<Dim>::Zero();
        if (c.other >= 0) {
          rj = p.position[c.j] - predicted_[c.other].centre;
          uj = next[c.other].velocity + spin<Dim>(next[c.other].omega, rj);
        }
        const Vec<Dim> ui = s.velocity + spin<Dim>(s.omega, ri);
        const Real vn = (uj - ui).dot(c.n);
        if (vn >= 0) continue;
        const Real w = inverse_mass(c.body, ri, c.n) + (c.other >= 0 ? inverse_mass(c.other, rj, c.n) : 0);
        if (!(w > 0)) continue;
        const Real magnitude = -(1 + contact.restitution) * vn / w;  // > 0, pushes i away from j
        apply_impulse(c.body, s, ri, Vec<Dim>(-magnitude * c.n));
        if (c.other >= 0) apply_impulse(c.other, next[c.other], rj, Vec<Dim>(magnitude * c.n));
        ++this_pass;
      }
      impulses += this_pass;
      if (this_pass == 0) break;
    }
    return impulses;
  }

  std::vector<RigidBody<Dim>> bodies_;
  std::vector<BodyState<Dim>> state_;      ///< at the end of the last step
  std::vector<BodyState<Dim>> predicted_;  ///< where `predict` placed the bodies in this step
  std::vector<Vec<Dim>> offset_;           ///< by particle id: position relative to the centre at the start
  std::vector<Vec<Dim>> area_;             ///< by particle id: sum_f A_f n_f at the start [m]
  std::vector<Mat<Dim>> reach_;            ///< by particle id: sum_f A_f d_f n_f n_f^T at the start [m^2]
};

}  // namespace mps
