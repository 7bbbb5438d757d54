#pragma once
/// Prescribed rigid motions of walls (wave makers): a translation along a direction (a piston) or a rotation
/// about a hinge (a flap), by a displacement or an angle that is a function of time: a sine (with an optional
/// ramp) or a series (linear interpolation).
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include "mps/core/rigid_frame.hpp"

namespace mps {

struct MotionLaw;

/// Active absorption at a piston (Schaffer & Klopman 2000, "Review of multidirectional active wave absorption
/// methods", J. Waterway, Port, Coastal, Ocean Eng. 126(2); the AWAS of DualSPHysics, Altomare et al. 2017,
/// Coastal Engineering 127). In linear theory a paddle moving into the water at U(t) sends out the wave
/// eta = G_p U (G_p = H / (S omega), the transfer function over omega: h / c in shallow water) and piles up a
/// near field in phase with its displacement s that dies away as exp(-k_n x) (the evanescent modes, Dean &
/// Dalrymple 1991 section 6.2: `piston_near_field`). So the elevation its own wave has at the gauge, a
/// distance d in front of it, is eta_T(t) = G_p U_0(t - d / c) + N(d) s_0(t) (U_0, s_0 its uncorrected
/// motion), and what the gauge reads beyond it, e = eta_M - eta_T, is the wave coming back (with its
/// reflection). The paddle gives way to it: its displacement into the water gets a correction c with
///   dc/dt = -e~ / G_p - c / tau_d,
/// e~ the error less its mean over the last `window` (a whole number of periods: a wave has none, while the
/// gauge's reading of a column of particles and the mean level near a paddle are off by a few mm, which
/// integrated would walk the paddle away) and through a first-order low-pass filter of time constant tau_f
/// (the particles' jitter of a fraction of l0 is not a wave), and tau_d a slow pull back to the uncorrected
/// motion, against drift. The gauge is read from `start` on (a paddle started at full speed makes a near
/// field and a front that its linear steady wave does not have). With the gauge at the paddle this is
/// DualSPHysics's AWAS (dU = sqrt(g / h) (eta_T - eta_M) in shallow water). The correction is a history of
/// the steps done, shared by every copy of the motion (the walls, the wall sensors, the moving walls), and it
/// is part of a checkpoint.
struct Absorption {
  Real progressive = 0;  ///< G_p = H / (S omega) [s]
  Real near_field = 0;   ///< N(d) [-]
  Real delay = 0;        ///< d / c [s]
  Real filter_time = 0;  ///< tau_f [s]
  Real drift_time = 0;   ///< tau_d [s]
  Real window = 0;       ///< the span of the error's running mean [s]
  Real start = 0;        ///< the time from which the gauge is read [s] (the wave maker's start-up is no wave)
  Real into_water = 1;   ///< +1 when the motion's direction points into the water, -1 when away
  Real gauge_x = 0;      ///< where eta_M is measured, at rest: x of the point in front of the paddle [m]
  Real level = 0;        ///< the still-water level eta is measured from [m]
  Real half_width = 0;   ///< of the column of fluid the elevation is read in [m]
  std::vector<Real> times{0}, corrections{0};  ///< c (along the motion's direction) after every step [s, m]
  Real velocity = 0;                           ///< dc/dt over the last step [m/s]
  Real error = 0;                              ///< e~ after the last step [m]
  std::vector<Real> recent_times, recent_errors;  ///< the unfiltered error over the last `window` [s, m]

  /// c(t): the history's, carried on at the last step's rate beyond it.
  Real correction_at(Real t) const {
    if (!(t < times.back())) return corrections.back() + velocity * (t - times.back());
    if (!(t > times.front())) return corrections.front();
    const std::size_t k = step_of(t);
    const Real w = (t - times[k]) / (times[k + 1] - times[k]);
    return corrections[k] + w * (corrections[k + 1] - corrections[k]);
  }
  /// dc/dt at t.
  Real rate_at(Real t) const {
    if (!(t < times.back()) || times.size() < 2) return velocity;
    if (!(t > times.front())) return 0;
    const std::size_t k = step_of(t);
    return (corrections[k + 1] - corrections[k]) / (times[k + 1] - times[k]);
  }
  /// The step [times[k], times[k + 1]) that holds t, for times.front() < t < times.back().
  std::size_t step_of(Real t) const {
    return static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
  }
  /// eta_T(t) [m] of the uncorrected law.
  inline Real target(const MotionLaw& law, Real t) const;
  /// One step: from the elevation measured at t, the correction at t + dt.
  inline void advance(const MotionLaw& law, Real t, Real dt, Real measured);
};

/// A displacement [m] or an angle [rad] as a function of time.
struct MotionLaw {
  enum class Form { sine, series };
  Form form = Form::sine;
  // sine: s(t) = -A r(t) sin(omega t + phase), r the ramp (1 - cos(pi t / T_r)) / 2 for t < T_r, 1 after
  Real amplitude = 0;  ///< A [m or rad]
  Real omega = 0;      ///< [rad/s]
  Real phase = 0;      ///< [rad]
  Real ramp = 0;       ///< T_r [s]; 0: none
  // series: s at the given times, linear in between, held before the first and after the last
  std::vector<Real> times;   ///< [s], increasing
  std::vector<Real> values;  ///< [m or rad]
  /// active absorption (a piston's sine or wave law only); shared by the copies of the motion
  std::shared_ptr<Absorption> absorption;

  /// s(t), with the absorption's correction
  Real value(Real t) const {
    return absorption ? base_value(t) + absorption->correction_at(t) : base_value(t);
  }
  /// ds/dt, with the absorption's correction
  Real rate(Real t) const { return absorption ? base_rate(t) + absorption->rate_at(t) : base_rate(t); }

  /// s(t) of the law itself
  Real base_value(Real t) const {
    if (form == Form::sine) return -amplitude * ramp_factor(t) * std::sin(omega * t + phase);
    if (times.empty()) return 0;
    if (!(t > times.front())) return values.front();
    if (!(t < times.back())) return values.back();
    const auto [k, w] = bracket(t);
    return values[k] + w * (values[k + 1] - values[k]);
  }
  /// ds/dt of the law itself
  Real base_rate(Real t) const {
    if (form == Form::sine)
      return -amplitude * (ramp_rate(t) * std::sin(omega * t + phase) +
                           ramp_factor(t) * omega * std::cos(omega * t + phase));
    const auto [k, w] = bracket(t);
    return k < 0 ? 0 : (values[k + 1] - values[k]) / (times[k + 1] - times[k]);
  }

 private:
  Real ramp_factor(Real t) const {
    if (!(ramp > 0) || t >= ramp) return 1;
    return t <= 0 ? 0 : 0.5 * (1 - std::cos(std::numbers::pi * t / ramp));
  }
  Real ramp_rate(Real t) const {
    if (!(ramp > 0) || t >= ramp || t <= 0) return 0;
    return 0.5 * std::numbers::pi / ramp * std::sin(std::numbers::pi * t / ramp);
  }
  /// The interval [times[k], times[k + 1]] that holds t and the weight of its end, or k = -1 outside the
  /// series.
  std::pair<std::ptrdiff_t, Real> bracket(Real t) const {
    if (times.size() < 2 || t < times.front() || t > times.back()) return {-1, 0};
    const auto at = std::upper_bound(times.begin(), times.end(), t) - times.begin();
    const std::ptrdiff_t k = std::min<std::ptrdiff_t>(at - 1, static_cast<std::ptrdiff_t>(times.size()) - 2);
    return {k, (t - times[k]) / (times[k + 1] - times[k])};
  }
};

inline Real Absorption::target(const MotionLaw& law, Real t) const {
  const Real rate = t > delay ? law.base_rate(t - delay) : 0;  // the wave front has not reached the gauge
  return into_water * (progressive * rate + near_field * law.base_value(t));
}

inline void Absorption::advance(const MotionLaw& law, Real t, Real dt, Real measured) {
  // a resumed run, or a second call at the same time, replaces the history after t
  while (times.size() > 1 && times.back() > t + 1e-12) times.pop_back(), corrections.pop_back();
  while (!recent_times.empty() && recent_times.back() > t - 1e-12)
    recent_times.pop_back(), recent_errors.pop_back();
  if (t < start) {  // not yet: the correction stays as it is
    const Real c = correction_at(t);
    velocity = 0;
    times.push_back(t + dt);
    corrections.push_back(c);
    return;
  }
  recent_times.push_back(t), recent_errors.push_back(measured - target(law, t));
  std::size_t first = 0;
  while (recent_times[first] < t - window + 1e-12) ++first;
  recent_times.erase(recent_times.begin(), recent_times.begin() + static_cast<std::ptrdiff_t>(first));
  recent_errors.erase(recent_errors.begin(), recent_errors.begin() + static_cast<std::ptrdiff_t>(first));
  Real mean = 0;
  for (const Real x : recent_errors) mean += x;
  mean /= static_cast<Real>(recent_errors.size());
  const Real e = recent_errors.back() - mean;
  error += (1 - std::exp(-dt / filter_time)) * (e - error);
  const Real c = correction_at(t);
  velocity = -into_water * error / progressive - c / drift_time;
  times.push_back(t + dt);
  corrections.push_back(c + dt * velocity);
}

/// A rigid motion of a wall: a frame (core/rigid_frame.hpp) that translates, x(t) = rest + s(t) e, or turns
/// about the hinge by the angle s(t) about `axis` (in 2D counter-clockwise positive in the x-y plane; in 3D
/// about the axis through the hinge, by default -y, so that a flap across a 3D tank's width turns in its x-z
/// plane as the 2D flap does in its x-y plane).
template <int Dim>
struct WallMotion {
  enum class Kind { translation, rotation };
  Kind kind = Kind::translation;
  Vec<Dim> direction = Vec<Dim>::UnitX();  ///< unit vector e of a translation
  Vec<Dim> hinge = Vec<Dim>::Zero();       ///< the point a rotation turns about [m]
  Angular<Dim> axis = default_axis();      ///< unit axis of a rotation
  MotionLaw law;

  /// The wall's frame at time t: its reference point (the hinge of a rotation, the origin of a
  /// translation), orientation and velocities.
  RigidFrame<Dim> frame(Real t) const {
    const Real s = law.value(t), rate = law.rate(t);
    RigidFrame<Dim> f;
    if (kind == Kind::translation) {
      f.position = s * direction;
      f.velocity = rate * direction;
    } else {
      f.position = hinge;
      f.orientation = Orientation<Dim>::about(Angular<Dim>(s * axis));
      f.omega = rate * axis;
    }
    return f;
  }
  /// Position and velocity at time t of the wall's point that is at `rest` when s = 0.
  std::pair<Vec<Dim>, Vec<Dim>> place(const Vec<Dim>& rest, Real t) const {
    const RigidFrame<Dim> f = frame(t);
    const Vec<Dim> x = f.place(kind == Kind::translation ? rest : Vec<Dim>(rest - hinge));
    return {x, f.velocity_at(Vec<Dim>(x - f.position))};
  }
  /// The point at rest that is at x at time t (the inverse of `place`).
  Vec<Dim> rest_of(const Vec<Dim>& x, Real t) const {
    const Vec<Dim> offset = frame(t).offset_of(x);
    return kind == Kind::translation ? offset : Vec<Dim>(hinge + offset);
  }
  /// A direction at rest (a wall normal) turned with the wall at time t.
  Vec<Dim> turn(const Vec<Dim>& n, Real t) const { return frame(t).orientation.apply(n); }

 private:
  static Angular<Dim> default_axis() {
    if constexpr (Dim == 2)
      return 1;
    else
      return -Vec<3>::UnitY();
  }
};

}  // namespace mps
