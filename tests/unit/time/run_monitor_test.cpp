#include "mps/time/run_monitor.hpp"

#include <gtest/gtest.h>

#include "mps/core/error.hpp"

namespace mps {
namespace {

/// A fluid particle above the floor of an open tank, a wall particle under it, and a second fluid particle.
struct Scene {
  RunSettings<2> settings;
  ParticleSet<2> p;
  Scene() {
    settings.step.spacing = 0.01;
    settings.domain.speed_bound = 2.0;
    settings.domain.max_speed = 20.0;
    Wall<2> w;
    w.name = "tank";
    w.key = "geometry.wall[0]";
    w.points = {{0.0, 1.0}, {0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}};
    settings.walls.push_back(w);
    p.add({1.0, 0.005}, ParticleKind::fluid);
    p.add({1.0, -0.005}, ParticleKind::wall);
    p.add({1.5, 0.5}, ParticleKind::fluid);
  }
};

TEST(RunMonitor, WarnsOnceAboveTheSpeedBoundAndFailsAboveTheLimit) {
  Scene s;
  RunMonitor<2> m(s.settings, s.p);
  EXPECT_TRUE(m.after_step(1, 0.1, s.p).empty());
  s.p.velocity[2] = {3.0, 0.0};
  auto w = m.after_step(2, 0.2, s.p);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("fluid particle 2 moves at 3 m/s, faster than the speed bound 2 m/s"),
            std::string::npos);
  EXPECT_NE(w[0].find("from wall 'tank' (geometry.wall[0])"), std::string::npos) << w[0];
  EXPECT_EQ(m.checks().over_bound.step, 2);
  s.p.velocity[2] = {4.0, 0.0};
  EXPECT_TRUE(m.after_step(3, 0.3, s.p).empty());  // once
  EXPECT_EQ(m.checks().fastest.step, 3);
  EXPECT_DOUBLE_EQ(m.checks().fastest.speed, 4.0);
  s.p.velocity[2] = {30.0, 0.0};
  try {
    m.after_step(4, 0.4, s.p);
    FAIL() << "no failure above domain.max_speed";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("faster than domain.max_speed = 20 m/s"), std::string::npos)
        << e.what();
  }
}

TEST(RunMonitor, CountsParticlesThatCrossIntoAWallAndHowTheyLeave) {
  Scene s;
  RunMonitor<2> m(s.settings, s.p);
  s.p.position[0] = {1.0, -0.002};  // through the floor's surface
  auto w = m.after_step(1, 0.1, s.p);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("crossed the surface of wall 'tank' (geometry.wall[0]) into the solid"),
            std::string::npos);
  EXPECT_EQ(m.checks().wall_entries, 1);
  // particle 0 leaves through the wall, particle 2 over the top of the right wall
  s.p.position[0] = {1.0, -0.5};
  s.p.position[2] = {2.1, 1.3};
  EXPECT_TRUE(m.after_step(2, 0.2, s.p).empty());
  const Index left = m.before_loss(2, 0.2, s.p, [&](Index i) { return s.p.kind[i] == ParticleKind::fluid; });
  EXPECT_EQ(left, 2);
  EXPECT_EQ(m.checks().lost_through_walls, 1);
  EXPECT_EQ(m.checks().lost_past_walls, 1);
  EXPECT_NE(m.first_loss().find("through wall 'tank'"), std::string::npos) << m.first_loss();
}

TEST(RunMonitor, AParticleThatComesBackIsNotLostThroughTheWall) {
  Scene s;
  RunMonitor<2> m(s.settings, s.p);
  s.p.position[0] = {1.0, -0.002};
  m.after_step(1, 0.1, s.p);
  s.p.position[0] = {1.0, 0.004};  // back on the fluid side
  m.after_step(2, 0.2, s.p);
  s.p.position[0] = {2.1, 1.2};  // then over the top
  m.after_step(3, 0.3, s.p);
  m.before_loss(3, 0.3, s.p, [&](Index i) { return i == 0; });
  EXPECT_EQ(m.checks().wall_entries, 1);
  EXPECT_EQ(m.checks().lost_through_walls, 0);
  EXPECT_EQ(m.checks().lost_past_walls, 1);
}

}  // namespace
}  // namespace mps
