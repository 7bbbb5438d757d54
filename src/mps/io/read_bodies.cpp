#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/bodies/rigid_body.hpp"
#include "mps/io/case_sections.hpp"

namespace mps::io {

namespace {

constexpr Real degree = std::numbers::pi / 180;

/// True when segments ab and cd cross at a point inside both.
bool segments_cross(const Vec<2>& a, const Vec<2>& b, const Vec<2>& c, const Vec<2>& d) {
  const auto side = [](const Vec<2>& p, const Vec<2>& q, const Vec<2>& r) { return cross<2>(q - p, r - p); };
  const Real d1 = side(c, d, a), d2 = side(c, d, b), d3 = side(a, b, c), d4 = side(a, b, d);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

/// The first pair of segments of a closed polygon that cross, as "segments i and j", or "".
std::string first_crossing(const std::vector<Vec<2>>& points) {
  const std::size_t n = points.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // neighbours through the closing vertex
      if (segments_cross(points[i], points[(i + 1) % n], points[j], points[(j + 1) % n]))
        return fmt::format("its edges {} and {} cross", i, j);
    }
  return "";
}

}  // namespace

void read_body(TableReader r, Case<2>& c, std::set<std::string>& names) {
  const std::size_t k = c.run.bodies.size();
  RigidBody<2> body;
  body.key = fmt::format("body[{}]", k);
  body.name = r.text("name", std::nullopt);
  if (r.has("name")) check_name(r, body.name, names, "body");
  enum class Shape { rectangle, polygon };
  const Shape shape =
      r.choice<Shape>("type", std::nullopt, {{"rectangle", Shape::rectangle}, {"polygon", Shape::polygon}});
  std::vector<Vec<2>> outline;
  bool good_outline = true;
  if (shape == Shape::rectangle) {
    const Vec<2> lower = r.point("min", std::nullopt), upper = r.point("max", std::nullopt);
    if ((upper.array() <= lower.array()).any()) {
      r.problem("max", "must be greater than min in every component");
      good_outline = false;
    }
    outline = {lower, {upper[0], lower[1]}, upper, {lower[0], upper[1]}};
  } else {
    outline = r.points("points", 3);
    good_outline = outline.size() >= 3;
    for (std::size_t v = 0; good_outline && v < outline.size(); ++v)
      if (!((outline[(v + 1) % outline.size()] - outline[v]).norm() > 0)) {
        r.problem("points", fmt::format("points {} and {} coincide", v, (v + 1) % outline.size()));
        good_outline = false;
      }
    if (good_outline) {
      if (const std::string why = first_crossing(outline); !why.empty()) {
        r.problem("points", fmt::format("the polygon crosses itself: {}", why));
        good_outline = false;
      }
    }
    if (good_outline && polygon_area_centroid<2>(outline).first < 0)
      std::reverse(outline.begin(), outline.end());
    if (good_outline && !(polygon_area_centroid<2>(outline).first > 0)) {
      r.problem("points", "the polygon has no area");
      good_outline = false;
    }
  }
  const auto [area, centroid] =
      good_outline ? polygon_area_centroid<2>(outline) : std::pair{Real(1), Vec<2>(0, 0)};
  // the mass from a density or given; the inertia of the same uniform body unless given
  const bool by_density = r.has("density"), by_mass = r.has("mass");
  if (by_density == by_mass)
    r.problem(by_mass ? "mass" : "density",
              "give either density [kg/m^3] or mass [kg per metre of span], not both and not neither");
  body.mass = by_density ? r.number("density", std::nullopt, positive) * area
                         : r.number("mass", by_mass ? std::nullopt : std::optional<Real>(1.0), positive);
  body.centre = r.point("centre_of_mass", centroid);
  const Real uniform_inertia =
      good_outline ? body.mass / area * polygon_polar_moment<2>(outline, body.centre) : 1.0;
  body.inertia = r.number("inertia", uniform_inertia, positive);
  const Real roll = r.number("roll", 0.0, between(-180, 180));
  body.added_mass = r.number("added_mass", 0.0, between(0, 100));
  for (const std::string& held : r.texts("fixed")) {
    if (held == "sway")
      body.free.sway = false;
    else if (held == "heave")
      body.free.heave = false;
    else if (held == "roll")
      body.free.roll = false;
    else
      r.problem("fixed", fmt::format("\"{}\" is not one of \"sway\", \"heave\", \"roll\"", held));
  }
  r.finish();

  BodyShape geometry{outline, body.centre, -roll * degree};  // roll is clockwise positive
  body.outline = placed_outline(geometry);
  body.angle = geometry.angle;
  c.geometry.bodies.push_back(geometry);
  c.run.bodies.push_back(body);

  // what it does in still water, by Archimedes: the water line where the displaced fluid weighs as the body
  BodyFacts facts;
  facts.body = body.label();
  facts.area = area;
  facts.mass = body.mass;
  facts.density = body.mass / area;
  facts.inertia = body.inertia;
  facts.centre = body.centre;
  const Real rho = c.run.step.density;
  facts.sinks = facts.density > rho;
  Real low = INFINITY, high = -INFINITY;
  for (const auto& x : body.outline) low = std::min(low, x[1]), high = std::max(high, x[1]);
  facts.water_level = -INFINITY;
  for (const auto& block : c.geometry.fluid) facts.water_level = std::max(facts.water_level, block.upper[1]);
  if (!facts.sinks && good_outline) {
    Real a = low, b = high;
    for (int it = 0; it < 100; ++it) {
      const Real mid = 0.5 * (a + b);
      (rho * polygon_area_below<2>(body.outline, mid) < body.mass ? a : b) = mid;
    }
    facts.draft = 0.5 * (a + b) - low;
    if (std::isfinite(facts.water_level)) facts.start_offset = low - (facts.water_level - facts.draft);
  }
  c.bodies.push_back(facts);
}

}  // namespace mps::io
