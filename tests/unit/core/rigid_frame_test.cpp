#include "mps/core/rigid_frame.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "mps/boundary/wall_motion.hpp"

namespace mps {
namespace {

constexpr Real pi = std::numbers::pi;

// A frame's velocity of a body-fixed point is the time derivative of where the frame places it: central
// differences of `place` over a step of the frame's own motion, in 2D and 3D.
template <int Dim>
void expect_velocity_is_the_derivative(const RigidFrame<Dim>& f, const Vec<Dim>& offset) {
  const Real h = 1e-6;
  RigidFrame<Dim> ahead = f, behind = f;
  ahead.position += h * f.velocity, behind.position -= h * f.velocity;
  ahead.orientation = f.orientation.advanced(f.omega, h);
  behind.orientation = f.orientation.advanced(Angular<Dim>(-f.omega), h);
  const Vec<Dim> derivative = (ahead.place(offset) - behind.place(offset)) / (2 * h);
  const Vec<Dim> x = f.place(offset);
  EXPECT_LT((f.velocity_at(Vec<Dim>(x - f.position)) - derivative).norm(), 1e-8);
  EXPECT_LT((f.offset_of(x) - offset).norm(), 1e-14);  // the inverse of `place`
}

TEST(RigidFrame, TwoDimensionalFramePlacesTurnsAndMovesPoints) {
  RigidFrame<2> f;
  f.position = {0.3, -0.2};
  f.orientation = Orientation<2>::about(pi / 2);
  EXPECT_LT((f.place(Vec<2>(1, 0)) - Vec<2>(0.3, 0.8)).norm(), 1e-15);  // x turned onto y
  EXPECT_LT((f.orientation.matrix() * Vec<2>(0.4, 0.7) - f.orientation.apply(Vec<2>(0.4, 0.7))).norm(),
            1e-15);
  f.velocity = {0.1, 0.05};
  f.omega = 2.0;
  EXPECT_LT((f.velocity_at(Vec<2>(0, 1)) - Vec<2>(0.1 - 2.0, 0.05)).norm(), 1e-15);  // omega e_z x e_y
  expect_velocity_is_the_derivative<2>(f, Vec<2>(0.25, -0.6));
  // a frame at rest that does not turn places a point exactly
  RigidFrame<2> still;
  still.position = {0.5, 0};
  EXPECT_EQ(still.place(Vec<2>(0.1, 0.2)), Vec<2>(0.6, 0.2));
  EXPECT_EQ(still.velocity_at(Vec<2>(0.1, 0.2)), Vec<2>(0, 0));
}

TEST(RigidFrame, ThreeDimensionalFrameAboutZIsTheTwoDimensionalOne) {
  const Real angle = 0.37, omega = -1.3;
  RigidFrame<2> f2;
  RigidFrame<3> f3;
  f2.position = {0.2, 0.1}, f3.position = {0.2, 0.1, 0.4};
  f2.velocity = {0.3, -0.2}, f3.velocity = {0.3, -0.2, 0};
  f2.orientation = Orientation<2>::about(angle), f3.orientation = Orientation<3>::about(Vec<3>(0, 0, angle));
  f2.omega = omega, f3.omega = {0, 0, omega};
  const Vec<2> r2(0.5, -0.25);
  const Vec<3> r3(0.5, -0.25, 0.7);
  const Vec<3> x3 = f3.place(r3), v3 = f3.velocity_at(Vec<3>(x3 - f3.position));
  const Vec<2> x2 = f2.place(r2), v2 = f2.velocity_at(Vec<2>(x2 - f2.position));
  EXPECT_LT((x3.head<2>() - x2).norm(), 1e-15);
  EXPECT_NEAR(x3[2], 0.4 + 0.7, 1e-15);
  EXPECT_LT((v3.head<2>() - v2).norm(), 1e-15);
  EXPECT_NEAR(v3[2], 0, 1e-15);
  expect_velocity_is_the_derivative<3>(f3, r3);
}

// A turn at a constant angular velocity, in many small steps, is the turn by omega t about omega's axis; the
// quaternion stays a unit one.
TEST(RigidFrame, ThreeDimensionalOrientationIntegratesASteadySpin) {
  const Vec<3> omega = Vec<3>(1, -2, 0.5).normalized() * 3.0;
  Orientation<3> o;
  const Real dt = 1e-3;
  for (int n = 0; n < 1000; ++n) o = o.advanced(omega, dt);
  const Orientation<3> exact = Orientation<3>::about(Vec<3>(omega * 1.0));
  EXPECT_NEAR(o.q.norm(), 1, 1e-14);
  EXPECT_LT((o.matrix() - exact.matrix()).norm(), 1e-12);
  EXPECT_LT((o.apply(omega) - omega).norm(), 1e-12);  // the axis stays
  EXPECT_LT((o.inverse_apply(o.apply(Vec<3>(0.1, 0.2, 0.3))) - Vec<3>(0.1, 0.2, 0.3)).norm(), 1e-15);
  // a rotation matrix: orthogonal, determinant one
  EXPECT_LT((o.matrix() * o.matrix().transpose() - Mat<3>::Identity()).norm(), 1e-14);
  EXPECT_NEAR(o.matrix().determinant(), 1, 1e-14);
  expect_velocity_is_the_derivative<3>(RigidFrame<3>{Vec<3>(1, 2, 3), o, Vec<3>(0.1, 0, -0.2), omega},
                                       Vec<3>(0.3, -0.1, 0.2));
}

// A flap across a 3D tank's width (hinged on the floor along y) turns in the x-z plane as the 2D flap turns
// in its x-y plane: the same law gives the same motion of the same point, with z for y.
TEST(RigidFrame, ThreeDimensionalFlapTurnsAsTheTwoDimensionalOne) {
  WallMotion<2> flap2;
  WallMotion<3> flap3;
  flap2.kind = WallMotion<2>::Kind::rotation, flap3.kind = WallMotion<3>::Kind::rotation;
  flap2.hinge = {0.1, 0.0}, flap3.hinge = {0.1, 0.5, 0.0};
  for (MotionLaw* law : {&flap2.law, &flap3.law}) law->amplitude = 0.2, law->omega = 3.0;
  for (const Real t : {0.0, 0.3, 0.77, 1.4}) {
    const auto [x2, v2] = flap2.place(Vec<2>(0.1, 0.35), t);
    const auto [x3, v3] = flap3.place(Vec<3>(0.1, 0.9, 0.35), t);
    EXPECT_LT((Vec<2>(x3[0], x3[2]) - x2).norm(), 1e-15) << "t = " << t;
    EXPECT_NEAR(x3[1], 0.9, 1e-15);
    EXPECT_LT((Vec<2>(v3[0], v3[2]) - v2).norm(), 1e-14) << "t = " << t;
    EXPECT_NEAR(v3[1], 0, 1e-15);
    EXPECT_LT((flap3.rest_of(x3, t) - Vec<3>(0.1, 0.9, 0.35)).norm(), 1e-15);
    const Vec<3> n3 = flap3.turn(Vec<3>::UnitX(), t);
    const Vec<2> n2 = flap2.turn(Vec<2>::UnitX(), t);
    EXPECT_LT((Vec<2>(n3[0], n3[2]) - n2).norm(), 1e-15);
  }
  // a 3D piston is the same frame translating
  WallMotion<3> piston;
  piston.law.amplitude = 0.05, piston.law.omega = 2.0;
  const auto [x, v] = piston.place(Vec<3>(0, 0.3, 0.2), 0.6);
  EXPECT_EQ(x, Vec<3>(piston.law.value(0.6), 0.3, 0.2));
  EXPECT_EQ(v, Vec<3>(piston.law.rate(0.6), 0, 0));
}

}  // namespace
}  // namespace mps
