#pragma once
/// The rigid frame every moving boundary speaks (docs/architecture.md, "Rigid frames"): a position, an
/// orientation, a linear and an angular velocity. A piston is a frame that translates, a flap one that turns
/// about its hinge, a floating body one that does both; the transform of a body-fixed point and its velocity
/// are the frame's, in 2D and in 3D alike.
///
/// Angular quantities (an angular velocity, a moment, the axis of a turn) are `Angular<Dim>`: a scalar about
/// z, counter-clockwise positive, in 2D (the x-y plane is the plane of motion); a vector in 3D. An
/// orientation is an angle in 2D and a unit quaternion in 3D.
#include <cmath>
#include <type_traits>

#include <Eigen/Geometry>

#include "mps/core/types.hpp"

namespace mps {

/// A scalar about z in 2D, a vector in 3D.
template <int Dim>
using Angular = std::conditional_t<Dim == 2, Real, Vec<3>>;

/// The zero angular quantity.
template <int Dim>
Angular<Dim> zero_angular() {
  if constexpr (Dim == 2)
    return 0;
  else
    return Vec<3>::Zero();
}

/// Whether an angular quantity is exactly zero.
template <int Dim>
bool is_zero(const Angular<Dim>& w) {
  if constexpr (Dim == 2)
    return w == 0;
  else
    return w.isZero(0);
}

/// a x b: in 2D its z component.
template <int Dim>
Angular<Dim> cross(const Vec<Dim>& a, const Vec<Dim>& b) {
  if constexpr (Dim == 2)
    return a[0] * b[1] - a[1] * b[0];
  else
    return a.cross(b);
}

/// w x r: the velocity of the point r of a frame that spins at w [rad/s] about its origin.
template <int Dim>
Vec<Dim> spin(const Angular<Dim>& w, const Vec<Dim>& r) {
  if constexpr (Dim == 2) {
    Vec<2> out;
    out[0] = -w * r[1];
    out[1] = w * r[0];
    return out;
  } else {
    return w.cross(r);
  }
}

template <int Dim>
struct Orientation;

/// A turn counter-clockwise by `angle` in the x-y plane.
template <>
struct Orientation<2> {
  Real angle = 0;  ///< [rad]

  /// The turn by the rotation vector `turn` (its z component in 2D) [rad].
  static Orientation about(Real turn) { return {turn}; }

  /// r turned (the identity exactly when the angle is zero).
  Vec<2> apply(const Vec<2>& r) const {
    if (angle == 0) return r;
    const Real c = std::cos(angle), s = std::sin(angle);
    Vec<2> out;
    out[0] = c * r[0] - s * r[1];
    out[1] = s * r[0] + c * r[1];
    return out;
  }
  /// r turned back.
  Vec<2> inverse_apply(const Vec<2>& r) const { return Orientation{-angle}.apply(r); }
  /// The rotation matrix R (R r = apply(r)).
  Mat<2> matrix() const {
    Mat<2> m;
    m(0, 0) = m(1, 1) = std::cos(angle);
    m(1, 0) = std::sin(angle);
    m(0, 1) = -m(1, 0);
    return m;
  }
  /// After a further turn at `omega` [rad/s] for dt [s].
  Orientation advanced(Real omega, Real dt) const { return {angle + dt * omega}; }
};

/// A unit quaternion.
template <>
struct Orientation<3> {
  Eigen::Quaternion<Real> q = Eigen::Quaternion<Real>::Identity();

  /// The turn by the rotation vector `turn` (the axis times the angle) [rad].
  static Orientation about(const Vec<3>& turn) {
    const Real angle = turn.norm();
    if (angle == 0) return {};
    return {Eigen::Quaternion<Real>(Eigen::AngleAxis<Real>(angle, turn / angle))};
  }

  Vec<3> apply(const Vec<3>& r) const { return q * r; }
  Vec<3> inverse_apply(const Vec<3>& r) const { return q.conjugate() * r; }
  Mat<3> matrix() const { return q.toRotationMatrix(); }
  /// After a further turn at `omega` [rad/s] (in the fixed frame) for dt [s], renormalised.
  Orientation advanced(const Vec<3>& omega, Real dt) const {
    return {(about(dt * omega).q * q).normalized()};
  }
};

/// A rigid frame: the position of its reference point, its orientation from the rest configuration and its
/// velocities. A point at `offset` from the reference point at rest is at `place(offset)`.
template <int Dim>
struct RigidFrame {
  Vec<Dim> position = Vec<Dim>::Zero();      ///< of the reference point [m]
  Orientation<Dim> orientation;              ///< from rest
  Vec<Dim> velocity = Vec<Dim>::Zero();      ///< of the reference point [m/s]
  Angular<Dim> omega = zero_angular<Dim>();  ///< [rad/s]

  /// Where the body-fixed point that is at `offset` from the reference point at rest is now.
  Vec<Dim> place(const Vec<Dim>& offset) const { return position + orientation.apply(offset); }
  /// The velocity of the body-fixed point at r = x - position from the reference point now.
  Vec<Dim> velocity_at(const Vec<Dim>& r) const {
    if (is_zero<Dim>(omega)) return velocity;
    return velocity + spin<Dim>(omega, r);
  }
  /// The rest offset of the body-fixed point that is at x now (the inverse of `place`).
  Vec<Dim> offset_of(const Vec<Dim>& x) const { return orientation.inverse_apply(Vec<Dim>(x - position)); }
};

}  // namespace mps
