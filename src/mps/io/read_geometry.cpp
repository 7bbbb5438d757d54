#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <set>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/boundary/wave_theory.hpp"
#include "mps/core/error.hpp"
#include "mps/io/case_sections.hpp"
#include "mps/io/series_file.hpp"

namespace mps::io {

namespace {

constexpr Real degree = std::numbers::pi / 180;

/// The points of a wall's surface at rest: a 2D polyline's vertices, a 3D wall's face corners.
std::vector<Vec<2>> surface_points(const Wall<2>& wall) {
  return wall.points;
}
std::vector<Vec<3>> surface_points(const Wall<3>& wall) {
  std::vector<Vec<3>> out;
  for (const WallFace& f : wall.faces)
    for (const Vec<3>& x : {f.origin, Vec<3>(f.origin + f.edge_u), Vec<3>(f.origin + f.edge_v),
                            Vec<3>(f.origin + f.edge_u + f.edge_v)})
      out.push_back(x);
  return out;
}

/// The unit vector from a wave maker into the water at rest. 2D: off its first segment, on the side the
/// solid is not on; 3D (a paddle, a box obstacle moving along `direction`): along the direction, towards the
/// fluid boxes' centre.
std::optional<Vec<2>> into_water(const Case<2>&, const Wall<2>& wall, const Vec<2>&) {
  if (wall.points.size() < 2) return std::nullopt;
  const Vec<2> tangent = (wall.points[1] - wall.points[0]).normalized();
  return wall.solid_on_right ? Vec<2>(-tangent[1], tangent[0]) : Vec<2>(tangent[1], -tangent[0]);
}
std::optional<Vec<3>> into_water(const Case<3>& c, const Wall<3>& wall, const Vec<3>& direction) {
  if (wall.faces.empty() || c.geometry.fluid.empty()) return std::nullopt;
  Vec<3> fluid = Vec<3>::Zero(), paddle = Vec<3>::Zero();
  for (const auto& b : c.geometry.fluid) fluid += (b.lower + b.upper) / 2;
  fluid /= static_cast<Real>(c.geometry.fluid.size());
  const auto points = surface_points(wall);
  for (const auto& x : points) paddle += x;
  paddle /= static_cast<Real>(points.size());
  return (fluid - paddle).dot(direction) >= 0 ? direction : Vec<3>(-direction);
}

/// Which way a wave maker first moves: "into the water" or "away from the water", judged at the wall's point
/// farthest from the hinge (any point of a piston) when it has first moved by a micrometre; "" when it does
/// not move before `end`.
template <int Dim>
std::string first_move(const Wall<Dim>& wall, const std::optional<Vec<Dim>>& into, Real end) {
  const auto points = surface_points(wall);
  if (!wall.motion || !into || points.empty() || !(end > 0)) return "";
  const WallMotion<Dim>& motion = *wall.motion;
  Vec<Dim> far = points[0];
  for (const auto& x : points)
    if ((x - motion.hinge).norm() > (far - motion.hinge).norm()) far = x;
  for (int k = 1; k <= 20000; ++k) {
    const Vec<Dim> moved = motion.place(far, end * k / 20000).first - far;
    if (moved.norm() > 1e-6) return moved.dot(*into) > 0 ? "into the water" : "away from the water";
  }
  return "";
}

/// The [geometry.wall.motion] table of wall k: a translation or a rotation by a sine, a target wave or a
/// series (3D: a translation of a box obstacle, a paddle, without absorption so far).
template <int Dim>
void read_motion(TableReader m, Case<Dim>& c, Wall<Dim>& wall, std::size_t k) {
  constexpr int up = Dim - 1;  // the vertical axis
  const Real l0 = c.run.step.spacing > 0 ? c.run.step.spacing : 1;
  WallMotion<Dim> motion;
  WaveMakerFacts facts;
  facts.wall = wall.label();
  motion.kind = m.choice<typename WallMotion<Dim>::Kind>(
      "type", std::nullopt,
      {{"translation", WallMotion<Dim>::Kind::translation}, {"rotation", WallMotion<Dim>::Kind::rotation}});
  const bool rotation = motion.kind == WallMotion<Dim>::Kind::rotation;
  if (Dim == 3 && rotation) m.problem("type", "a 3D wave maker is a piston (type = \"translation\") so far");
  facts.motion = rotation ? "flap" : "piston";
  Real lowest = INFINITY, highest_water = -INFINITY;
  for (const auto& x : surface_points(wall)) lowest = std::min(lowest, x[up]);
  for (const auto& block : c.geometry.fluid) highest_water = std::max(highest_water, block.upper[up]);
  Real unit = 1, sign = 1;  // of a rotation's angles, and + for counter-clockwise
  if (rotation) {
    motion.hinge = m.point<Dim>("hinge", std::nullopt);
    sign = m.boolean("clockwise", false) ? -1 : 1;
    unit = m.choice<Real>("angle_unit", "deg", {{"deg", degree}, {"rad", 1.0}});
    const Real off = distance_to(wall, motion.hinge);
    if (m.has("hinge") && !surface_points(wall).empty() && off > l0)
      m.problem("hinge",
                fmt::format("is {:.3g} m from the wall's surface: a flap turns about a point on itself "
                            "(within l0 = {:g} m)",
                            off, l0));
    facts.hinge_height = std::max<Real>(0, motion.hinge[up] - lowest);
  } else {
    const Vec<Dim> d = m.point<Dim>("direction", Vec<Dim>::UnitX());
    if (!(d.norm() > 0))
      m.problem("direction", "must not be zero");
    else
      motion.direction = d.normalized();
  }
  if (rotation) {
    m.elsewhere("direction", "type = \"translation\" (a piston)");
  } else {
    for (const char* key : {"hinge", "clockwise", "angle_unit"})
      m.elsewhere(key, "type = \"rotation\" (a flap)");
  }
  enum class Law { sine, wave, series };
  const Law law =
      m.choice<Law>("law", std::nullopt, {{"sine", Law::sine}, {"wave", Law::wave}, {"series", Law::series}});
  // a key of another law, left over from a switch of law, is named as such
  if (law != Law::sine) m.elsewhere("amplitude", "law = \"sine\"");
  if (law != Law::wave) m.elsewhere("height", "law = \"wave\"");
  if (law != Law::series)
    for (const char* key : {"file", "column"}) m.elsewhere(key, "law = \"series\"");
  if (law == Law::series)
    for (const char* key : {"period", "phase", "ramp", "start"})
      m.elsewhere(key, "law = \"sine\" and \"wave\"");
  facts.law = law == Law::sine ? "sine" : law == Law::wave ? "wave" : "series";
  const Real g = c.run.step.gravity.norm();
  facts.depth =
      m.number("depth", std::isfinite(highest_water - lowest) ? highest_water - lowest : 1.0, positive);
  const Real arm = facts.depth - facts.hinge_height;  // a flap's length below the still-water level
  if (rotation && !(arm > 0))
    m.problem("hinge", fmt::format("lies at or above the still-water level (depth {:g} m): nothing to push",
                                   facts.depth));
  if (law == Law::series) {
    const std::string file = m.text("file", std::nullopt);
    const std::filesystem::path path = c.source.parent_path() / file;
    std::string error;
    SeriesColumn column;  // by its name in the header, or by its number (1: the first after the time)
    bool column_ok = true;
    if (m.holds_integer("column")) {
      column.index = static_cast<int>(m.integer("column", std::nullopt, between(1, 1e6)));
      column_ok = column.index >= 1;
    } else {
      column.name = m.text("column", "");
    }
    const Series s = m.has("file") && column_ok ? read_series(path, column, error) : Series{};
    if (m.has("file") && !error.empty()) m.problem("file", error);
    if (!s.times.empty()) {
      if (s.times.front() > 0)
        m.problem("file", fmt::format("{}: starts at t = {:g} s; the run starts at 0", path.string(),
                                      s.times.front()));
      if (s.times.back() < c.run.time.end)
        m.problem("file", fmt::format("{}: ends at t = {:g} s, before the end of the run (time.end = {:g} s)",
                                      path.string(), s.times.back(), c.run.time.end));
      motion.law.form = MotionLaw::Form::series;
      motion.law.times = s.times;
      for (Real v : s.values) motion.law.values.push_back(sign * unit * v);
      // the run folder keeps a copy, which its case.toml names (a run folder's own case.toml names its copy
      // already: the name is kept)
      const std::string prefix = fmt::format("motion_wall{}_", k);
      const std::string given = path.filename().string();
      const std::string name = given.starts_with(prefix) ? given : prefix + given;
      c.inputs.push_back({path, name});
      m.set("file", name);
      if (s.has_header)
        m.set("column", s.column);
      else
        m.set_integer("column", s.column_index);
    }
  } else {
    const Real period = m.number("period", std::nullopt, positive);
    motion.law.omega = period > 0 ? 2 * std::numbers::pi / period : 0;
    motion.law.phase = m.number("phase", 0.0);
    motion.law.ramp = m.number("ramp", 0.0, non_negative);
    // s = -A r sin(omega t + phase) first moves the wall against its direction (a rotation: clockwise for a
    // positive amplitude); "forward" starts it the other way, s = +A r sin(...)
    const Real start = m.choice<Real>("start", "backward", {{"backward", 1.0}, {"forward", -1.0}});
    facts.period = period;
    if (period > 0 && g > 0 && facts.depth > 0 && arm > 0) {
      const LinearWave wave(period, facts.depth, g);
      const Real per_stroke = rotation ? flap_height_per_stroke(wave.k, facts.depth, facts.hinge_height)
                                       : piston_height_per_stroke(wave.kh());
      facts.kh = wave.kh();
      facts.wavelength = wave.length();
      facts.group_velocity = wave.group_velocity();
      if (law == Law::wave) {
        facts.height = m.number("height", std::nullopt, positive);
        facts.stroke = facts.height / per_stroke;
        if (facts.height / wave.length() > 1.0 / 7)
          m.problem("height", fmt::format("H / L = {:.3g} is above 1/7 (L = {:.3g} m): such a wave breaks",
                                          facts.height / wave.length(), wave.length()));
        if (facts.height / facts.depth > 0.78)
          m.problem("height", fmt::format("H / h = {:.3g} is above 0.78 (h = {:g} m): such a wave breaks",
                                          facts.height / facts.depth, facts.depth));
      } else {
        const Real amplitude = m.number("amplitude", std::nullopt, positive) * unit;
        facts.stroke = rotation ? 2 * arm * std::tan(amplitude) : 2 * amplitude;
        facts.height = facts.stroke * per_stroke;
      }
      if (rotation) {
        facts.angle_amplitude = std::atan(facts.stroke / (2 * arm));
        motion.law.amplitude = start * sign * facts.angle_amplitude;
      } else {
        motion.law.amplitude = start * facts.stroke / 2;
      }
    } else {
      if (law == Law::wave) m.number("height", std::nullopt, positive);
      if (law == Law::sine) m.number("amplitude", std::nullopt, positive);
      if (!(g > 0)) m.problem("law", "needs gravity (the linear theory of the wave maker)");
    }
  }
  // active absorption at a piston (wall_motion.hpp, Absorption): its paddle corrected by the elevation in
  // front of it against the one its own wave has there by linear theory
  const bool absorbs = m.boolean("absorption", false);
  const Real gauge = m.number("absorption_gauge", 2 * l0, positive);
  const Real period_or_1 = facts.period > 0 ? facts.period : 1.0;
  const Real drift = m.number("absorption_drift", 10 * period_or_1, positive);
  const Real filter = m.number("absorption_filter", period_or_1 / 20, positive);
  const Real window = m.number("absorption_window", 2 * period_or_1, positive);
  const Real from = m.number("absorption_start", period_or_1, non_negative);
  if (absorbs && Dim == 3) {
    m.problem("absorption", "active absorption is 2D only so far");
  } else if (absorbs) {
    if (rotation || law == Law::series)
      m.problem("absorption",
                "active absorption is for a piston (type = \"translation\") moved by law = "
                "\"sine\" or \"wave\"");
    else if (const auto into = into_water(c, wall, motion.direction);
             facts.stroke > 0 && motion.law.omega > 0 && into) {
      const LinearWave wave(facts.period, facts.depth, g);
      auto a = std::make_shared<Absorption>();
      a->progressive = facts.height / (facts.stroke * motion.law.omega);
      a->near_field = piston_near_field(motion.law.omega, facts.depth, g, gauge);
      a->delay = gauge / wave.celerity();
      a->filter_time = filter;
      a->drift_time = drift;
      a->window = window;
      a->start = from;
      a->into_water = motion.direction.dot(*into) >= 0 ? 1 : -1;
      Real x = 0;
      for (const auto& point : wall.points) x += point[0];
      a->gauge_x = x / static_cast<Real>(wall.points.size()) + gauge * (*into)[0];
      a->level = lowest + facts.depth;
      a->half_width = l0;
      motion.law.absorption = a;
      facts.absorption = true;
      facts.absorption_gauge = gauge;
      facts.absorption_near_field = a->near_field * facts.stroke / facts.height;
    }
  }
  m.finish();
  wall.motion = motion;
  facts.first_move = first_move<Dim>(wall, into_water(c, wall, motion.direction), c.run.time.end);
  c.wave_makers.push_back(facts);
}

/// The [[geometry.fluid]] blocks: `shape` is their one type so far ("rectangle" in 2D, "box" in 3D).
template <int Dim>
void read_fluid_blocks(TableReader& g, std::vector<FluidBox<Dim>>& blocks, const std::string& shape) {
  auto fluid = g.tables("fluid");
  if (fluid.empty()) g.problem("fluid", "missing: a case needs at least one [[geometry.fluid]] block");
  for (auto& f : fluid) {
    f.choice<int>("type", shape, {{shape, 0}});
    FluidBox<Dim> block{f.point<Dim>("min", std::nullopt), f.point<Dim>("max", std::nullopt),
                        f.boolean("clip_to_walls", false)};
    if ((block.upper.array() <= block.lower.array()).any())
      f.problem("max", "must be greater than min in every component");
    f.finish();
    blocks.push_back(block);
  }
}

/// A [[geometry.wall]] table's key and name (checked unique among `names`), as its Wall<Dim> holds them.
template <int Dim>
Wall<Dim> named_wall(TableReader& w, std::size_t k, std::set<std::string>& names) {
  Wall<Dim> surface;
  surface.key = fmt::format("geometry.wall[{}]", k);
  if (w.has("name")) {
    surface.name = w.text("name", std::nullopt);
    check_name(w, surface.name, names, "wall");
  }
  return surface;
}

/// A polyline wall's own keys (`points`, `closed`, `solid_side`) with the layers read before, as a 2D wall
/// and a 3D profile share them; false when two consecutive points coincide (reported with the key).
bool read_polyline(TableReader& w, int wall_layers, int dummy_layers, WallPolyline& line) {
  line.points = w.points("points", 2);
  line.closed = w.boolean("closed", false);
  line.solid_on_right = w.choice<bool>("solid_side", "right", {{"right", true}, {"left", false}});
  line.wall_layers = wall_layers;
  line.dummy_layers = dummy_layers;
  for (std::size_t v = 0; v + 1 < line.points.size(); ++v)
    if (!((line.points[v + 1] - line.points[v]).norm() > 0)) {
      w.problem("points", fmt::format("points {} and {} coincide", v, v + 1));
      return false;
    }
  return true;
}

}  // namespace

void read_geometry(TableReader g, Case<2>& c) {
  read_fluid_blocks<2>(g, c.geometry.fluid, "rectangle");
  std::set<std::string> wall_names;
  auto walls = g.tables("wall");
  for (std::size_t k = 0; k < walls.size(); ++k) {
    auto& w = walls[k];
    Wall<2> surface = named_wall<2>(w, k, wall_names);
    enum class Shape { box, polyline };
    const Shape shape =
        w.choice<Shape>("type", std::nullopt, {{"box", Shape::box}, {"polyline", Shape::polyline}});
    const int wall_layers = static_cast<int>(w.integer("wall_layers", 1, between(1, 10)));
    const int dummy_layers = static_cast<int>(w.integer("dummy_layers", 2, between(0, 10)));
    WallPolyline line;
    if (shape == Shape::box) {
      const Vec<2> lower = w.point("min", std::nullopt), upper = w.point("max", std::nullopt);
      if ((upper.array() <= lower.array()).any())
        w.problem("max", "must be greater than min in every component");
      line = box_wall(lower, upper, w.boolean("open_top", true), wall_layers, dummy_layers);
    } else {
      read_polyline(w, wall_layers, dummy_layers, line);
    }
    line.label = surface.label();
    line.sided = shape == Shape::polyline;
    surface.points = line.points;
    surface.closed = line.closed;
    surface.solid_on_right = line.solid_on_right;
    if (w.has("motion")) read_motion<2>(w.table("motion"), c, surface, k);
    line.moving = surface.motion.has_value();
    w.finish();
    c.run.walls.push_back(std::move(surface));
    c.geometry.walls.push_back(line);
  }
  g.finish();
}

}  // namespace mps::io

namespace mps::io {

namespace {

/// The faces of a 3D box wall, each with its normal into the fluid: a tank's floor and four sides (open at
/// the top), an obstacle's top, four sides and (unless it rests on the floor) its bottom.
std::vector<WallFace> box_faces(const WallBox& b, bool with_bottom) {
  const Vec<3> L = b.lower, U = b.upper, e = U - L;
  const Vec<3> ex(e[0], 0, 0), ey(0, e[1], 0), ez(0, 0, e[2]);
  const Real s = b.obstacle ? -1 : 1;  // a tank's normals point inwards, an obstacle's outwards
  std::vector<WallFace> faces{
      {L, ey, ez, Vec<3>(s, 0, 0)},
      {Vec<3>(U[0], L[1], L[2]), ey, ez, Vec<3>(-s, 0, 0)},
      {L, ex, ez, Vec<3>(0, s, 0)},
      {Vec<3>(L[0], U[1], L[2]), ex, ez, Vec<3>(0, -s, 0)},
  };
  if (b.obstacle) {
    faces.push_back({Vec<3>(L[0], L[1], U[2]), ex, ey, Vec<3>(0, 0, 1)});
    if (with_bottom) faces.push_back({L, ex, ey, Vec<3>(0, 0, -1)});
  } else {
    faces.push_back({L, ex, ey, Vec<3>(0, 0, 1)});
  }
  return faces;
}

/// A column's faces: its sides, each with its normal into the fluid (outwards; its outline
/// counter-clockwise). Its top is above the water and it stands on the floor (the reader makes sure), so
/// neither is a face.
std::vector<WallFace> column_faces(const WallBox& b) {
  std::vector<WallFace> faces;
  const Vec<3> height(0, 0, b.upper[2] - b.lower[2]);
  for (std::size_t k = 0; k < b.outline.size(); ++k) {
    const Vec<2> a = b.outline[k], e = b.outline[(k + 1) % b.outline.size()] - a;
    const Vec<2> t = e.normalized();
    faces.push_back({Vec<3>(a[0], a[1], b.lower[2]), Vec<3>(e[0], e[1], 0), height, Vec<3>(t[1], -t[0], 0)});
  }
  return faces;
}

/// A profile's faces: each segment of its polyline across its span, with its normal into the fluid (away
/// from the solid side).
std::vector<WallFace> profile_faces(const WallBox& b) {
  std::vector<WallFace> faces;
  const WallPolyline& line = b.profile;
  const std::size_t n = line.points.size(), segments = line.closed ? n : n - 1;
  const Vec<3> across(0, b.upper[1] - b.lower[1], 0);
  for (std::size_t k = 0; k < segments; ++k) {
    const Vec<2> a = line.points[k], e = line.points[(k + 1) % n] - a, t = e.normalized();
    const Vec<2> fluid = line.solid_on_right ? Vec<2>(-t[1], t[0]) : Vec<2>(t[1], -t[0]);
    faces.push_back(
        {Vec<3>(a[0], b.lower[1], a[1]), Vec<3>(e[0], 0, e[1]), across, Vec<3>(fluid[0], 0, fluid[1])});
  }
  return faces;
}

/// A column's outline from `points` or from `centre` and `radius` (a regular polygon of `sides` vertices on
/// the circle, by default the nearest whole number of l0 round it, at least 8, its first side centred on +x),
/// counter-clockwise; refused unless convex.
std::vector<Vec<2>> read_outline(TableReader& w, Real l0) {
  std::vector<Vec<2>> outline;
  if (w.has("radius") || w.has("centre")) {
    const Vec<2> centre = w.point<2>("centre", std::nullopt);
    const Real radius = w.number("radius", std::nullopt, positive);
    if (!(radius > 0)) return {};                            // refused by `number` with its reason
    const Real around = 2 * std::numbers::pi * radius / l0;  // l0 round it
    if (!(around <= 100000)) {
      w.problem("radius",
                fmt::format("{:g} m is {:.3g} l0 round: more than the 100 000 sides a column may have",
                            radius, around));
      return {};
    }
    const auto fallback = std::max<std::int64_t>(8, std::llround(around));
    const auto sides = w.integer("sides", fallback, between(3, 100000));
    w.elsewhere("points", "a column given by its centre and radius");
    for (std::int64_t k = 0; k < sides; ++k) {
      // the first side centred on +x, facing waves that run along x
      const Real angle = 2 * std::numbers::pi * (static_cast<Real>(k) - 0.5) / static_cast<Real>(sides);
      outline.push_back(centre + radius * Vec<2>(std::cos(angle), std::sin(angle)));
    }
    return outline;
  }
  outline = w.points("points", 3);
  if (outline.size() < 3) return {};
  Real area = 0;
  for (std::size_t k = 0; k < outline.size(); ++k) {
    if (!((outline[(k + 1) % outline.size()] - outline[k]).norm() > 0)) {
      w.problem("points", fmt::format("points {} and {} coincide", k, (k + 1) % outline.size()));
      return {};
    }
    area += cross<2>(outline[k], outline[(k + 1) % outline.size()]) / 2;
  }
  if (area < 0) std::reverse(outline.begin(), outline.end());
  // every turn to the left, and the turns adding up to one full turn: a star (a pentagram's points in order)
  // turns the same way at every point but twice round
  Real turning = 0;
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Vec<2> a = outline[k], b = outline[(k + 1) % outline.size()], c = outline[(k + 2) % outline.size()];
    const Real turn = cross<2>(Vec<2>(b - a), Vec<2>(c - b));
    if (!(area != 0) || turn < -1e-12 * (b - a).norm() * (c - b).norm()) {
      w.problem("points", fmt::format("the outline is not convex (at point {}, [{:g}, {:g}]): a column's "
                                      "cross-section is a convex polygon so far",
                                      (k + 1) % outline.size(), b[0], b[1]));
      return {};
    }
    turning += std::atan2(turn, (b - a).dot(c - b));
  }
  if (std::abs(turning - 2 * std::numbers::pi) > 1e-6) {
    w.problem("points",
              fmt::format("the outline winds {:.3g} times round: a column's cross-section is a convex "
                          "polygon whose sides do not cross",
                          turning / (2 * std::numbers::pi)));
    return {};
  }
  return outline;
}

}  // namespace

void read_geometry(TableReader g, Case<3>& c) {
  const Real l0 = c.run.step.spacing > 0 ? c.run.step.spacing : 1;
  read_fluid_blocks<3>(g, c.geometry.fluid, "box");
  std::set<std::string> wall_names;
  auto walls = g.tables("wall");
  std::vector<bool> good(walls.size(), true);
  std::vector<std::pair<std::size_t, TableReader>> motions;  // of the obstacles that move
  std::vector<std::size_t> spanless;                         // profiles across their tank
  for (std::size_t k = 0; k < walls.size(); ++k) {
    auto& w = walls[k];
    Wall<3> surface = named_wall<3>(w, k, wall_names);
    enum class Shape { box, obstacle, column, polyline };
    const Shape shape = w.choice<Shape>("type", std::nullopt,
                                        {{"box", Shape::box},
                                         {"obstacle", Shape::obstacle},
                                         {"column", Shape::column},
                                         {"polyline", Shape::polyline}});
    WallBox box;
    box.wall_layers = static_cast<int>(w.integer("wall_layers", 1, between(1, 10)));
    box.dummy_layers = static_cast<int>(w.integer("dummy_layers", 2, between(0, 10)));
    if (shape == Shape::polyline) {
      // a profile: a 2D wall in the x-z plane, extruded across y
      box.obstacle = true;
      WallPolyline& line = box.profile;
      good[k] = read_polyline(w, box.wall_layers, box.dummy_layers, line) && line.points.size() >= 2;
      line.sided = true;
      if (good[k] && line.closed && !((line.points.front() - line.points.back()).norm() > 0)) {
        w.problem("points", fmt::format("points {} and 0 coincide", line.points.size() - 1));
        good[k] = false;
      }
      if (line.closed && line.points.size() < 3) {
        w.problem("points", "a closed profile has at least 3 points");
        good[k] = false;
      }
      if (w.has("span")) {
        const Vec<2> span = w.point<2>("span", std::nullopt);
        if (!(span[1] > span[0])) {
          w.problem("span", "must be [y_min, y_max] with y_max > y_min");
          good[k] = false;
        }
        box.lower[1] = span[0];
        box.upper[1] = span[1];
      } else {
        spanless.push_back(k);  // across the tank: resolved once every wall is read
      }
      if (good[k]) {
        box.lower[0] = box.upper[0] = line.points[0][0];
        box.lower[2] = box.upper[2] = line.points[0][1];
        for (const Vec<2>& x : line.points) {
          box.lower[0] = std::min(box.lower[0], x[0]), box.upper[0] = std::max(box.upper[0], x[0]);
          box.lower[2] = std::min(box.lower[2], x[1]), box.upper[2] = std::max(box.upper[2], x[1]);
        }
      }
      for (const char* key : {"min", "max", "open_top"}) w.elsewhere(key, "type = \"box\" or \"obstacle\"");
      for (const char* key : {"centre", "radius", "sides", "bottom", "top"})
        w.elsewhere(key, "type = \"column\"");
      if (w.has("motion")) {
        w.problem("motion",
                  "a 3D profile does not move so far (a 3D piston is a box obstacle with a motion)");
        w.ignore_the_rest();
      }
      w.finish();
    } else if (shape == Shape::column) {
      box.obstacle = true;
      box.outline = read_outline(w, l0);
      const Real bottom = w.number("bottom", std::nullopt), top = w.number("top", std::nullopt);
      good[k] = !box.outline.empty();
      for (std::size_t s = 0; good[k] && s < box.outline.size(); ++s)
        if (const Real length = (box.outline[(s + 1) % box.outline.size()] - box.outline[s]).norm();
            length < l0 / 2) {
          w.problem(
              w.has("radius") ? "sides" : "points",
              fmt::format("side {} is {:.3g} m long, under l0 / 2: a column's particles stand one a side at "
                          "least, so its sides are at least l0 / 2 long (fewer sides, or a smaller l0)",
                          s, length));
          good[k] = false;
        }
      if (!(top > bottom)) {
        w.problem("top", "must be above bottom");
        good[k] = false;
      }
      Real water = -std::numeric_limits<Real>::infinity();
      for (const auto& f : c.geometry.fluid) water = std::max(water, f.upper[2]);
      if (good[k] && !(top > water))
        w.problem("top",
                  fmt::format("{:g} m is not above the water's top ({:g} m, the highest fluid box's): a "
                              "column reaches above the water so far (its top is not a wall face "
                              "for the sensors and the checks)",
                              top, water));
      if (good[k]) {
        box.lower = Vec<3>(box.outline[0][0], box.outline[0][1], bottom);
        box.upper = box.lower;
        for (const Vec<2>& x : box.outline) {
          box.lower.head<2>() = box.lower.head<2>().cwiseMin(x);
          box.upper.head<2>() = box.upper.head<2>().cwiseMax(x);
        }
        box.upper[2] = top;
      }
      for (const char* key : {"min", "max", "open_top"}) w.elsewhere(key, "type = \"box\" or \"obstacle\"");
      for (const char* key : {"span", "closed", "solid_side"}) w.elsewhere(key, "type = \"polyline\"");
      if (w.has("motion")) {
        w.problem("motion", "a column does not move so far (a 3D piston is a box obstacle with a motion)");
        w.ignore_the_rest();
      }
      w.finish();
    } else {
      box.obstacle = shape == Shape::obstacle;
      box.lower = w.point<3>("min", std::nullopt);
      box.upper = w.point<3>("max", std::nullopt);
      if ((box.upper.array() <= box.lower.array()).any()) {
        w.problem("max", "must be greater than min in every component");
        good[k] = false;
      }
      if (!box.obstacle && !w.boolean("open_top", true))
        w.problem("open_top", "a 3D tank is open at the top so far (open_top = true)");
      if (box.obstacle) w.elsewhere("open_top", "type = \"box\" (a tank)");
      for (const char* key : {"centre", "radius", "sides", "bottom", "top"})
        w.elsewhere(key, "type = \"column\"");
      w.elsewhere("points", "type = \"column\" or \"polyline\"");
      for (const char* key : {"span", "closed", "solid_side"}) w.elsewhere(key, "type = \"polyline\"");
      if (w.has("motion")) {
        if (box.obstacle) {
          motions.emplace_back(k, w.table("motion"));  // read once the wall's faces are known
        } else {
          w.problem("motion",
                    "a 3D tank does not move: a 3D piston is a box obstacle (a paddle across the "
                    "tank) with a motion");
          w.ignore_the_rest();
        }
      }
      w.finish();
    }
    box.label = surface.label();
    c.run.walls.push_back(std::move(surface));
    c.geometry.walls.push_back(box);
  }
  // a profile without a span runs across the tank its points lie in (the first, in the case's order)
  for (std::size_t k : spanless) {
    WallBox& b = c.geometry.walls[k];
    if (!good[k]) continue;
    const WallBox* across = nullptr;
    for (std::size_t t = 0; t < c.geometry.walls.size() && !across; ++t) {
      const WallBox& tank = c.geometry.walls[t];
      if (!tank.obstacle && good[t] && b.lower[0] < tank.upper[0] && b.upper[0] > tank.lower[0])
        across = &tank;
    }
    if (!across) {
      walls[k].problem("span", "missing: a profile outside every tank needs its span [y_min, y_max]");
      good[k] = false;
      continue;
    }
    b.lower[1] = across->lower[1];
    b.upper[1] = across->upper[1];
  }
  // each obstacle inside a tank, standing on its floor or above it
  for (std::size_t k = 0; k < c.geometry.walls.size(); ++k) {
    const WallBox& b = c.geometry.walls[k];
    if (!good[k]) continue;
    if (!b.profile.points.empty()) {
      c.run.walls[k].faces = profile_faces(b);
      continue;
    }
    bool on_floor = false, inside = false, any_tank = false;
    for (std::size_t t = 0; t < c.geometry.walls.size(); ++t) {
      const WallBox& tank = c.geometry.walls[t];
      if (tank.obstacle || !good[t]) continue;
      any_tank = true;
      on_floor = on_floor || std::abs(b.lower[2] - tank.lower[2]) <= l0 / 2;
      inside = inside || ((b.lower.array() >= tank.lower.array() - l0 / 2).all() &&
                          (b.upper.head<2>().array() <= tank.upper.head<2>().array() + l0 / 2).all());
    }
    const bool column = !b.outline.empty();
    if (b.obstacle && any_tank && !inside)
      walls[k].problem(column ? "bottom" : "min",
                       fmt::format("the {} {} does not lie inside a tank's walls ({} within a tank's, in x "
                                   "and y, and not below its floor)",
                                   column ? "column" : "obstacle", c.run.walls[k].label(),
                                   column ? "its outline" : "min to max"));
    if (column && !on_floor)
      walls[k].problem("bottom", fmt::format("a column stands on a tank's floor so far (its bottom {:g} m is "
                                             "not within l0 / 2 of a floor)",
                                             b.lower[2]));
    c.run.walls[k].faces = column ? column_faces(b) : box_faces(b, !(b.obstacle && on_floor));
  }
  for (auto& [k, m] : motions)
    if (good[k]) read_motion<3>(m, c, c.run.walls[k], k);
  g.finish();
}

}  // namespace mps::io
