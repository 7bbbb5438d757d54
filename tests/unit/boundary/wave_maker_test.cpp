// Wave makers: linear theory against docs/method.md section 7's formulas, motion laws, rigid motions and the
// moving walls.
#include <memory>
#include <numbers>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "mps/boundary/moving_walls.hpp"
#include "mps/boundary/wave_theory.hpp"

namespace mps {
namespace {

constexpr Real g = 9.81;

TEST(WaveTheory, TheDispersionRelationHolds) {
  for (Real h : {0.05, 0.3, 2.0, 50.0})
    for (Real T : {0.5, 1.3, 4.0}) {
      const LinearWave w(T, h, g);
      EXPECT_NEAR(w.omega() * w.omega(), g * w.k * std::tanh(w.k * h), 1e-12 * w.omega() * w.omega())
          << h << " " << T;
    }
  // docs/method.md section 6.1: the wave-impact tank's wave, about 1.96 m long in 0.30 m of water
  const LinearWave w(1.3, 0.3, g);
  EXPECT_NEAR(w.length(), 1.964, 0.002);
  EXPECT_NEAR(w.kh(), 0.960, 0.001);
  // group velocity: c / 2 in deep water, c in shallow water
  EXPECT_NEAR(LinearWave(1.0, 100.0, g).group_velocity() / LinearWave(1.0, 100.0, g).celerity(), 0.5, 1e-6);
  EXPECT_NEAR(LinearWave(100.0, 0.1, g).group_velocity() / LinearWave(100.0, 0.1, g).celerity(), 1.0, 1e-3);
}

TEST(WaveTheory, PistonAndFlapTransferFunctions) {
  const LinearWave w(1.3, 0.3, g);
  const Real kh = w.kh();
  // the paper's piston: A = 0.05048 m gives H of about 0.0954 m (docs/method.md sections 6.1 and 7, issue 14)
  EXPECT_NEAR(2 * 0.05048 * piston_height_per_stroke(kh), 0.0954, 0.0002);
  // docs/method.md section 7's flap hinged on the floor
  const Real s = std::sinh(kh), c = std::cosh(kh);
  EXPECT_NEAR(flap_height_per_stroke(w.k, 0.3, 0.0),
              4 * s * (kh * s - c + 1) / (kh * (std::sinh(2 * kh) + 2 * kh)), 1e-14);
  // a hinge above the floor against the transfer integral k int_-h^0 f(z) cosh k(h + z) dz of the paddle
  // profile f (1 at the still-water level, 0 at the hinge and below), times 4 sinh kh / (sinh 2kh + 2kh)
  for (Real l : {0.0, 0.05, 0.15, 0.25}) {
    const int n = 200000;
    Real integral = 0;
    for (int i = 0; i < n; ++i) {
      const Real y = (i + 0.5) * 0.3 / n;  // height above the floor
      const Real f = y > l ? (y - l) / (0.3 - l) : 0;
      integral += f * std::cosh(w.k * y) * 0.3 / n;
    }
    EXPECT_NEAR(flap_height_per_stroke(w.k, 0.3, l), 4 * s / (std::sinh(2 * kh) + 2 * kh) * w.k * integral,
                1e-9)
        << l;
  }
  // the piston pushes the whole depth: it makes a higher wave than any flap of the same stroke
  EXPECT_GT(piston_height_per_stroke(kh), flap_height_per_stroke(w.k, 0.3, 0.0));
}

TEST(MotionLaw, SineWithARampAndItsRate) {
  MotionLaw law;
  law.amplitude = 0.05;
  law.omega = 2 * std::numbers::pi / 1.3;
  law.phase = 0.3;
  law.ramp = 2.0;
  EXPECT_DOUBLE_EQ(law.value(0), 0);
  EXPECT_NEAR(law.value(3.0), -0.05 * std::sin(law.omega * 3.0 + 0.3), 1e-15);  // after the ramp
  for (Real t : {0.1, 1.0, 1.9, 2.5, 7.0}) {
    const Real h = 1e-6;
    EXPECT_NEAR(law.rate(t), (law.value(t + h) - law.value(t - h)) / (2 * h), 1e-7) << t;
  }
}

TEST(MotionLaw, SeriesInterpolatesAndHoldsItsEnds) {
  MotionLaw law;
  law.form = MotionLaw::Form::series;
  law.times = {0.0, 1.0, 3.0};
  law.values = {0.0, 2.0, -2.0};
  EXPECT_DOUBLE_EQ(law.value(0.5), 1.0);
  EXPECT_DOUBLE_EQ(law.value(2.0), 0.0);
  EXPECT_DOUBLE_EQ(law.value(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(law.value(5.0), -2.0);
  EXPECT_DOUBLE_EQ(law.rate(0.5), 2.0);
  EXPECT_DOUBLE_EQ(law.rate(2.5), -2.0);
  EXPECT_DOUBLE_EQ(law.rate(5.0), 0.0);
}

TEST(WallMotion, RotationIsRigidAndItsVelocityIsTheRateOfItsPosition) {
  WallMotion<2> flap;
  flap.kind = WallMotion<2>::Kind::rotation;
  flap.hinge = {0.2, 0.1};
  flap.law.amplitude = 0.3;
  flap.law.omega = 3.0;
  const Vec<2> a(0.2, 0.6), b(0.17, 0.35);
  for (Real t : {0.0, 0.4, 1.1}) {
    const auto [xa, va] = flap.place(a, t);
    const auto [xb, vb] = flap.place(b, t);
    EXPECT_NEAR((xa - xb).norm(), (a - b).norm(), 1e-14);  // rigid
    EXPECT_NEAR((xa - flap.hinge).norm(), (a - flap.hinge).norm(), 1e-14);
    EXPECT_LT((flap.rest_of(xa, t) - a).norm(), 1e-14);  // the inverse
    const Real h = 1e-6;
    const Vec<2> fd = (flap.place(a, t + h).first - flap.place(a, t - h).first) / (2 * h);
    EXPECT_LT((va - fd).norm(), 1e-7);
    EXPECT_NEAR(flap.turn(Vec<2>(1, 0), t).norm(), 1.0, 1e-14);
  }
  // counter-clockwise positive: a positive angle turns a point above the hinge towards -x
  flap.law.phase = -std::numbers::pi / 2;  // s(0) = +A
  EXPECT_LT(flap.place(a, 0).first[0], a[0]);
  // a translation along its direction
  WallMotion<2> piston;
  piston.direction = Vec<2>(1, 0);
  piston.law.amplitude = 0.05;
  piston.law.omega = 1.0;
  EXPECT_NEAR(piston.place(a, std::numbers::pi / 2).first[0], a[0] - 0.05, 1e-15);  // x = -A sin(omega t)
}

TEST(MovingWalls, ThePistonsParticlesMoveByIdWhateverTheOrder) {
  ParticleSet<2> p;
  p.add({0.5, 0.5}, ParticleKind::fluid, 0);
  p.add({0.0, 0.005}, ParticleKind::wall, 0);  // wall 0: the piston
  p.add({-0.01, 0.005}, ParticleKind::dummy, 0);
  p.add({0.5, -0.005}, ParticleKind::wall, 1);  // wall 1: the floor
  std::vector<Wall<2>> walls(2);
  WallMotion<2> m;
  m.law.amplitude = 0.05;
  m.law.omega = 2 * std::numbers::pi / 1.3;
  walls[0].motion = m;
  MovingWalls<2> moving(walls, p);
  const std::vector<Index> order{3, 2, 1, 0};  // renumbered, as the neighbour search does
  p.permute_active(order);
  moving.place(p, 0.325);  // a quarter period: x = -A, velocity 0
  const auto by_id = [&](std::uint32_t id) {
    for (Index i = 0; i < p.size(); ++i)
      if (p.id[i] == id) return i;
    return Index(-1);
  };
  EXPECT_NEAR(p.position[by_id(1)][0], -0.05, 1e-15);
  EXPECT_NEAR(p.position[by_id(2)][0], -0.06, 1e-15);
  EXPECT_NEAR(p.velocity[by_id(1)][0], 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.position[by_id(3)][0], 0.5);  // the floor stays
  EXPECT_DOUBLE_EQ(p.position[by_id(0)][0], 0.5);  // and the fluid is not the wall's
  moving.place(p, 0.0);
  EXPECT_NEAR(p.velocity[by_id(1)][0], -0.05 * m.law.omega, 1e-15);
}

// The piston's near field (wave_theory.hpp): against its value computed independently (scipy's brentq for the
// roots, summed in Python) for the wall case's wave (T = 1.3 s, h = 0.3 m, kh = 0.960), falling away from the
// paddle; and against the continuity of the volume the paddle pushes, (S / 2) h sin(omega t) = the
// progressive wave's (H / 2) sin(omega t) / k (its integral over x in Abel's sense) plus the near field's: so
// H / S / (kh) + (1 / h) int_0^inf N(x) dx = 1, a relation between the transfer function and the modes that
// neither formula uses.
TEST(WaveTheory, ThePistonsNearFieldHoldsTheVolumeThePaddlePushes) {
  const Real h = 0.3, omega = 2 * std::numbers::pi / 1.3;
  EXPECT_NEAR(piston_near_field(omega, h, g, 0.0), 0.049841728445028, 1e-9);
  EXPECT_NEAR(piston_near_field(omega, h, g, 0.02), 0.039333986822962, 1e-12);
  EXPECT_NEAR(piston_near_field(omega, h, g, 0.3), 0.002368861445841, 1e-12);
  for (const Real kh_target : {0.3, 1.0, 2.5}) {
    const Real k = kh_target / h, w = std::sqrt(g * k * std::tanh(k * h));
    // x = h u^2 (the near field's slope is steep at the paddle), Simpson's rule over u in [0, 6]
    const int n = 2000;
    const Real du = 6.0 / n;
    Real integral = 0;
    for (int i = 0; i <= n; ++i) {
      const Real u = i * du, weight = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      integral += weight * piston_near_field(w, h, g, h * u * u) * 2 * h * u;
    }
    integral *= du / 3;
    EXPECT_NEAR(piston_height_per_stroke(kh_target) / kh_target + integral / h, 1.0, 1e-6) << kh_target;
  }
}

// Active absorption: the gauge reading the paddle's own wave (its progressive part at the delay, its near
// field) leaves the motion alone; an excess (a wave coming back) passes the low-pass filter and moves the
// paddle back at the excess over G_p; the correction is a history (interpolated between the steps, carried on
// at the last rate beyond them), the drift term pulls it back, and a copy of the motion shares it.
TEST(ActiveAbsorption, ThePaddleGivesWayToTheWaveThatComesBack) {
  auto a = std::make_shared<Absorption>();
  a->progressive = 0.19;
  a->near_field = 0.04;
  a->delay = 0.0125;
  a->filter_time = 1.3 / 20;
  a->drift_time = 13.0;
  a->window = 2.6;
  MotionLaw law;
  law.amplitude = 0.05;
  law.omega = 2 * std::numbers::pi / 1.3;
  law.absorption = a;
  const MotionLaw copy = law;
  const Real dt = 2e-3;
  // the target: nothing of the progressive wave before its delay, the near field at once
  EXPECT_EQ(a->target(law, 0.01), 0.04 * law.base_value(0.01));
  EXPECT_NEAR(a->target(law, 0.5), 0.19 * law.base_rate(0.5 - 0.0125) + 0.04 * law.base_value(0.5), 1e-16);
  // the paddle's own wave: no correction
  for (Real t = 0; t < 0.1; t += dt) a->advance(law, t, dt, a->target(law, t));
  EXPECT_EQ(a->corrections.back(), 0.0);
  EXPECT_EQ(law.value(0.05), law.base_value(0.05));
  // a wave of 0.01 m over it: the error less its running mean (the window's N samples) rises through the
  // filter by (1 - exp(-dt / tau_f)), and the paddle moves back at the filtered error over G_p (along
  // -direction, the water on +direction)
  const Real t = a->times.back();
  a->advance(law, t, dt, a->target(law, t) + 0.01);
  const auto samples = static_cast<Real>(a->recent_errors.size());
  const Real e = (1 - std::exp(-dt / a->filter_time)) * 0.01 * (1 - 1 / samples);
  EXPECT_GT(samples, 40);
  EXPECT_NEAR(a->error, e, 1e-16);
  EXPECT_NEAR(a->velocity, -e / 0.19, 1e-15);
  EXPECT_NEAR(law.value(t + dt), law.base_value(t + dt) - dt * e / 0.19, 1e-15);
  EXPECT_EQ(copy.value(t + dt), law.value(t + dt));  // the copy shares the correction
  EXPECT_NEAR(law.value(t + dt / 2), law.base_value(t + dt / 2) - dt / 2 * e / 0.19, 1e-15);
  EXPECT_NEAR(law.rate(t + dt / 2), law.base_rate(t + dt / 2) - e / 0.19, 1e-12);
  // beyond the history: the last rate carried on
  EXPECT_NEAR(a->correction_at(t + 3 * dt), -3 * dt * e / 0.19, 1e-15);
  // an offset held over the window is no wave: the error falls back to nothing
  Real s = t + dt;
  for (; s < t + a->window + 10 * a->filter_time; s += dt) a->advance(law, s, dt, a->target(law, s) + 0.01);
  EXPECT_NEAR(a->error, 0, 1e-5);
  // a wave at the paddle's frequency passes, lagged and lowered only by the filter (1 / sqrt(1 + (w
  // tau_f)^2))
  Real largest = 0;
  const Real from = s;
  for (; s < from + 3 * a->window; s += dt) {
    a->advance(law, s, dt, a->target(law, s) + 0.01 * std::sin(law.omega * s));
    if (s > from + 2 * a->window) largest = std::max(largest, std::abs(a->error));
  }
  EXPECT_NEAR(largest, 0.01 / std::hypot(1.0, law.omega * a->filter_time), 2e-4);
  // the drift term: with no error left, the correction decays at 1 / tau_d
  a->error = 0;
  a->recent_times.clear(), a->recent_errors.clear();
  s = a->times.back();
  const Real c = a->correction_at(s);
  a->advance(law, s, dt, a->target(law, s));
  EXPECT_NEAR(a->velocity, -c / 13.0, 1e-15);
  // a second step from an earlier time (a resumed run) replaces the history after it
  const std::size_t steps = a->times.size();
  a->advance(law, t, dt, a->target(law, t));
  EXPECT_LT(a->times.size(), steps);
  EXPECT_EQ(a->times.back(), t + dt);
  // facing the other way (the direction points away from the water), the correction turns
  Absorption b = *a;
  b.times = {0};
  b.corrections = {0};
  b.error = 0;
  b.recent_times.clear(), b.recent_errors.clear();
  b.into_water = -1;
  b.advance(law, 0.0, dt, b.target(law, 0.0));
  b.advance(law, dt, dt, b.target(law, dt) + 0.01);  // two samples: the error less half of it
  EXPECT_NEAR(b.velocity, (1 - std::exp(-dt / b.filter_time)) * 0.005 / 0.19, 1e-15);
  // before its start the gauge is not read
  Absorption later = b;
  later.times = {0}, later.corrections = {0}, later.velocity = 0, later.start = 1.0;
  for (Real s2 = 0; s2 < 0.5; s2 += dt) later.advance(law, s2, dt, later.target(law, s2) + 0.01);
  EXPECT_EQ(later.velocity, 0.0);
  EXPECT_EQ(later.corrections.back(), 0.0);
}

}  // namespace
}  // namespace mps
