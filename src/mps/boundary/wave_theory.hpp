#pragma once
/// Linear (Airy) waves and the transfer functions of piston and flap wave makers (Dean & Dalrymple 1991,
/// "Water wave mechanics for engineers and scientists", ch. 6): what a wave maker of a given stroke makes,
/// and the stroke that makes a wave of a given height.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "mps/core/types.hpp"

namespace mps {

/// Wave number k [1/m] of omega^2 = g k tanh(k h) for angular frequency omega [rad/s], depth h [m], gravity
/// g.
inline Real wave_number(Real omega, Real depth, Real g) {
  // Newton's method on f(k) = g k tanh(k h) - omega^2 from the larger of the deep- and shallow-water values
  const Real deep = omega * omega / g, shallow = omega / std::sqrt(g * depth);
  Real k = std::max(deep, shallow);
  for (int it = 0; it < 100; ++it) {
    const Real t = std::tanh(k * depth);
    const Real f = g * k * t - omega * omega;
    const Real df = g * t + g * k * depth * (1 - t * t);
    const Real step = f / df;
    k -= step;
    if (std::abs(step) <= 1e-14 * k) break;
  }
  return k;
}

/// H / S of a piston wave maker, S its stroke (twice the amplitude): 4 sinh^2(kh) / (sinh 2kh + 2kh).
inline Real piston_height_per_stroke(Real kh) {
  const Real s = std::sinh(kh);
  return 4 * s * s / (std::sinh(2 * kh) + 2 * kh);
}

/// H / S of a flap wave maker hinged at `hinge_height` [m] above the floor of a depth `depth` [m], S its
/// stroke at the still-water level (2 (h - l) tan of the angle amplitude): the paddle displacement grows
/// linearly from the hinge to the surface and is zero below the hinge, so that
///   H / S = 4 sinh(kh) / (sinh 2kh + 2kh) (sinh kh + (cosh kl - cosh kh) / (k (h - l))),
/// which for a hinge on the floor (l = 0) is docs/method.md section 7's
///   4 sinh kh (kh sinh kh - cosh kh + 1) / (kh (sinh 2kh + 2kh)).
inline Real flap_height_per_stroke(Real k, Real depth, Real hinge_height) {
  const Real kh = k * depth;
  return 4 * std::sinh(kh) / (std::sinh(2 * kh) + 2 * kh) *
         (std::sinh(kh) + (std::cosh(k * hinge_height) - std::cosh(kh)) / (k * (depth - hinge_height)));
}

/// The near field of a piston wave maker (Dean & Dalrymple 1991, section 6.2): besides the progressive wave,
/// a paddle displaced by s(t) = (S / 2) sin(omega t) into water of depth h raises the surface by N(x) s(t) at
/// a distance x in front of it, the sum of the evanescent modes
///   N(x) = sum_n 4 sin^2(k_n h) / (2 k_n h + sin 2 k_n h) exp(-k_n x),
/// k_n (n = 1, 2, ...) the roots of omega^2 = -g k_n tan(k_n h) in ((n - 1/2) pi, n pi) / h; in phase with
/// the displacement (the progressive wave is in phase with the velocity). Summed until a mode adds less than
/// 1e-12 (N(0) converges as the terms fall as 1 / n^3).
inline Real piston_near_field(Real omega, Real depth, Real g, Real x) {
  const Real q = omega * omega * depth / g;  // k_n h tan(k_n h) = -q
  Real sum = 0;
  for (int n = 1; n <= 100000; ++n) {
    const Real pi = std::numbers::pi;
    Real lo = (n - 0.5) * pi, hi = n * pi;  // y tan y + q < 0 just above lo, > 0 at hi
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const Real mid = 0.5 * (lo + hi);
      (mid * std::tan(mid) + q < 0 ? lo : hi) = mid;
    }
    const Real y = 0.5 * (lo + hi), sy = std::sin(y);
    const Real term = 4 * sy * sy / (2 * y + std::sin(2 * y)) * std::exp(-y * x / depth);
    sum += term;
    if (term < 1e-12 * std::max<Real>(sum, 1e-300)) break;
  }
  return sum;
}

/// A regular linear wave of period T in water of depth h.
struct LinearWave {
  Real period = 0;  ///< T [s]
  Real depth = 0;   ///< h [m]
  Real k = 0;       ///< wave number [1/m]

  LinearWave(Real period_s, Real depth_m, Real g)
      : period(period_s), depth(depth_m), k(wave_number(2 * std::numbers::pi / period_s, depth_m, g)) {}

  Real omega() const { return 2 * std::numbers::pi / period; }
  Real kh() const { return k * depth; }
  Real length() const { return 2 * std::numbers::pi / k; }  ///< L [m]
  Real celerity() const { return omega() / k; }             ///< c [m/s]
  /// c_g = c / 2 (1 + 2kh / sinh 2kh) [m/s]
  Real group_velocity() const { return 0.5 * celerity() * (1 + 2 * kh() / std::sinh(2 * kh())); }
};

}  // namespace mps
