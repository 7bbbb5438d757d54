#pragma once
/// A rigid body that moves in the x-y plane (2D: sway, heave and roll): what the case gives (mass, moment of
/// inertia, centre of mass, degrees of freedom) and its state (its rigid frame, core/rigid_frame.hpp, with
/// the centre of mass as the reference point; the fluid's force and moment on it). Angles are
/// counter-clockwise positive inside the solver; the roll sensor reports the angle clockwise positive, as the
/// Hadzic data do (docs/case-format.md).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "mps/core/rigid_frame.hpp"

namespace mps {

/// Which of the three planar motions a body is free to make.
struct BodyFreedom {
  bool sway = true;   ///< x translation
  bool heave = true;  ///< y translation
  bool roll = true;   ///< rotation about z
};

/// What the case says of a body, per unit span in 2D.
template <int Dim>
struct RigidBody {
  std::string name;                    ///< its name in the case
  std::string key;                     ///< where the case defines it, e.g. "body[0]"
  Real mass = 0;                       ///< [kg/m]
  Real inertia = 0;                    ///< about the centre of mass [kg m^2/m]
  Vec<Dim> centre = Vec<Dim>::Zero();  ///< centre of mass at the start [m]
  Real angle = 0;  ///< at the start (its particles are built turned), counter-clockwise [rad]
  BodyFreedom free;
  Real added_mass = 0;            ///< c: the estimate of the added mass, c m and c I, of the coupling [-]
  std::vector<Vec<Dim>> outline;  ///< its surface at the start, a closed polygon, counter-clockwise [m]

  std::string label() const { return name.empty() ? key : "'" + name + "' (" + key + ")"; }
};

/// A body's motion at one time: its frame (the centre of mass, the orientation from the start and their
/// rates) and the loads and accelerations of the last step.
template <int Dim>
struct BodyState {
  RigidFrame<Dim> frame;                      ///< reference point: the centre of mass [m]
  Vec<Dim> force = Vec<Dim>::Zero();          ///< the fluid's pressure force at the last step [N/m]
  Angular<Dim> moment = zero_angular<Dim>();  ///< its moment about the centre [N m/m]
  Vec<Dim> acceleration = Vec<Dim>::Zero();   ///< of the centre at the last step [m/s^2]
  Angular<Dim> angular_acceleration = zero_angular<Dim>();  ///< [rad/s^2]
};

/// Signed area [m^2] and centroid of a closed polygon in the x-y plane (counter-clockwise: positive area).
template <int Dim>
std::pair<Real, Vec<Dim>> polygon_area_centroid(const std::vector<Vec<Dim>>& points) {
  static_assert(Dim == 2, "a polygon of the x-y plane");
  Real area = 0;
  Vec<Dim> c = Vec<Dim>::Zero();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec<Dim>& a = points[k];
    const Vec<Dim>& b = points[(k + 1) % points.size()];
    const Real w = cross<2>(a, b);
    area += w / 2;
    c[0] += (a[0] + b[0]) * w / 6;
    c[1] += (a[1] + b[1]) * w / 6;
  }
  if (area != 0) c /= area;
  return {area, c};
}

/// Second moment of area of a closed counter-clockwise polygon about the z axis through `about` [m^4]:
/// times a density, the moment of inertia per unit span.
template <int Dim>
Real polygon_polar_moment(const std::vector<Vec<Dim>>& points, const Vec<Dim>& about) {
  static_assert(Dim == 2, "a polygon of the x-y plane");
  Real ixx = 0, iyy = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec<Dim> a = points[k] - about, b = points[(k + 1) % points.size()] - about;
    const Real w = cross<2>(a, b);
    iyy += w * (a[0] * a[0] + a[0] * b[0] + b[0] * b[0]) / 12;
    ixx += w * (a[1] * a[1] + a[1] * b[1] + b[1] * b[1]) / 12;
  }
  return ixx + iyy;
}

/// The area of a closed counter-clockwise polygon below the level y [m^2] (its part with y' < y).
template <int Dim>
Real polygon_area_below(const std::vector<Vec<Dim>>& points, Real level) {
  static_assert(Dim == 2, "a polygon of the x-y plane");
  std::vector<Vec<Dim>> clipped;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Vec<Dim>& a = points[k];
    const Vec<Dim>& b = points[(k + 1) % points.size()];
    const bool a_in = a[1] <= level, b_in = b[1] <= level;
    if (a_in) clipped.push_back(a);
    if (a_in != b_in) clipped.push_back(a + (level - a[1]) / (b[1] - a[1]) * (b - a));
  }
  return clipped.size() < 3 ? 0 : polygon_area_centroid<Dim>(clipped).first;
}

}  // namespace mps
