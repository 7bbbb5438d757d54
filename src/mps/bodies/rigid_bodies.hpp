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
///   advance   after the correction: F = sum_i F_i, M = sum_i sum_f (y_f - c*) x F_f over its surface
///             particles, F_f = (P_i + (y_f - x_i) . grad P_i) A_f n_f over the faces f of the outline the
///             particle stands behind (A_f the length of face nearest to it, y_f that part's middle, n_f the
///             unit normal into the body): the pressure just solved, carried from the particle to the surface
///             along the gradient (the first layer sits l0 / 2 inside; without this the buoyancy of a box at
///             its draft of 0.034 m came out 10% low at l0 = 0.005 m); then semi-implicit (symplectic)
///             Euler, V^{n+1} = V^n + dt (F / m + g), omega^{n+1} = omega^n + dt M / I, the contact impulses,
///             and c^{n+1} = c^n + dt V^{n+1}, theta^{n+1} = theta^n + dt omega^{n+1}; the particles placed
///             there.
#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>
#include <type_traits>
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

/// Newton-Euler for one body over dt, its velocities first (semi-implicit Euler): the fluid's force and
/// moment about the centre of mass, its weight, the motions it is free to make, and the added-mass estimate
/// c, (m + c m) a^{n+1} = F + m g + c m a^n and (I + c I) alpha^{n+1} = M + c I alpha^n (taken to the left
/// side and back, at the last step's acceleration, on the right: unchanged where the acceleration is steady,
/// it stops the explicit coupling from overshooting when the fluid the body drags is heavier than the body);
/// then V += dt a, omega += dt alpha, both damped by `damping` alike with the fluid's.
template <int Dim>
void accelerate(const RigidBody<Dim>& body, BodyState<Dim>& s, const Vec<Dim>& force,
                const Angular<Dim>& moment, Real dt, const Vec<Dim>& gravity, Real damping) {
  s.force = force;
  s.moment = moment;
  const Real c = body.added_mass;
  const Vec<Dim> acceleration =
      (force + body.mass * gravity + c * body.mass * s.acceleration) / ((1 + c) * body.mass);
  const Angular<Dim> angular =
      (moment + c * body.inertia * s.angular_acceleration) / ((1 + c) * body.inertia);
  RigidFrame<Dim>& f = s.frame;
  if (body.free.sway) f.velocity[0] += dt * acceleration[0];
  if (body.free.heave) f.velocity[1] += dt * acceleration[1];
  if (body.free.roll) f.omega += dt * angular;
  s.acceleration = acceleration;
  s.angular_acceleration = angular;
  if (damping > 0) {
    f.velocity *= 1 - damping;
    f.omega *= 1 - damping;
  }
}

/// The positions of semi-implicit Euler, with the new velocities: c^{n+1} = c^n + dt V^{n+1},
/// theta^{n+1} = theta^n + dt omega^{n+1}.
template <int Dim>
void move(BodyState<Dim>& next, const BodyState<Dim>& now, Real dt) {
  next.frame.position = now.frame.position + dt * next.frame.velocity;
  next.frame.orientation = now.frame.orientation.advanced(next.frame.omega, dt);
}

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
    for (std::size_t b = 0; b < bodies_.size(); ++b) state_[b].frame.position = bodies_[b].centre;
    offset_.assign(p.size(), Vec<Dim>::Zero());
    area_.assign(p.size(), Vec<Dim>::Zero());
    reach_.assign(p.size(), Mat<Dim>::Zero());
    turn_.assign(p.size(), zero_angular<Dim>());
    turn_reach_.assign(p.size(), TurnReach::Zero());
    for (Index i = 0; i < p.size(); ++i)
      if (is_body_particle(p, i)) offset_[p.id[i]] = p.position[i] - bodies_[p.group[i]].centre;
    share_faces(p, l0);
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
      w.put(s.frame.position), put_orientation(w, s.frame.orientation), w.put(s.frame.velocity),
          w.put(s.frame.omega);
      w.put(s.force), w.put(s.moment), w.put(s.acceleration), w.put(s.angular_acceleration);
    }
  }

  void load_state(StateReader& r) {
    r.section("bodies");
    if (r.get<std::uint64_t>() != state_.size())
      throw StateError("the checkpoint holds another number of bodies than the case");
    for (auto& s : state_) {
      r.get(s.frame.position), get_orientation(r, s.frame.orientation), r.get(s.frame.velocity),
          r.get(s.frame.omega);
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
      s.frame.position += dt * s.frame.velocity;
      s.frame.orientation = s.frame.orientation.advanced(s.frame.omega, dt);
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
    std::vector<Angular<Dim>> moment(n_bodies, zero_angular<Dim>());
    std::vector<Mat<Dim>> rotation(n_bodies);  // R of each body's predicted orientation
    for (std::size_t b = 0; b < n_bodies; ++b) rotation[b] = predicted_[b].frame.orientation.matrix();
    // in particle order, on one thread: the sums' bits do not depend on the thread count
    for (Index i = 0; i < p.n_active(); ++i) {
      if (!is_body_particle(p, i)) continue;
      const Vec<Dim>& a = area_[p.id[i]];
      if (a.isZero() || p.free_surface[i])
        continue;  // a surface particle (dry, or at the water line) carries nothing
      const auto b = p.group[i];
      // F_i = sum_f A_f n_f (P_i + (y_f - x_i) . grad P_i), M_i = sum_f (y_f - c) x F_f: the sums turned with
      // the body (R a, R B R^T; the cross products of the turn terms are the same in every frame)
      const Mat<Dim>& r = rotation[b];
      const Vec<Dim> grad(gradient(i));
      const Vec<Dim> f = p.pressure[i] * (r * a) + r * reach_[p.id[i]] * r.transpose() * grad;
      force[b] += f;
      moment[b] += cross<Dim>(Vec<Dim>(p.position[i] - predicted_[b].frame.position), f) +
                   p.pressure[i] * turn_[p.id[i]] + turn_reach_moment(r, turn_reach_[p.id[i]], grad);
    }
    std::vector<BodyState<Dim>> next = state_;
    for (std::size_t b = 0; b < n_bodies; ++b)
      accelerate(bodies_[b], next[b], force[b], moment[b], dt, gravity, damping);
    const Index contacts = resolve_contacts(p, next, neighbors, contact);
    for (std::size_t b = 0; b < n_bodies; ++b) move(next[b], state_[b], dt);
    state_ = std::move(next);
    place(p, state_);
    return contacts;
  }

 private:
  using TurnReach = std::conditional_t<Dim == 2, Vec<2>, Mat<3>>;

  /// The face parts of every body's surface particle (2D: the bodies' outlines are polygons).
  void share_faces(const ParticleSet<Dim>& p, Real l0) {
    if constexpr (Dim == 2) {
      // each face shared by the particles closer than l0 behind it that project onto it: each gets the part
      // of the face nearest to it (from halfway to its neighbour on one side to halfway to the next; the
      // face's ends for the first and the last), and its pressure acts at that part's middle, y_f. On a face
      // whose particles stand evenly along it (a box's, built on the lattice of its own outline) that is the
      // particle's own foot, l0 / 2 in front of it; on a face the lattice meets at an angle (a polygon's
      // chine) it keeps the face's first moment exact, so that a uniform pressure has no moment.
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
          struct Near {
            Index i;
            Real u;  ///< where it projects onto the face, 0 to 1
          };
          std::vector<Near> near;
          for (Index i = 0; i < p.size(); ++i) {
            if (!is_body_particle(p, i) || p.group[i] != static_cast<std::int32_t>(b)) continue;
            const Vec<Dim> r = p.position[i] - a;
            const Real u = r.dot(t) / length;
            if (u < 0 || u > 1) continue;
            const Real d = r.dot(inward);
            if (d >= 0 && d < l0) near.push_back({i, u});
          }
          std::stable_sort(near.begin(), near.end(), [](const Near& x, const Near& y) { return x.u < y.u; });
          for (std::size_t k = 0; k < near.size(); ++k) {
            const Real from = k == 0 ? 0 : 0.5 * (near[k - 1].u + near[k].u);
            const Real to = k + 1 == near.size() ? 1 : 0.5 * (near[k].u + near[k + 1].u);
            const Real share = (to - from) * length;
            const Vec<Dim> foot = a + (0.5 * (from + to)) * e;    // y_f
            const Vec<Dim> reach = foot - p.position[near[k].i];  // y_f - x_i
            const Index id = p.id[near[k].i];
            area_[id] += share * inward;
            reach_[id] += (share * inward) * reach.transpose();
            turn_[id] += share * cross<2>(reach, inward);
            turn_reach_[id] += (share * cross<2>(reach, inward)) * reach;
          }
        }
      }
    } else {
      (void)p, (void)l0;
      throw std::invalid_argument(
          "floating bodies in 3D are not built yet (their surfaces and 6-DOF motion come with the 3D wave "
          "makers)");
    }
  }

  /// An orientation in a checkpoint: the angle in 2D, the quaternion's coefficients in 3D.
  static void put_orientation(StateWriter& w, const Orientation<Dim>& o) {
    if constexpr (Dim == 2)
      w.put(o.angle);
    else
      w.put(Eigen::Matrix<Real, 4, 1>(o.q.coeffs()));
  }
  static void get_orientation(StateReader& r, Orientation<Dim>& o) {
    if constexpr (Dim == 2) {
      r.get(o.angle);
    } else {
      Eigen::Matrix<Real, 4, 1> c;
      r.get(c);
      o.q.coeffs() = c;
    }
  }

  /// sum_f A_f ((y_f - x_i) x n_f) ((y_f - x_i) . grad P) turned with the body (R the rotation).
  static Angular<Dim> turn_reach_moment(const Mat<Dim>& r, const TurnReach& t, const Vec<Dim>& grad) {
    if constexpr (Dim == 2)
      return (r * t).dot(grad);
    else
      return r * t * r.transpose() * grad;
  }

  bool is_body_particle(const ParticleSet<Dim>& p, Index i) const {
    return p.kind[i] == ParticleKind::rigid && p.group[i] >= 0 &&
           p.group[i] < static_cast<std::int32_t>(bodies_.size());
  }

  void place(ParticleSet<Dim>& p, std::span<const BodyState<Dim>> states) const {
    parallel_for(p.n_active(), [&](Index i) {
      if (!is_body_particle(p, i)) return;
      const RigidFrame<Dim>& f = states[p.group[i]].frame;
      const Vec<Dim> r = f.orientation.apply(offset_[p.id[i]]);
      p.position[i] = f.position + r;
      p.velocity[i] = f.velocity_at(r);
    });
  }

  /// Inverse of the effective mass of body b at lever arm r along n, with its held motions.
  Real inverse_mass(std::size_t b, const Vec<Dim>& r, const Vec<Dim>& n) const {
    const RigidBody<Dim>& body = bodies_[b];
    const Angular<Dim> rn = cross<Dim>(r, n);
    Real rn2;
    if constexpr (Dim == 2)
      rn2 = rn * rn;
    else
      rn2 = rn.squaredNorm();
    return ((body.free.sway ? n[0] * n[0] : 0) + (body.free.heave ? n[1] * n[1] : 0)) / body.mass +
           (body.free.roll ? rn2 / body.inertia : 0);
  }

  void apply_impulse(std::size_t b, BodyState<Dim>& s, const Vec<Dim>& r, const Vec<Dim>& j) const {
    const RigidBody<Dim>& body = bodies_[b];
    if (body.free.sway) s.frame.velocity[0] += j[0] / body.mass;
    if (body.free.heave) s.frame.velocity[1] += j[1] / body.mass;
    if (body.free.roll) s.frame.omega += cross<Dim>(r, j) / body.inertia;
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
        const Vec<Dim> ri = p.position[c.i] - predicted_[c.body].frame.position;
        Vec<Dim> uj = p.velocity[c.j];
        Vec<Dim> rj = Vec<Dim>::Zero();
        if (c.other >= 0) {
          rj = p.position[c.j] - predicted_[c.other].frame.position;
          uj = next[c.other].frame.velocity_at(rj);
        }
        const Vec<Dim> ui = s.frame.velocity_at(ri);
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
  std::vector<Mat<Dim>> reach_;            ///< by particle id: sum_f A_f n_f (y_f - x_i)^T at the start [m^2]
  std::vector<Angular<Dim>> turn_;         ///< by particle id: sum_f A_f (y_f - x_i) x n_f [m^2]
  std::vector<TurnReach> turn_reach_;  ///< by particle id: sum_f A_f ((y_f - x_i) x n_f) (y_f - x_i)^T [m^3]
};

}  // namespace mps
