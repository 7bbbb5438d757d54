// Floating bodies: the polygon properties, the pressure force of still water (Archimedes, exactly, with the
// pressure carried to the surface), free fall and held motions, rigid placement, and contacts that stop a
// body at a wall.
#include "mps/bodies/rigid_bodies.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "mps/cases/geometry.hpp"
#include "mps/neighbors/neighbor_search.hpp"

namespace mps {
namespace {

constexpr Real l0 = 0.01;

std::vector<Vec<2>> rectangle(Vec<2> lower, Vec<2> upper) {
  return {lower, {upper[0], lower[1]}, upper, {lower[0], upper[1]}};
}

TEST(BodyPolygon, AreaCentroidInertiaAndTheAreaBelowALevel) {
  const auto box = rectangle({1, 2}, {1.1, 2.05});
  const auto [area, centroid] = polygon_area_centroid<2>(box);
  EXPECT_NEAR(area, 0.005, 1e-15);
  EXPECT_NEAR(centroid[0], 1.05, 1e-12);
  EXPECT_NEAR(centroid[1], 2.025, 1e-12);
  // I = m (a^2 + b^2) / 12 for a uniform rectangle: the Hadzic box, 3.4 kg/m, has 3.54e-3 about its centre
  // only with its 3D inertia; uniform it has 3.4 (0.1^2 + 0.05^2) / 12 = 3.54e-3 as well
  EXPECT_NEAR(3.4 / area * polygon_polar_moment<2>(box, centroid), 3.4 * (0.01 + 0.0025) / 12, 1e-12);
  EXPECT_NEAR(polygon_area_below<2>(box, 2.034), 0.1 * 0.034, 1e-12);
  EXPECT_NEAR(polygon_area_below<2>(box, 1.9), 0, 1e-15);
  EXPECT_NEAR(polygon_area_below<2>(box, 3), area, 1e-15);
}

/// A rectangular body of particles (as the case builder makes it) and what a step needs around it.
struct OneBody {
  ParticleSet<2> p;
  std::vector<RigidBody<2>> specs;
  RigidBodies<2> bodies;
  NeighborSearch<2> search{{2.1 * l0}, {}};

  explicit OneBody(Vec<2> lower, Vec<2> upper, Real mass, BodyFreedom free = {}, Real angle = 0,
                   bool floor = false) {
    Geometry<2> g;
    if (floor) g.walls.push_back(box_wall({-0.5, 0}, {0.5, 1}, true, 1, 2));
    const Vec<2> centre = 0.5 * (lower + upper);
    g.bodies.push_back({rectangle(lower, upper), centre, angle});
    p = build_particles(g, l0);
    RigidBody<2> b;
    b.name = "box";
    b.mass = mass;
    b.inertia = mass * ((upper - lower).squaredNorm()) / 12;
    b.centre = centre;
    b.free = free;
    b.outline = placed_outline(g.bodies[0]);
    specs.push_back(b);
    bodies = RigidBodies<2>(specs, p, l0);
    search.update(p, false, true);
  }
  Index advance(Real dt, Vec<2> g, const std::function<Vec<2>(Index)>& gradient) {
    bodies.predict(p, dt);
    search.update(p, false, true);
    return bodies.advance(p, dt, g, 0, search.list(2.1 * l0), ContactSettings{0.8 * l0, 0.2, 4}, gradient);
  }
};

TEST(RigidBodies, StillWaterPushesUpByTheWeightOfTheDisplacedWaterExactly) {
  // a 0.10 x 0.05 m box with its bottom 0.034 m below a water line at y = 0.2: P = rho g (0.2 - y) carried
  // from each surface particle to the surface by the exact gradient gives rho g 0.034 x 0.10 up, no sway, no
  // moment
  const Real rho = 1000, g = 9.81;
  OneBody s({0.25, 0.166}, {0.35, 0.216}, 3.4);
  for (Index i = 0; i < s.p.size(); ++i)
    s.p.pressure[i] = std::max<Real>(0, rho * g * (0.2 - s.p.position[i][1]));
  const auto gradient = [&](Index i) {
    return s.p.position[i][1] < 0.2 ? Vec<2>(0, -rho * g) : Vec<2>(0, 0);
  };
  s.advance(1e-4, {0, -g}, gradient);
  const auto& state = s.bodies.states()[0];
  // the particles above the water line read 0 and carry no gradient: the top face's share of the side faces
  // above y = 0.2 is 0, and the row that straddles the water line is carried by its own pressure
  EXPECT_NEAR(state.force[1], rho * g * 0.034 * 0.10, 0.005 * rho * g * 0.034 * 0.10);
  EXPECT_NEAR(state.force[0], 0, 1e-9);
  EXPECT_NEAR(state.moment, 0, 1e-9);
}

TEST(RigidBodies, WithoutPressureABodyFallsFreelyUnlessItsHeaveIsHeld) {
  const auto none = [](Index) { return Vec<2>(0, 0); };
  OneBody s({0.0, 0.5}, {0.1, 0.55}, 3.4);
  const Real dt = 1e-3;
  for (int k = 0; k < 100; ++k) s.advance(dt, {0, -9.81}, none);
  const auto& state = s.bodies.states()[0];
  EXPECT_NEAR(state.frame.velocity[1], -9.81 * 0.1, 1e-12);
  // symplectic Euler: y = -g dt^2 k (k + 1) / 2 after k steps
  EXPECT_NEAR(state.frame.position[1] - 0.525, -9.81 * dt * dt * 100 * 101 / 2, 1e-12);
  EXPECT_NEAR(state.frame.velocity[0], 0, 1e-15);
  OneBody held({0.0, 0.5}, {0.1, 0.55}, 3.4, BodyFreedom{true, false, true});
  for (int k = 0; k < 100; ++k) held.advance(dt, {0, -9.81}, none);
  EXPECT_EQ(held.bodies.states()[0].frame.position[1], 0.525);
}

TEST(RigidBodies, ParticlesMoveRigidlyAndCarryTheRigidVelocity) {
  const auto none = [](Index) { return Vec<2>(0, 0); };
  OneBody s({0.0, 0.0}, {0.1, 0.05}, 3.4, BodyFreedom{true, true, true}, 0.3);
  const auto before = s.p.position;
  // spin it: a torque from a pressure on one corner particle only
  for (int k = 0; k < 50; ++k) {
    for (Index i = 0; i < s.p.size(); ++i) s.p.pressure[i] = s.p.id[i] == 0 ? 1e3 : 0;
    s.advance(1e-3, {0, 0}, none);
  }
  const auto& state = s.bodies.states()[0];
  EXPECT_GT(std::abs(state.frame.omega), 0);
  for (Index i = 0; i < s.p.size(); ++i) {
    for (Index j = i + 1; j < s.p.size(); j += 17)
      EXPECT_NEAR((s.p.position[i] - s.p.position[j]).norm(), (before[s.p.id[i]] - before[s.p.id[j]]).norm(),
                  1e-12);
    const Vec<2> r = s.p.position[i] - state.frame.position;
    EXPECT_NEAR((s.p.velocity[i] - state.frame.velocity - spin<2>(state.frame.omega, r)).norm(), 0, 1e-12);
  }
}

TEST(RigidBodies, AContactStopsABodyFallingOntoAFloor) {
  const auto none = [](Index) { return Vec<2>(0, 0); };
  // the box's bottom particles at 0.0115 m, the floor's first layer at -0.005 m: 1.65 l0 apart
  OneBody s({-0.05, 0.0065}, {0.05, 0.0565}, 3.4, {}, 0, true);
  Index contacts = 0;
  Real lowest = 1;
  for (int k = 0; k < 400; ++k) {
    contacts += s.advance(1e-3, {0, -9.81}, none);
    for (Index i = 0; i < s.p.size(); ++i)
      if (s.p.kind[i] == ParticleKind::rigid) lowest = std::min(lowest, s.p.position[i][1]);
  }
  EXPECT_GT(contacts, 0);
  EXPECT_GT(lowest, -0.005 + 0.5 * l0);  // never through the floor's first layer
  EXPECT_LT(std::abs(s.bodies.states()[0].frame.velocity[1]), 0.05);
}

}  // namespace
}  // namespace mps
