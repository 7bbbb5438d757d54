#pragma once
/// Motion in the x-y plane, for any dimension (the third component, if any, is left alone): a turn about z,
/// the z component of a cross product, and the velocity of a spin about z. The walls' motions and surfaces
/// and the floating bodies all turn in this plane.
#include <cmath>

#include "mps/core/types.hpp"

namespace mps {

/// `r` turned counter-clockwise by `angle` [rad] in the x-y plane.
template <int Dim>
Vec<Dim> turn(const Vec<Dim>& r, Real angle) {
  const Real c = std::cos(angle), s = std::sin(angle);
  Vec<Dim> out = r;
  out[0] = c * r[0] - s * r[1];
  out[1] = s * r[0] + c * r[1];
  return out;
}

/// The z component of a x b in the x-y plane.
template <int Dim>
Real cross_z(const Vec<Dim>& a, const Vec<Dim>& b) {
  return a[0] * b[1] - a[1] * b[0];
}

/// omega e_z x r: the velocity of the point r of a body that spins at omega [rad/s] about z.
template <int Dim>
Vec<Dim> spin(Real omega, const Vec<Dim>& r) {
  Vec<Dim> out = Vec<Dim>::Zero();
  out[0] = -omega * r[1];
  out[1] = omega * r[0];
  return out;
}

}  // namespace mps
