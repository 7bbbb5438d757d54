#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "mps/core/error.hpp"
#include "mps/io/case_sections.hpp"

namespace mps::io {

namespace {

/// A direction given as [x, y(, z)]: its unit vector (a zero one is refused).
template <int Dim>
Vec<Dim> direction(TableReader& r, std::string_view key) {
  const Vec<Dim> v = r.point<Dim>(key, std::nullopt);
  if (!(v.norm() > 0)) {
    r.problem(key, "must not be zero");
    return Vec<Dim>::UnitX();
  }
  return v.normalized();
}

/// One [[sensor]] table of a case of either dimension; the keys that differ: a gauge's place (x in 2D,
/// position = [x, y] in 3D), a wall probe's (its height in 2D, a point of the face in 3D), a wall force's
/// components (fx, fy, moment in 2D; fx, fy, fz, mx, my, mz in 3D); body sensors are 2D only.
template <int Dim>
void read_any_sensor(TableReader r, Case<Dim>& c, std::set<std::string>& names) {
  Sensor<Dim> s;
  const Real l0 = c.run.step.spacing;
  s.name = r.text("name", std::nullopt);
  if (r.has("name")) {
    if (!valid_name(s.name))
      r.problem("name", "use letters, digits, '_', '-' and '.' only (it becomes a CSV column)");
    else if (s.name == "t")
      r.problem("name", "\"t\" is the time column");
    else if (!names.insert(s.name).second)
      r.problem("name", fmt::format("\"{}\" is used by another sensor", s.name));
  }
  enum class Type { pressure, water_level, front, fluid_speed, wall_pressure, wall_force, body };
  const std::vector<std::pair<std::string, Type>> types{{"pressure", Type::pressure},
                                                        {"water_level", Type::water_level},
                                                        {"front", Type::front},
                                                        {"fluid_speed", Type::fluid_speed},
                                                        {"wall_pressure", Type::wall_pressure},
                                                        {"wall_force", Type::wall_force},
                                                        {"body", Type::body}};
  // an unknown (or missing) type is the one mistake: the keys of the type meant are not judged by another's
  if (const bool given = r.has("type"), known = given && r.holds_one_of("type", types); !known) {
    r.choice<Type>("type", std::nullopt, types);
    r.ignore_the_rest();
    return;
  }
  const Type type = r.choice<Type>("type", std::nullopt, types);
  // a wall sensor names its wall
  const auto wall_index = [&]() -> std::int32_t {
    const std::string name = r.text("wall", std::nullopt);
    for (std::size_t k = 0; k < c.run.walls.size(); ++k)
      if (!c.run.walls[k].name.empty() && c.run.walls[k].name == name) return static_cast<std::int32_t>(k);
    if (r.has("wall")) {
      std::string known;
      for (const auto& w : c.run.walls)
        if (!w.name.empty()) known += (known.empty() ? "\"" : ", \"") + w.name + "\"";
      r.problem("wall", fmt::format("no wall is named \"{}\" ({})", name,
                                    known.empty() ? "no wall has a name: give one in [[geometry.wall]]"
                                                  : "the named walls: " + known));
    }
    return -1;
  };
  switch (type) {
    case Type::pressure: {
      PressureProbe<Dim> probe;
      const bool disc = r.has("position"), box = r.has("min") || r.has("max");
      if (disc == box) {
        r.problem("position", "give either position (with radius) for a disc or min and max for a box");
        break;
      }
      probe.is_box = box;
      if (disc) {
        probe.center = r.point<Dim>("position", std::nullopt);
        probe.radius = r.number("radius", 2.0 * l0, positive);
      } else {
        probe.lower = r.point<Dim>("min", std::nullopt);
        probe.upper = r.point<Dim>("max", std::nullopt);
        if ((probe.upper.array() <= probe.lower.array()).any())
          r.problem("max", "must be greater than min in every component");
      }
      s.kind = probe;
      break;
    }
    case Type::water_level: {
      WaterLevelGauge<Dim> g;
      if constexpr (Dim == 2) {
        g.position[0] = r.number("x", std::nullopt);
      } else {
        const auto xy = r.numbers("position", 2, std::nullopt);
        g.position[0] = xy[0], g.position[1] = xy[1];
      }
      g.half_width = r.number("half_width", l0, positive);
      g.max_gap = r.number("max_gap", 2.0 * l0, positive);
      g.datum = r.number("datum", 0.0);
      s.kind = g;
      break;
    }
    case Type::front: {
      FrontSensor<Dim> f;
      f.origin = r.point<Dim>("origin", Vec<Dim>::Zero());
      const Vec<Dim> d = r.point<Dim>("direction", Vec<Dim>::UnitX());
      if (!(d.norm() > 0))
        r.problem("direction", "must not be zero");
      else
        f.direction = d.normalized();
      s.kind = f;
      break;
    }
    case Type::fluid_speed: {
      s.kind = FluidSpeedSensor{r.choice<bool>("statistic", "rms", {{"rms", false}, {"max", true}})};
      break;
    }
    case Type::wall_pressure: {
      WallPressureProbe<Dim> probe;
      probe.wall = wall_index();
      if constexpr (Dim == 2)
        probe.height = r.number("height", std::nullopt);
      else
        probe.point = r.point<Dim>("point", std::nullopt);
      probe.radius = r.number("radius", 1.5 * l0, positive);
      if (r.has("normal")) probe.normal = direction<Dim>(r, "normal");
      s.kind = probe;
      break;
    }
    case Type::wall_force: {
      using Component = typename WallForce<Dim>::Component;
      WallForce<Dim> force;
      force.wall = wall_index();
      if constexpr (Dim == 2)
        force.component = r.choice<Component>(
            "component", std::nullopt,
            {{"fx", Component::fx}, {"fy", Component::fy}, {"moment", Component::moment}});
      else
        force.component = r.choice<Component>("component", std::nullopt,
                                              {{"fx", Component::fx},
                                               {"fy", Component::fy},
                                               {"fz", Component::fz},
                                               {"mx", Component::mx},
                                               {"my", Component::my},
                                               {"mz", Component::moment}});
      // the moment's point, at rest: by default the wall's lowest surface point (a wall's foot, a flap's
      // hinge)
      Vec<Dim> foot = Vec<Dim>::Zero();
      // (a wall whose points were refused has none: its problem is reported already)
      if (force.wall >= 0 && !c.run.walls[force.wall].points.empty()) {
        const auto& points = c.run.walls[force.wall].points;
        foot = *std::min_element(points.begin(), points.end(), [](const Vec<Dim>& a, const Vec<Dim>& b) {
          return a[Dim - 1] < b[Dim - 1];
        });
        if (c.run.walls[force.wall].motion &&
            c.run.walls[force.wall].motion->kind == WallMotion<Dim>::Kind::rotation)
          foot = c.run.walls[force.wall].motion->hinge;
      }
      if constexpr (Dim == 3)  // 3D: the lowest corner of the wall's bounding box
        if (force.wall >= 0) foot = bounding_box(c.run.walls[force.wall]).first;
      force.about = r.point<Dim>("about", foot);
      if (r.has("normal")) force.faces = direction<Dim>(r, "normal");
      s.kind = force;
      break;
    }
    case Type::body: {
      if constexpr (Dim == 3) {
        r.problem("type", "body sensors are 2D only so far, as floating bodies are");
        r.ignore_the_rest();
        return;
      }
      BodySensor b;
      const std::string name = r.text("body", std::nullopt);
      for (std::size_t k = 0; k < c.run.bodies.size(); ++k)
        if (c.run.bodies[k].name == name) b.body = static_cast<std::int32_t>(k);
      if (r.has("body") && b.body < 0) {
        std::string known;
        for (const auto& body : c.run.bodies) known += (known.empty() ? "\"" : ", \"") + body.name + "\"";
        r.problem("body", fmt::format("no body is named \"{}\" ({})", name,
                                      known.empty() ? "the case has no [[body]]" : "the bodies: " + known));
      }
      b.quantity = r.choice<BodySensor::Quantity>("quantity", std::nullopt,
                                                  {{"sway", BodySensor::Quantity::sway},
                                                   {"heave", BodySensor::Quantity::heave},
                                                   {"roll", BodySensor::Quantity::roll},
                                                   {"vx", BodySensor::Quantity::vx},
                                                   {"vy", BodySensor::Quantity::vy},
                                                   {"roll_rate", BodySensor::Quantity::roll_rate},
                                                   {"fx", BodySensor::Quantity::fx},
                                                   {"fy", BodySensor::Quantity::fy},
                                                   {"moment", BodySensor::Quantity::moment}});
      if (b.body >= 0) {
        b.start_x = c.run.bodies[b.body].centre[0];
        b.start_y = c.run.bodies[b.body].centre[1];
        b.start_angle = c.run.bodies[b.body].angle;
      }
      s.kind = b;
      break;
    }
  }
  r.finish();
  c.run.sensors.push_back(std::move(s));
}

}  // namespace

void read_sensor(TableReader r, Case<2>& c, std::set<std::string>& names) {
  read_any_sensor<2>(std::move(r), c, names);
}

void read_sensor(TableReader r, Case<3>& c, std::set<std::string>& names) {
  read_any_sensor<3>(std::move(r), c, names);
}

}  // namespace mps::io
