// 3D cases: the dimension chosen by the case file, the 3D geometry's particles and walls, the 3D sensors on a
// hydrostatic field with a known answer, and what a 3D case refuses (naming the key).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <variant>

#include <fmt/format.h>

#include "mps/boundary/moving_walls.hpp"
#include "mps/boundary/wave_theory.hpp"
#include "mps/core/error.hpp"
#include "mps/io/case.hpp"
#include "mps/sensors/sensors.hpp"

namespace mps {
namespace {

namespace fs = std::filesystem;

const std::string tank = R"(
[case]
dimension = 3
[particles]
spacing = 0.02
[fluid]
gravity = [0.0, 0.0, -9.81]
[time]
dt = 1e-3
end = 0.01
[[geometry.wall]]
name = "tank"
type = "box"
min = [0.0, 0.0, 0.0]
max = [0.4, 0.2, 0.3]
[[geometry.fluid]]
type = "box"
min = [0.0, 0.0, 0.0]
max = [0.4, 0.2, 0.2]
[[sensor]]
name = "F_end"
type = "wall_force"
wall = "tank"
component = "fx"
normal = [-1.0, 0.0, 0.0]
[[sensor]]
name = "M_end"
type = "wall_force"
wall = "tank"
component = "my"
normal = [-1.0, 0.0, 0.0]
about = [0.4, 0.0, 0.0]
[[sensor]]
name = "F_floor"
type = "wall_force"
wall = "tank"
component = "fz"
normal = [0.0, 0.0, 1.0]
[[sensor]]
name = "P_wall"
type = "wall_pressure"
wall = "tank"
point = [0.4, 0.1, 0.05]
normal = [-1.0, 0.0, 0.0]
[[sensor]]
name = "level"
type = "water_level"
position = [0.2, 0.1]
)";

AnyCase load_text(const std::string& text, const std::vector<std::string>& sets = {}) {
  const fs::path dir = fs::temp_directory_path() / ("mps_case_3d_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "case.toml") << text;
  return load_case(dir / "case.toml", sets);
}

std::vector<InputProblem> problems_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load_text(text, sets);
  } catch (const InputError& e) {
    return e.problems();
  }
  return {};
}

bool has_problem(const std::vector<InputProblem>& problems, const std::string& key, const std::string& part) {
  for (const auto& p : problems)
    if (p.key == key && p.reason.find(part) != std::string::npos) return true;
  return false;
}

/// `text` with its first `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string with(const std::string& from, const std::string& to) {
  return replaced(tank, from, to);
}

TEST(Case3d, TheCaseFileChoosesTheDimension) {
  const AnyCase any = load_text(tank);
  ASSERT_TRUE(std::holds_alternative<Case<3>>(any));
  const Case<3>& c = std::get<Case<3>>(any);
  EXPECT_EQ(c.run.step.gravity, Vec<3>(0, 0, -9.81));
  // the fluid: 20 x 10 x 10 at l0 = 0.02 m, every centre inside its box
  EXPECT_EQ(c.particles.count(ParticleKind::fluid), 2000);
  // the tank: the box of 3 layers around the inside (20 x 10 x 15), open at the top; 1 wall layer
  const Index all = (20 + 6) * (10 + 6) * (15 + 3) - 20 * 10 * 15;
  EXPECT_EQ(c.particles.count(ParticleKind::wall) + c.particles.count(ParticleKind::dummy), all);
  const Index first = (20 + 2) * (10 + 2) * (15 + 1) - 20 * 10 * 15;
  EXPECT_EQ(c.particles.count(ParticleKind::wall), first);
  // the still-water reference values from the 3D lattice, and the 3D free-surface defaults
  EXPECT_DOUBLE_EQ(c.run.step.free_surface.beta, 0.98);
  EXPECT_EQ(c.run.step.free_surface.npcd_min_neighbors, 22);
  // the tank's five faces, each with its normal into the fluid
  ASSERT_EQ(c.run.walls.size(), 1u);
  EXPECT_EQ(c.run.walls[0].faces.size(), 5u);
  // a 2D case stays 2D by default
  const std::string flat = R"(
[particles]
spacing = 0.02
[time]
dt = 1e-3
end = 0.01
[[geometry.fluid]]
min = [0.0, 0.0]
max = [0.1, 0.1]
)";
  EXPECT_TRUE(std::holds_alternative<Case<2>>(load_text(flat)));
}

TEST(Case3d, WallSensorsReadAHydrostaticFieldExactly) {
  Case<3> c = std::get<Case<3>>(load_text(tank));
  const Real rho = 1000, g = 9.81, h = 0.2, width = 0.2;
  // the hydrostatic pressure of the still water at every particle, the walls' too
  for (Index i = 0; i < c.particles.size(); ++i)
    c.particles.pressure[i] = rho * g * std::max<Real>(0, h - c.particles.position[i][2]);
  std::vector<Real> v;
  for (const auto& s : c.run.sensors) v.push_back(measure(s, c.particles, 0.02));
  // the end wall x = 0.4 m, pushed outwards (+x): rho g h^2 / 2 times its width (its particles at the heights
  // (i + 1/2) l0 sum the linear profile exactly)
  const Real force = rho * g * h * h / 2 * width;
  std::printf(
      "3D hydrostatic tank, l0 = 0.02 m: F_end %.4f N against %.4f; M_end %.4f N m against %.4f; F_floor "
      "%.4f N against %.4f; P_wall %.2f Pa against %.2f\n",
      v[0], force, v[1], rho * g * h * h * h / 6 * width, v[2], -rho * g * h * 0.4 * width, v[3],
      rho * g * (h - 0.05));
  EXPECT_NEAR(v[0], force, 0.01 * force) << "F_end " << v[0] << " against " << force;
  // its moment about the wall's foot line (y axis through (0.4, 0, 0)): r x F with F along +x at height z:
  // M_y = z F_x, i.e. rho g h^3 / 6 times the width
  const Real moment = rho * g * h * h * h / 6 * width;
  EXPECT_NEAR(v[1], moment, 0.01 * moment) << "M_end " << v[1] << " against " << moment;
  // the floor carries the water's weight, pushed down (-z): rho g h times its area, read where its particles
  // are, l0 / 2 below the face: rho g (h + l0 / 2) times the area
  const Real weight = rho * g * (h + 0.01) * 0.4 * width;
  EXPECT_NEAR(v[2], -weight, 0.01 * weight) << "F_floor " << v[2] << " against " << -weight;
  // the wall probe at z = 0.05 m: its particles l0 / 2 behind the face, within 1.5 l0 of its point
  EXPECT_NEAR(v[3], rho * g * (h - 0.05), 0.01 * rho * g * (h - 0.05));
  // the gauge at the centre reads the still level (the top particle's centre plus l0 / 2)
  EXPECT_NEAR(v[4], h, 1e-9);
}

TEST(Case3d, WallFacesAreCrossedAndMeasuredIn3d) {
  const Case<3> c = std::get<Case<3>>(load_text(tank));
  const Wall<3>& w = c.run.walls[0];
  // a path from the water through the floor goes into the solid, the way back out of it
  EXPECT_EQ(crossing(w, Vec<3>(0.2, 0.1, 0.01), Vec<3>(0.2, 0.1, -0.01)), SurfaceCrossing::into_solid);
  EXPECT_EQ(crossing(w, Vec<3>(0.2, 0.1, -0.01), Vec<3>(0.2, 0.1, 0.01)), SurfaceCrossing::out_of_solid);
  EXPECT_EQ(crossing(w, Vec<3>(0.39, 0.1, 0.1), Vec<3>(0.41, 0.1, 0.1)), SurfaceCrossing::into_solid);
  // over the open top: nothing
  EXPECT_EQ(crossing(w, Vec<3>(0.2, 0.1, 0.29), Vec<3>(0.2, 0.1, 0.35)), SurfaceCrossing::none);
  EXPECT_NEAR(distance_to(w, Vec<3>(0.2, 0.1, 0.05)), 0.05, 1e-12);
  EXPECT_NEAR(distance_to(w, Vec<3>(0.38, 0.1, 0.15)), 0.02, 1e-12);
}

TEST(Case3d, AnObstacleStandsInTheTankWithItsLayersInside) {
  const std::string obstacle = tank + R"(
[[geometry.wall]]
name = "block"
type = "obstacle"
min = [0.3, 0.06, 0.0]
max = [0.38, 0.14, 0.1]
)";
  // the water overlaps it: refused, with the way out
  EXPECT_TRUE(has_problem(problems_of(obstacle), "geometry.fluid[0]", "overlaps the obstacle 'block'"));
  const Case<3> c = std::get<Case<3>>(load_text(obstacle, {"geometry.fluid[0].clip_to_walls=true"}));
  Index block = 0, inside = 0;
  for (Index i = 0; i < c.particles.size(); ++i)
    if (c.particles.group[i] == 1 && c.particles.kind[i] != ParticleKind::fluid) ++block;
  for (Index i = 0; i < c.particles.size(); ++i) {
    const Vec<3>& x = c.particles.position[i];
    if (c.particles.kind[i] == ParticleKind::fluid && x[0] > 0.295 && x[0] < 0.385 && x[1] > 0.055 &&
        x[1] < 0.145 && x[2] < 0.105)
      ++inside;
  }
  // 4 x 4 x 5 lattice points, every one within 3 layers of a face that has layers (it stands on the floor)
  EXPECT_EQ(block, 4 * 4 * 5);
  EXPECT_EQ(inside, 0);
  // its faces: the top and four sides (none on the floor)
  EXPECT_EQ(c.run.walls[1].faces.size(), 5u);
  // outside the tank: refused
  EXPECT_TRUE(has_problem(problems_of(tank + R"(
[[geometry.wall]]
type = "obstacle"
min = [0.5, 0.06, 0.0]
max = [0.6, 0.14, 0.1]
)"),
                          "geometry.wall[1].min", "does not lie inside a tank"));
}

// A vertical cylinder: a column of 13 sides (the default, 2 pi r / l0 rounded) round (0.2, 0.1) m of radius
// 0.04 m, standing on the floor and reaching above the water; its rings inside, the water kept off it, and
// the wall sensors on its sides reading a hydrostatic field exactly.
const std::string column = R"(
[[geometry.wall]]
name = "pile"
type = "column"
centre = [0.2, 0.1]
radius = 0.04
bottom = 0.0
top = 0.3
[[sensor]]
name = "Fx_front"
type = "wall_force"
wall = "pile"
component = "fx"
normal = [1.0, 0.0, 0.0]
[[sensor]]
name = "Fx_all"
type = "wall_force"
wall = "pile"
component = "fx"
[[sensor]]
name = "P_pile"
type = "wall_pressure"
wall = "pile"
point = [0.24, 0.1, 0.05]
)";

TEST(Case3d, AColumnStandsInTheTankWithItsRingsInside) {
  EXPECT_TRUE(has_problem(problems_of(tank + column), "geometry.fluid[0]", "overlaps the obstacle 'pile'"));
  Case<3> c = std::get<Case<3>>(load_text(tank + column, {"geometry.fluid[0].clip_to_walls=true"}));
  const Real l0 = 0.02, r = 0.04;
  const std::size_t sides = 13;
  ASSERT_EQ(c.run.walls[1].faces.size(), sides);
  Index pile = 0, wet_inside = 0;
  for (Index i = 0; i < c.particles.size(); ++i) {
    const Vec<3>& x = c.particles.position[i];
    const Real from_axis = std::hypot(x[0] - 0.2, x[1] - 0.1);
    if (c.particles.group[i] == 1 && c.particles.kind[i] != ParticleKind::fluid) {
      ++pile;
      EXPECT_LT(from_axis, r) << "a column particle outside its outline";
    }
    if (c.particles.kind[i] == ParticleKind::fluid && from_axis < r * std::cos(M_PI / 13) + l0 / 4)
      ++wet_inside;
  }
  // 15 levels of two rings: the first one a side, l0 / 2 behind it (13); the second 1.5 l0 inside, its
  // perimeter 13 x 2 (0.0388 - 0.03) tan(pi / 13) = 0.057 m over l0 rounded (3)
  EXPECT_EQ(pile, 15 * (13 + 3));
  EXPECT_EQ(wet_inside, 0);
  // the first ring l0 / 2 behind the faces
  const Wall<3>& w = c.run.walls[1];
  for (Index i = 0; i < c.particles.size(); ++i) {
    if (c.particles.group[i] == 1 && c.particles.kind[i] == ParticleKind::wall &&
        c.particles.position[i][2] < 0.28) {
      EXPECT_NEAR(distance_to(w, c.particles.position[i]), l0 / 2, 1e-12);
    }
  }
  // a path from the water into its side goes into the solid
  EXPECT_EQ(crossing(w, Vec<3>(0.25, 0.1, 0.1), Vec<3>(0.235, 0.1, 0.1)), SurfaceCrossing::into_solid);
  // the hydrostatic field: the sides facing +x (within 45 degrees: the first, centred on the x axis, and the
  // two either side of it, their normals 27.7 degrees off) are pushed towards -x by rho g h^2 / 2 times the
  // sum of their lengths times the cosines; the whole column by nothing
  const Real rho = 1000, g = 9.81, h = 0.2;
  for (Index i = 0; i < c.particles.size(); ++i)
    c.particles.pressure[i] = rho * g * std::max<Real>(0, h - c.particles.position[i][2]);
  std::vector<Real> v;
  for (const auto& s : c.run.sensors) v.push_back(measure(s, c.particles, l0));
  const Real side = 2 * r * std::sin(M_PI / sides), step = 2 * M_PI / sides;
  const Real front = -rho * g * h * h / 2 * side * (1 + 2 * std::cos(step));
  std::printf(
      "column of 13 sides in a hydrostatic field: Fx_front %.5f N against %.5f, Fx_all %.2e N, P %.2f Pa\n",
      v[5], front, v[6], v[7]);
  EXPECT_NEAR(v[5], front, 0.01 * std::abs(front));
  EXPECT_NEAR(v[6], 0, 1e-9 * std::abs(front));
  // the probe at the cylinder's front (0.24, 0.1) at 0.05 m: on the first side, r (1 - cos(pi / 13)) from
  // its middle
  EXPECT_NEAR(v[7], rho * g * (h - 0.05), 0.01 * rho * g * (h - 0.05));
  // what a column refuses
  const auto refused = [&](const std::string& from, const std::string& to, const std::string& key,
                           const std::string& part) {
    std::string text = tank + column;
    text.replace(text.find(from), from.size(), to);
    EXPECT_TRUE(has_problem(problems_of(text, {"geometry.fluid[0].clip_to_walls=true"}), key, part))
        << from << " -> " << to;
  };
  refused("top = 0.3", "top = 0.15", "geometry.wall[1].top", "not above the water");
  refused("bottom = 0.0", "bottom = 0.05", "geometry.wall[1].bottom", "stands on a tank's floor");
  refused("radius = 0.04", "radius = 0.04\nsides = 40", "geometry.wall[1].sides", "under l0 / 2");
  refused("centre = [0.2, 0.1]\nradius = 0.04",
          "points = [[0.15, 0.05], [0.25, 0.05], [0.2, 0.08], [0.25, 0.15], [0.15, 0.15]]",
          "geometry.wall[1].points", "not convex");
  // a pentagram: every turn to the left, but twice round
  std::string star = "points = [";
  for (int k = 0; k < 5; ++k) {
    const Real angle = 2 * M_PI * (2 * k % 5) / 5;
    star += fmt::format("{}[{:.6f}, {:.6f}]", k ? ", " : "", 0.2 + 0.05 * std::cos(angle),
                        0.1 + 0.05 * std::sin(angle));
  }
  refused("centre = [0.2, 0.1]\nradius = 0.04", star + "]", "geometry.wall[1].points", "winds 2 times");
  refused("centre = [0.2, 0.1]\nradius = 0.04",
          "points = [[0.15, 0.05], [0.25, 0.05], [0.25, 0.15]]\nmin = [0, 0, 0]", "geometry.wall[1].min",
          "type = \"box\" or \"obstacle\"");
  // a square column by its points (clockwise: turned) is a box obstacle's twin: its first ring on the box's
  // lattice of its faces
  std::string square = tank + column;
  const auto swap = [&](const std::string& from, const std::string& to) {
    square.replace(square.find(from), from.size(), to);
  };
  swap("centre = [0.2, 0.1]\nradius = 0.04",
       "points = [[0.14, 0.04], [0.14, 0.16], [0.26, 0.16], [0.26, 0.04]]");
  swap("point = [0.24, 0.1, 0.05]", "point = [0.26, 0.1, 0.05]");
  const Case<3> q = std::get<Case<3>>(load_text(square, {"geometry.fluid[0].clip_to_walls=true"}));
  Index first = 0;
  for (Index i = 0; i < q.particles.size(); ++i)
    if (q.particles.group[i] == 1 && q.particles.kind[i] == ParticleKind::wall &&
        q.particles.position[i][2] < 0.28)
      ++first;
  EXPECT_EQ(first, 14 * (4 * 6 - 4));  // below the top's layer: the 6 x 6 box's outer ring, corners once
}

// A 3D piston: a box obstacle across the tank (a paddle) moved by a wave law, read as the 2D piston is (the
// same linear theory of its stroke), its particles placed by its rigid frame and the rest left alone.
TEST(Case3d, APaddleAcrossTheTankIsAPiston) {
  const std::string flume = R"(
[case]
dimension = 3
[particles]
spacing = 0.02
[time]
dt = 1e-3
end = 2.0
[[geometry.wall]]
name = "tank"
type = "box"
min = [0.0, 0.0, 0.0]
max = [1.0, 0.1, 0.3]
[[geometry.wall]]
name = "paddle"
type = "obstacle"
min = [0.1, 0.0, 0.0]
max = [0.16, 0.1, 0.3]
motion = { type = "translation", law = "wave", height = 0.02, period = 1.0 }
[[geometry.fluid]]
type = "box"
min = [0.16, 0.0, 0.0]
max = [1.0, 0.1, 0.2]
)";
  Case<3> c = std::get<Case<3>>(load_text(flume));
  ASSERT_TRUE(c.run.walls[1].motion.has_value());
  ASSERT_EQ(c.wave_makers.size(), 1u);
  const WaveMakerFacts& f = c.wave_makers[0];
  EXPECT_EQ(f.motion, "piston");
  EXPECT_NEAR(f.depth, 0.2, 1e-12);  // the water's top above the paddle's foot
  const LinearWave wave(1.0, 0.2, 9.81);
  EXPECT_NEAR(f.stroke, 0.02 / piston_height_per_stroke(wave.kh()), 1e-12);
  EXPECT_EQ(f.first_move, "away from the water");  // s = -A sin(omega t): the piston's convention
  const WallMotion<3>& m = *c.run.walls[1].motion;
  MovingWalls<3> moving(c.run.walls, c.particles);
  ParticleSet<3> p = c.particles;
  const Real t = 0.3;
  moving.place(p, t);
  Index moved = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const Vec<3> shift = p.position[i] - c.particles.position[i];
    if (c.particles.group[i] == 1 && c.particles.kind[i] != ParticleKind::fluid) {
      ++moved;
      EXPECT_LT((shift - Vec<3>(m.law.value(t), 0, 0)).norm(), 1e-15);
      EXPECT_LT((p.velocity[i] - Vec<3>(m.law.rate(t), 0, 0)).norm(), 1e-15);
    } else {
      EXPECT_EQ(shift, Vec<3>(0, 0, 0));
    }
  }
  EXPECT_EQ(moved, 3 * 5 * 15);  // 3 x 5 x 15 particles, each within 3 layers of a face
  EXPECT_LT(m.law.value(t), 0);  // moving back, away from the water, at first
  // what a 3D wave maker refuses
  const auto changed = [&](const std::string& from, const std::string& to) {
    std::string text = flume;
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_TRUE(has_problem(problems_of(changed("type = \"translation\"", "type = \"rotation\"")),
                          "geometry.wall[1].motion.type", "piston"));
  const std::string absorbing = changed("period = 1.0 }", "period = 1.0, absorption = true }");
  EXPECT_TRUE(has_problem(problems_of(absorbing), "geometry.wall[1].motion.absorption", "2D only"));
}

// A beach across the tank: the 2D profile from (0.2, 0) m up to the end wall at (0.4, 0.1) m (a 1:2 slope),
// solid below it, extruded over the tank's width; the water kept off it, its face's loads from a hydrostatic
// field as the wall sensors read them (each first-layer particle's pressure, l0 / 2 behind the face).
const std::string beach = R"(
[[geometry.wall]]
name = "beach"
type = "polyline"
points = [[0.2, 0.0], [0.4, 0.1]]
[[sensor]]
name = "Fx_beach"
type = "wall_force"
wall = "beach"
component = "fx"
[[sensor]]
name = "Fz_beach"
type = "wall_force"
wall = "beach"
component = "fz"
[[sensor]]
name = "P_beach"
type = "wall_pressure"
wall = "beach"
point = [0.3, 0.1, 0.05]
)";

TEST(Case3d, AProfileAcrossTheTankIsABeach) {
  const std::string text = tank + beach;
  // the water over the beach is refused unless clipped; a solid side the wrong way round is named
  EXPECT_TRUE(has_problem(problems_of(text), "geometry.fluid[0]", "the profile 'beach'"));
  const std::string reversed =
      replaced(text, "[[0.2, 0.0], [0.4, 0.1]]", "[[0.2, 0.0], [0.4, 0.1]]\nsolid_side = \"left\"");
  EXPECT_TRUE(has_problem(problems_of(reversed), "geometry.fluid[0]", "its solid_side may be reversed"));
  Case<3> c = std::get<Case<3>>(load_text(text, {"geometry.fluid[0].clip_to_walls=true"}));
  const Real l0 = 0.02, rho = 1000, g = 9.81, h = 0.2;
  const Wall<3>& w = c.run.walls[1];
  ASSERT_EQ(w.faces.size(), 1u);
  const Vec<3> n = w.faces[0].normal;  // into the water: up the slope's normal
  EXPECT_NEAR(n[0], -1 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(n[2], 2 / std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(w.faces[0].edge_v[1], 0.2, 1e-12);  // across the whole tank
  // its particles: 3 layers of round(0.2236 / l0) = 11 along the slope, at each of the 10 y of the width,
  // but those under the floor or behind the end wall (the tank's layers are there)
  const Real length = std::sqrt(0.05), step = length / 11;
  const Vec<2> t(2 / std::sqrt(5.0), 1 / std::sqrt(5.0)), solid(t[1], -t[0]);
  Index expected = 0, first_layer = 0;
  for (int m = 0; m < 3; ++m)
    for (int k = 0; k < 11; ++k) {
      const Vec<2> x = Vec<2>(0.2, 0.0) + (k + 0.5) * step * t + (m + 0.5) * l0 * solid;
      if (x[1] >= 0 && x[0] <= 0.4) expected += 10, first_layer += m == 0 ? 10 : 0;
    }
  Index beach_particles = 0, wet_below = 0, wet_near = 0;
  std::vector<Vec<3>> solid_particles;
  for (Index i = 0; i < c.particles.size(); ++i)
    if (c.particles.group[i] == 1 && c.particles.kind[i] != ParticleKind::fluid) {
      ++beach_particles;
      solid_particles.push_back(c.particles.position[i]);
    }
  for (Index i = 0; i < c.particles.size(); ++i) {
    const Vec<3>& x = c.particles.position[i];
    if (c.particles.kind[i] != ParticleKind::fluid) continue;
    // under the slope, or closer than 0.75 l0 to its particles (the 2D walls' rule)
    wet_below += x[0] > 0.2 && x[2] < (x[0] - 0.2) / 2;
    for (const Vec<3>& y : solid_particles)
      if ((x - y).norm() < 0.75 * l0) {
        ++wet_near;
        break;
      }
  }
  EXPECT_EQ(beach_particles, expected);
  EXPECT_EQ(first_layer, 100);  // the toe's first particle is under the floor: 10 of 11 along the slope
  EXPECT_EQ(wet_below, 0);
  EXPECT_EQ(wet_near, 0);
  EXPECT_EQ(crossing(w, Vec<3>(0.3, 0.1, 0.07), Vec<3>(0.3, 0.1, 0.03)), SurfaceCrossing::into_solid);
  // the hydrostatic field: the water pushes the slope along -n with the pressure of its first layer,
  // (l0 / 2) n_z lower than the face, over the 10 parts of the face it stands for (from the toe's one on)
  for (Index i = 0; i < c.particles.size(); ++i)
    c.particles.pressure[i] = rho * g * std::max<Real>(0, h - c.particles.position[i][2]);
  std::vector<Real> v;
  for (const auto& s : c.run.sensors) v.push_back(measure(s, c.particles, l0));
  const Real top = 0.1, toe = step / std::sqrt(5.0);  // the face's heights from the toe's part up
  const Real mean = rho * g * (h - (toe + top) / 2 + (l0 / 2) * n[2]);
  const Real push = mean * (length - step) * 0.2;  // [N]
  std::printf("beach in a hydrostatic field: Fx %.4f N against %.4f, Fz %.4f N against %.4f, P %.2f Pa\n",
              v[5], -n[0] * push, v[6], -n[2] * push, v[7]);
  EXPECT_NEAR(v[5], -n[0] * push, 1e-9 * push);
  EXPECT_NEAR(v[6], -n[2] * push, 1e-9 * push);
  // the probe on the face at z = 0.05 m reads its first-layer particles, (l0 / 2) n_z lower on average
  EXPECT_NEAR(v[7], rho * g * (h - 0.05 + (l0 / 2) * n[2]), 0.01 * rho * g * (h - 0.05));
  // a moving profile, and keys of another type
  EXPECT_TRUE(has_problem(problems_of(text + "[geometry.wall.motion]\ntype = \"translation\"\n",
                                      {"geometry.fluid[0].clip_to_walls=true"}),
                          "geometry.wall[1].motion", "does not move"));
  const std::string boxed =
      replaced(text, "points = [[0.2, 0.0], [0.4, 0.1]]", "points = [[0.2, 0.0], [0.4, 0.1]]\nradius = 1.0");
  EXPECT_TRUE(has_problem(problems_of(boxed, {"geometry.fluid[0].clip_to_walls=true"}),
                          "geometry.wall[1].radius", "type = \"column\""));
}

TEST(Case3d, WhatA3dCaseRefusesNamesItsKey) {
  // a 2D point in a 3D case, and a 3D point in a 2D case
  EXPECT_TRUE(has_problem(problems_of(with("max = [0.4, 0.2, 0.2]", "max = [0.4, 0.2]")),
                          "geometry.fluid[0].max", "expected an array of 3 numbers"));
  EXPECT_TRUE(has_problem(problems_of(with("dimension = 3", "dimension = 2")), "geometry.fluid[0].max",
                          "expected an array of 2 numbers"));
  EXPECT_TRUE(has_problem(problems_of(with("dimension = 3", "dimension = 4")), "case.dimension", ""));
  // what has no 3D form yet
  EXPECT_TRUE(has_problem(problems_of(tank + "[[body]]\nname = \"b\"\n"), "body[0]", "2D only"));
  EXPECT_TRUE(has_problem(problems_of(with("type = \"box\"\nmin = [0.0, 0.0, 0.0]\nmax = [0.4, 0.2, 0.3]",
                                           "type = \"polyline\"\npoints = [[0.0, 0.0], [1.0, 0.0]]")),
                          "geometry.wall[0].span", "outside every tank"));
  EXPECT_TRUE(has_problem(problems_of(with("max = [0.4, 0.2, 0.3]",
                                           "max = [0.4, 0.2, 0.3]\nmotion = { type = \"translation\" }")),
                          "geometry.wall[0].motion", "a 3D tank does not move"));
  // a wall probe whose point is on no face, and one on an edge without a normal
  EXPECT_TRUE(has_problem(problems_of(with("point = [0.4, 0.1, 0.05]", "point = [0.3, 0.1, 0.05]")),
                          "sensor[3]", "not on a face"));
  EXPECT_TRUE(has_problem(
      problems_of(with("point = [0.4, 0.1, 0.05]\nnormal = [-1.0, 0.0, 0.0]", "point = [0.4, 0.0, 0.05]")),
      "sensor[3]", "choose one with normal"));
  // a body sensor
  EXPECT_TRUE(has_problem(problems_of(tank + "[[sensor]]\nname = \"h\"\ntype = \"body\"\n"), "sensor[5].type",
                          "2D only"));
}

}  // namespace
}  // namespace mps
