#include "mps/boundary/wall.hpp"

#include <gtest/gtest.h>

namespace mps {
namespace {

/// The open-top box of the dam break: down the left side, along the floor, up the right side (solid on the
/// right of that path, i.e. outside the tank).
Wall<2> tank() {
  Wall<2> w;
  w.key = "geometry.wall[0]";
  w.points = {{0.0, 1.0}, {0.0, 0.0}, {2.0, 0.0}, {2.0, 1.0}};
  return w;
}

TEST(Wall, PathsIntoTheSolidAndBackAreTold) {
  const auto w = tank();
  EXPECT_EQ(crossing<2>(w, {1.0, 0.05}, {1.0, -0.05}), SurfaceCrossing::into_solid);    // through the floor
  EXPECT_EQ(crossing<2>(w, {1.0, -0.05}, {1.0, 0.05}), SurfaceCrossing::out_of_solid);  // and back
  EXPECT_EQ(crossing<2>(w, {0.05, 0.5}, {-0.05, 0.5}), SurfaceCrossing::into_solid);    // the left side
  EXPECT_EQ(crossing<2>(w, {1.95, 0.5}, {2.5, 0.4}), SurfaceCrossing::into_solid);  // the right side, fast
  EXPECT_EQ(crossing<2>(w, {1.0, 0.5}, {1.2, 0.4}), SurfaceCrossing::none);         // inside the tank
  EXPECT_EQ(crossing<2>(w, {1.0, 0.5}, {1.0, 0.5}), SurfaceCrossing::none);         // at rest
}

TEST(Wall, GoingOverTheTopIsNotACrossing) {
  const auto w = tank();
  EXPECT_EQ(crossing<2>(w, {1.9, 1.05}, {2.1, 1.05}),
            SurfaceCrossing::none);                                           // over the right wall's top end
  EXPECT_EQ(crossing<2>(w, {2.1, 1.05}, {2.1, 0.5}), SurfaceCrossing::none);  // then down its outer side
  // a particle that stops exactly on the surface has crossed it, once: at the step that reaches it
  EXPECT_EQ(crossing<2>(w, {1.0, 0.1}, {1.0, 0.0}), SurfaceCrossing::into_solid);
  EXPECT_EQ(crossing<2>(w, {1.0, 0.0}, {1.0, -0.1}), SurfaceCrossing::none);
}

TEST(Wall, TheSolidSideFollowsTheCase) {
  auto w = tank();
  w.solid_on_right = false;  // the same polyline seen as a container turned inside out
  EXPECT_EQ(crossing<2>(w, {1.0, 0.05}, {1.0, -0.05}), SurfaceCrossing::out_of_solid);
  // a closed square (a box with a lid), traced as box_wall traces it: the solid outside, on the right
  Wall<2> closed;
  closed.points = {{0, 1}, {0, 0}, {1, 0}, {1, 1}};
  closed.closed = true;
  EXPECT_EQ(crossing<2>(closed, {0.5, 0.95}, {0.5, 1.05}), SurfaceCrossing::into_solid);  // through the lid
  EXPECT_EQ(crossing<2>(closed, {0.95, 0.5}, {1.05, 0.5}),
            SurfaceCrossing::into_solid);  // the closing segment
}

TEST(Wall, DistanceAndLabel) {
  auto w = tank();
  EXPECT_DOUBLE_EQ(distance_to<2>(w, {1.0, 0.25}), 0.25);
  EXPECT_DOUBLE_EQ(distance_to<2>(w, {2.0, 1.5}), 0.5);  // beyond the open end: to the end point
  EXPECT_EQ(w.label(), "geometry.wall[0]");
  w.name = "tank";
  EXPECT_EQ(w.label(), "'tank' (geometry.wall[0])");
  // 3D has no wall surfaces yet: nothing crosses, nothing is near
  Wall<3> w3;
  w3.points = {Vec<3>::Zero(), Vec<3>::UnitX()};
  EXPECT_EQ(crossing<3>(w3, Vec<3>(0.5, 0.1, 0), Vec<3>(0.5, -0.1, 0)), SurfaceCrossing::none);
}

}  // namespace
}  // namespace mps
