#pragma once
/// Sensors sampled during a run: pressure probes, water-level gauges, the surge front and fluid speed
/// statistics. Each one is a value type; `measure` turns the particle state into one number in SI units.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include "mps/bodies/rigid_body.hpp"
#include "mps/boundary/wall.hpp"
#include "mps/core/parallel.hpp"
#include "mps/core/particle_set.hpp"
#include "mps/operators/surface_elevation.hpp"

namespace mps {

/// Mean pressure [Pa] of the fluid, wall and body particles in a disc (ball) or a box. A probe with no such
/// particle in its region is dry and reads 0; free-surface particles in the region count with their pressure
/// of 0.
template <int Dim>
struct PressureProbe {
  bool is_box = false;
  Vec<Dim> center = Vec<Dim>::Zero();                           ///< disc centre [m]
  Real radius = 0;                                              ///< disc radius [m]
  Vec<Dim> lower = Vec<Dim>::Zero(), upper = Vec<Dim>::Zero();  ///< box corners [m]

  bool contains(const Vec<Dim>& x) const {
    if (!is_box) return (x - center).squaredNorm() <= radius * radius;
    return (x.array() >= lower.array()).all() && (x.array() <= upper.array()).all();
  }
};

/// Free-surface elevation [m] at a horizontal position: in the column of fluid particles within `half_width`
/// of it, the top of the stack that rises from the lowest particle without a vertical gap above `max_gap`
/// (splashes above the gap are ignored), plus l0 / 2, minus `datum`. NaN when the column holds no fluid.
template <int Dim>
struct WaterLevelGauge {
  Vec<Dim> position = Vec<Dim>::Zero();  ///< horizontal position; the vertical (last) component is not used
  Real half_width = 0;                   ///< [m]
  Real max_gap = 0;                      ///< [m]
  Real datum = 0;                        ///< elevation reported as 0 [m]
};

/// Leading edge of the fluid along a direction: max over fluid particles of (x_i - origin) . direction + l0 /
/// 2 [m].
template <int Dim>
struct FrontSensor {
  Vec<Dim> origin = Vec<Dim>::Zero();
  Vec<Dim> direction = Vec<Dim>::UnitX();  ///< unit vector
};

/// Root-mean-square or maximum speed of the fluid particles [m/s].
struct FluidSpeedSensor {
  bool maximum = false;
};

/// Mean pressure [Pa] on a wall around a point of its surface, moving with the wall: the wall particles of
/// its first layer (kind wall, less than l0 behind the surface) within `radius` of the surface point at
/// `height` at rest, chosen once from the particles as built. Dry rule: wall particles on the free surface
/// have P = 0, so a probe whose particles are all dry reads 0.
/// Where a wall has several faces at the height (a box-shaped tank), `normal` picks one: the face whose
/// normal into the fluid is nearest to it.
template <int Dim>
struct WallPressureProbe {
  std::int32_t wall = -1;               ///< index of the wall (its particles' group)
  Real height = 0;                      ///< [m] at rest
  Real radius = 0;                      ///< [m]
  std::optional<Vec<Dim>> normal;       ///< the face's normal into the fluid, roughly (unit), as given
  std::vector<std::uint8_t> is_member;  ///< by particle id
  Index members = 0;
  Vec<Dim> point = Vec<Dim>::Zero();        ///< the surface point, at rest [m] (set by prepare)
  Vec<Dim> face_normal = Vec<Dim>::Zero();  ///< the chosen face's unit normal into the fluid
  std::size_t face = 0;                     ///< the chosen face's segment
};

/// Force per unit span [N/m] or moment per unit span [N m/m] of the fluid pressure on a wall, from its
/// first-layer wall particles: F = sum_i p_i A_i n_i, M = sum_i (x_i - x_ref) x (p_i A_i n_i)
/// (counter-clockwise positive), n_i the unit normal of the wall's surface at the particle pointing into the
/// solid, A_i the length of surface the particle stands for (its segment's length over its particle count; 0
/// for the particles that fill a corner), both turned with the wall when it moves, like x_ref.
/// With `faces`, only the wall's faces whose normal into the fluid is within 45 degrees of it count (the
/// end wall of a box-shaped tank).
template <int Dim>
struct WallForce {
  enum class Component { fx, fy, moment, fz, mx, my };  ///< moment: about z (the 2D moment; mz in 3D)
  std::int32_t wall = -1;
  Component component = Component::fx;
  Vec<Dim> about = Vec<Dim>::Zero();      ///< x_ref at rest [m] (the moment)
  std::optional<Vec<Dim>> faces;          ///< the normal into the fluid of the faces that count (unit)
  std::optional<WallMotion<Dim>> motion;  ///< the wall's
  std::vector<Real> area;                 ///< A_i by particle id [m] (0: not on the wall's first layer)
  std::vector<Vec<Dim>> normal;           ///< n_i at rest by particle id
  Index members = 0;                      ///< particles with A_i > 0 (set by prepare)
  Real surface = 0;                       ///< sum of their A_i [m]
};

/// A floating body's motion or load: sway and heave, the displacement of its centre of mass from the start
/// [m]; roll, its angle (the initial roll included), clockwise positive (the Hadzic data's sense) [deg]; the
/// velocity of
/// the centre [m/s] and the angular velocity, clockwise positive [deg/s]; the fluid's pressure force per unit
/// span [N/m] and its moment about the centre of mass, counter-clockwise positive [N m/m].
struct BodySensor {
  enum class Quantity { sway, heave, roll, vx, vy, roll_rate, fx, fy, moment };
  std::int32_t body = -1;
  Quantity quantity = Quantity::heave;
  Real start_x = 0, start_y = 0;  ///< the centre of mass at the start [m]
  Real start_angle = 0;           ///< the angle at the start, counter-clockwise [rad]
};

namespace detail {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;
}  // namespace detail

template <int Dim>
struct Sensor {
  std::string name;
  std::variant<PressureProbe<Dim>, WaterLevelGauge<Dim>, FrontSensor<Dim>, FluidSpeedSensor,
               WallPressureProbe<Dim>, WallForce<Dim>, BodySensor>
      kind;
};

/// The SI unit of a sensor's reading, as sensors.csv's header states it ("Pa", "m", "N/m", ...).
template <int Dim>
std::string_view unit_of(const Sensor<Dim>& sensor) {
  return std::visit(detail::Overloaded{
                        [](const PressureProbe<Dim>&) -> std::string_view { return "Pa"; },
                        [](const WaterLevelGauge<Dim>&) -> std::string_view { return "m"; },
                        [](const FrontSensor<Dim>&) -> std::string_view { return "m"; },
                        [](const FluidSpeedSensor&) -> std::string_view { return "m/s"; },
                        [](const WallPressureProbe<Dim>&) -> std::string_view { return "Pa"; },
                        [](const WallForce<Dim>& f) -> std::string_view {
                          using C = typename WallForce<Dim>::Component;
                          const bool moment =
                              f.component == C::moment || f.component == C::mx || f.component == C::my;
                          if constexpr (Dim == 3) return moment ? "N m" : "N";
                          return moment ? "N m/m" : "N/m";
                        },
                        [](const BodySensor& b) -> std::string_view {
                          switch (b.quantity) {
                            case BodySensor::Quantity::sway:
                            case BodySensor::Quantity::heave:
                              return "m";
                            case BodySensor::Quantity::roll:
                              return "deg";
                            case BodySensor::Quantity::vx:
                            case BodySensor::Quantity::vy:
                              return "m/s";
                            case BodySensor::Quantity::roll_rate:
                              return "deg/s";
                            case BodySensor::Quantity::fx:
                            case BodySensor::Quantity::fy:
                              return "N/m";
                            case BodySensor::Quantity::moment:
                              return "N m/m";
                          }
                          return "";
                        },
                    },
                    sensor.kind);
}

namespace detail {
/// "(x, y, z)" with 4 significant digits.
inline std::string vec_text(const Vec<3>& v) {
  // + 0.0: a component that rounds to zero prints as 0, not -0
  return fmt::format("({:.4g}, {:.4g}, {:.4g})", v[0] + 0.0, v[1] + 0.0, v[2] + 0.0);
}
}  // namespace detail

/// `prepare` for a 3D case: a wall probe's face (the faces within l0 / 2 of its point, one chosen by
/// `normal` when several are) and particles; a wall force's first-layer particles with the face each stands
/// behind (the nearest one it projects onto), its normal and its share of the face's area.
inline std::string prepare_3d(Sensor<3>& sensor, const ParticleSet<3>& p, std::span<const Wall<3>> walls,
                              Real l0) {
  const Real near = std::cos(3.14159265358979323846 / 4);  // a normal within 45 degrees
  const auto on_first_layer = [&](Index i, std::int32_t wall) {
    return p.kind[i] == ParticleKind::wall && p.group[i] == wall &&
           distance_to(walls[wall], p.position[i]) < l0;
  };
  if (auto* probe = std::get_if<WallPressureProbe<3>>(&sensor.kind)) {
    const Wall<3>& w = walls[probe->wall];
    std::vector<std::size_t> faces;
    for (std::size_t f = 0; f < w.faces.size(); ++f)
      if ((w.faces[f].nearest(probe->point) - probe->point).norm() <= l0 / 2) faces.push_back(f);
    if (faces.empty())
      return fmt::format("its point {} m is not on a face of wall {} (none within l0 / 2)",
                         detail::vec_text(probe->point), w.label());
    const auto list = [&] {
      std::string text;
      for (std::size_t f : faces)
        text += fmt::format("{}normal into the fluid {}", text.empty() ? "" : "; ",
                            detail::vec_text(w.faces[f].normal));
      return text;
    };
    // the face the point is on; without a normal, faces as near as it (within l0 / 20: an edge) make it
    // ambiguous, while a neighbour that merely comes within l0 / 2 (a column's next side) does not
    const auto gap = [&](std::size_t f) { return (w.faces[f].nearest(probe->point) - probe->point).norm(); };
    std::size_t chosen = faces[0];
    for (std::size_t f : faces)
      if (gap(f) < gap(chosen)) chosen = f;
    if (!probe->normal) std::erase_if(faces, [&](std::size_t f) { return gap(f) > gap(chosen) + l0 / 20; });
    if (probe->normal) {
      for (std::size_t f : faces)
        if (w.faces[f].normal.dot(*probe->normal) > w.faces[chosen].normal.dot(*probe->normal)) chosen = f;
      if (!(w.faces[chosen].normal.dot(*probe->normal) > near))
        return fmt::format(
            "no face of wall {} at {} m has its normal within 45 degrees of normal = {}: its faces there: {}",
            w.label(), detail::vec_text(probe->point), detail::vec_text(*probe->normal), list());
    } else if (faces.size() > 1) {
      return fmt::format(
          "{} faces of wall {} meet at {} m ({}): choose one with normal = [nx, ny, nz], its normal "
          "into the fluid",
          faces.size(), w.label(), detail::vec_text(probe->point), list());
    }
    probe->point = w.faces[chosen].nearest(probe->point);
    probe->face_normal = w.faces[chosen].normal;
    probe->face = chosen;
    probe->height = probe->point[2];
    probe->is_member.assign(p.size(), 0);
    probe->members = 0;
    for (Index i = 0; i < p.size(); ++i)
      if (on_first_layer(i, probe->wall) && (p.position[i] - probe->point).norm() <= probe->radius &&
          (p.position[i] - probe->point).dot(probe->face_normal) < 0) {
        probe->is_member[p.id[i]] = 1;
        ++probe->members;
      }
    if (probe->members == 0)
      return fmt::format("no wall particle of wall {} within radius {:g} m of its surface at {} m", w.label(),
                         probe->radius, detail::vec_text(probe->point));
    return "";
  }
  if (auto* force = std::get_if<WallForce<3>>(&sensor.kind)) {
    const Wall<3>& w = walls[force->wall];
    force->motion = w.motion;
    force->area.assign(p.size(), 0);
    force->normal.assign(p.size(), Vec<3>::Zero());
    force->members = 0;
    force->surface = 0;
    for (Index i = 0; i < p.size(); ++i) {
      if (!on_first_layer(i, force->wall)) continue;
      const Vec<3> x = p.position[i];
      Real best = std::numeric_limits<Real>::infinity();
      for (const WallFace& f : w.faces) {
        const Real u = (x - f.origin).dot(f.edge_u) / f.edge_u.squaredNorm();
        const Real v = (x - f.origin).dot(f.edge_v) / f.edge_v.squaredNorm();
        if (!(u > 0 && u < 1 && v > 0 && v < 1)) continue;
        const Real d = std::abs((x - f.origin).dot(f.normal));
        if (!(d < best)) continue;
        best = d;
        const bool counted = !force->faces || f.normal.dot(*force->faces) > near;
        force->normal[p.id[i]] = -f.normal;
        const Real lu = f.edge_u.norm(), lv = f.edge_v.norm();
        force->area[p.id[i]] =
            counted ? lu / std::max(1.0, std::round(lu / l0)) * lv / std::max(1.0, std::round(lv / l0)) : 0;
      }
      force->members += force->area[p.id[i]] > 0;
      force->surface += force->area[p.id[i]];
    }
    if (force->members == 0)
      return force->faces
                 ? fmt::format(
                       "wall {} has no face with its normal into the fluid within 45 degrees of normal = {}",
                       w.label(), detail::vec_text(*force->faces))
                 : fmt::format("wall {} has no first-layer wall particle", w.label());
    return "";
  }
  return "";
}

/// Chooses the particles of a wall sensor from the particles as built (rest positions; a wall's index is its
/// particles' group); returns why it cannot ("" when it can). Other sensors need nothing.
template <int Dim>
std::string prepare(Sensor<Dim>& sensor, const ParticleSet<Dim>& p, std::span<const Wall<Dim>> walls,
                    Real l0) {
  if constexpr (Dim == 3) {
    return prepare_3d(sensor, p, walls, l0);
  } else {
    const auto on_first_layer = [&](Index i, std::int32_t wall) {
      return p.kind[i] == ParticleKind::wall && p.group[i] == wall &&
             distance_to(walls[wall], p.position[i]) < l0;
    };
    // a segment's unit normal into the fluid (away from the solid)
    const auto fluid_normal = [](const Wall<2>& w, std::size_t s) {
      const Vec<2> t = (w.points[(s + 1) % w.points.size()] - w.points[s]).normalized();
      return w.solid_on_right ? Vec<2>(-t[1], t[0]) : Vec<2>(t[1], -t[0]);
    };
    const auto vec = [](const Vec<2>& v) { return fmt::format("({:.4g}, {:.4g})", v[0], v[1]); };
    const Real near = std::cos(3.14159265358979323846 / 4);  // a normal within 45 degrees
    if (auto* probe = std::get_if<WallPressureProbe<2>>(&sensor.kind)) {
      const Wall<2>& w = walls[probe->wall];
      // the faces that span the height, each with its surface point there
      struct Face {
        std::size_t segment;
        Vec<2> point, normal;
      };
      std::vector<Face> faces;
      for (std::size_t s = 0; s < w.n_segments(); ++s) {
        const Vec<2> a = w.points[s], b = w.points[(s + 1) % w.points.size()];
        if ((a[1] - probe->height) * (b[1] - probe->height) > 0 || a[1] == b[1]) continue;
        const Vec<2> x = a + (probe->height - a[1]) / (b[1] - a[1]) * (b - a);
        // a vertex shared by two segments that both span the height is one face point, the first's
        if (!faces.empty() && (faces.back().point - x).norm() < 1e-9 && faces.back().segment + 1 == s)
          continue;
        faces.push_back({s, x, fluid_normal(w, s)});
      }
      if (faces.empty())
        return fmt::format("the surface of wall {} does not reach the height {:g} m", w.label(),
                           probe->height);
      const auto list = [&] {
        std::string text;
        for (const auto& f : faces)
          text += fmt::format("{}at {} m with normal into the fluid {}", text.empty() ? "" : "; ",
                              vec(f.point), vec(f.normal));
        return text;
      };
      std::size_t chosen = 0;
      if (probe->normal) {
        for (std::size_t k = 1; k < faces.size(); ++k)
          if (faces[k].normal.dot(*probe->normal) > faces[chosen].normal.dot(*probe->normal)) chosen = k;
        if (!(faces[chosen].normal.dot(*probe->normal) > near))
          return fmt::format(
              "no face of wall {} at the height {:g} m has its normal within 45 degrees of normal "
              "= {}: its faces there: {}",
              w.label(), probe->height, vec(*probe->normal), list());
      } else if (faces.size() > 1) {
        return fmt::format(
            "wall {} has {} faces at the height {:g} m ({}): choose one with normal = [nx, ny], "
            "its normal into the fluid",
            w.label(), faces.size(), probe->height, list());
      }
      probe->point = faces[chosen].point;
      probe->face_normal = faces[chosen].normal;
      probe->face = faces[chosen].segment;
      probe->is_member.assign(p.size(), 0);
      probe->members = 0;
      for (Index i = 0; i < p.size(); ++i)
        if (on_first_layer(i, probe->wall) && (p.position[i] - probe->point).norm() <= probe->radius) {
          probe->is_member[p.id[i]] = 1;
          ++probe->members;
        }
      if (probe->members == 0)
        return fmt::format("no wall particle of wall {} within radius {:g} m of its surface at {} m",
                           w.label(), probe->radius, vec(probe->point));
      return "";
    }
    if (auto* force = std::get_if<WallForce<2>>(&sensor.kind)) {
      const Wall<2>& w = walls[force->wall];
      force->motion = w.motion;
      force->area.assign(p.size(), 0);
      force->normal.assign(p.size(), Vec<2>::Zero());
      force->members = 0;
      force->surface = 0;
      for (Index i = 0; i < p.size(); ++i) {
        if (!on_first_layer(i, force->wall)) continue;
        // the segment the particle stands behind: the nearest one it projects onto
        const Vec<2> x = p.position[i];
        Real best = std::numeric_limits<Real>::infinity();
        for (std::size_t s = 0; s < w.n_segments(); ++s) {
          const Vec<2> a = w.points[s], e = w.points[(s + 1) % w.points.size()] - a;
          const Real u = (x - a).dot(e) / e.squaredNorm();
          if (!(u > 0 && u < 1)) continue;
          const Real d = (a + u * e - x).norm();
          if (!(d < best)) continue;
          best = d;
          const bool counted = !force->faces || fluid_normal(w, s).dot(*force->faces) > near;
          force->normal[p.id[i]] = -fluid_normal(w, s);
          const Real length = e.norm();
          force->area[p.id[i]] = counted ? length / std::max(1.0, std::round(length / l0)) : 0;
        }
        force->members += force->area[p.id[i]] > 0;
        force->surface += force->area[p.id[i]];
      }
      if (force->members == 0)
        return force->faces ? fmt::format(
                                  "wall {} has no face with its normal into the fluid within 45 degrees "
                                  "of normal = {}",
                                  w.label(), vec(*force->faces))
                            : fmt::format("wall {} has no first-layer wall particle", w.label());
      return "";
    }
    return "";
  }
}

/// Where a sensor reads and what, in words, for `mps check` and summary.json: a probe's region, a gauge's
/// x, a wall sensor's wall, face, normal and particles, a body sensor's body (after `prepare`).
template <int Dim>
std::string describe(const Sensor<Dim>& sensor, std::span<const Wall<Dim>> walls,
                     std::span<const RigidBody<Dim>> bodies) {
  const auto vec = [](const Vec<Dim>& v) {
    std::string text = "(";
    for (int d = 0; d < Dim; ++d) text += fmt::format("{}{:.4g}", d ? ", " : "", v[d] + 0.0);  // no -0
    return text + ")";
  };
  return std::visit(
      detail::Overloaded{
          [&](const PressureProbe<Dim>& probe) -> std::string {
            return probe.is_box
                       ? fmt::format("mean pressure of the fluid and wall particles in the box {} to {} m",
                                     vec(probe.lower), vec(probe.upper))
                       : fmt::format("mean pressure of the fluid and wall particles within {:g} m of {} m",
                                     probe.radius, vec(probe.center));
          },
          [&](const WaterLevelGauge<Dim>& g) -> std::string {
            return fmt::format(
                "free-surface elevation at {} m (the fluid within {:g} m of it; splashes above a gap "
                "of {:g} "
                "m left out), above {:g} m",
                Dim == 2 ? fmt::format("x = {:g}", g.position[0])
                         : fmt::format("(x, y) = ({:g}, {:g})", g.position[0], g.position[1]),
                g.half_width, g.max_gap, g.datum);
          },
          [&](const FrontSensor<Dim>& f) -> std::string {
            return fmt::format("leading edge of the fluid from {} m along {}", vec(f.origin),
                               vec(f.direction));
          },
          [&](const FluidSpeedSensor& f) -> std::string {
            return f.maximum ? "largest speed of the fluid particles" : "RMS speed of the fluid particles";
          },
          [&](const WallPressureProbe<Dim>& probe) -> std::string {
            const Wall<Dim>& w = walls[probe.wall];
            if constexpr (Dim == 3)
              return fmt::format(
                  "pressure on wall {} at {} m, on its face with normal into the fluid {}: the mean of {} "
                  "first-layer wall particle(s) within {:g} m",
                  w.label(), vec(probe.point), vec(probe.face_normal), probe.members, probe.radius);
            return fmt::format(
                "pressure on wall {} at {} m, on its face from {} to {} m with normal into the fluid {}: the "
                "mean of "
                "{} first-layer wall particle(s) within {:g} m{}",
                w.label(), vec(probe.point), vec(w.points[probe.face]),
                vec(w.points[(probe.face + 1) % w.points.size()]), vec(probe.face_normal), probe.members,
                probe.radius, w.motion ? ", moving with the wall" : "");
          },
          [&](const WallForce<Dim>& f) -> std::string {
            const Wall<Dim>& w = walls[f.wall];
            if constexpr (Dim == 3) {
              using C = typename WallForce<Dim>::Component;
              const char* names[] = {"x force", "y force",        "moment about z",
                                     "z force", "moment about x", "moment about y"};
              const bool moment = f.component == C::moment || f.component == C::mx || f.component == C::my;
              return fmt::format(
                  "{}{} of the fluid's pressure on wall {}: {} first-layer wall particles over {:.4g} m^2 of "
                  "its "
                  "surface{}",
                  names[static_cast<int>(f.component)],
                  moment ? fmt::format(" about {} m", vec(f.about)) : "", w.label(), f.members, f.surface,
                  f.faces ? fmt::format(" (its faces with normal into the fluid near {})", vec(*f.faces))
                          : std::string());
            }
            const std::string what =
                f.component == WallForce<Dim>::Component::moment
                    ? fmt::format("moment about {} m (counter-clockwise positive)", vec(f.about))
                    : std::string(f.component == WallForce<Dim>::Component::fx ? "x" : "y") + " force";
            return fmt::format(
                "{} of the fluid's pressure on wall {}, per unit span: {} first-layer wall particles "
                "over {:.4g} m of its surface{}",
                what, w.label(), f.members, f.surface,
                f.faces ? fmt::format(" (its faces with normal into the fluid near {})", vec(*f.faces))
                        : std::string());
          },
          [&](const BodySensor& b) -> std::string {
            constexpr const char* words[] = {
                "sway (x displacement of the centre of mass from the start)",
                "heave (y displacement of the centre of mass from the start)",
                "roll (clockwise positive, the initial roll included)",
                "x velocity of the centre of mass",
                "y velocity of the centre of mass",
                "roll rate (clockwise positive)",
                "x force of the fluid's pressure",
                "y force of the fluid's pressure (without the weight)",
                "moment of the fluid's pressure about the centre of mass (counter-clockwise positive)"};
            const bool load = b.quantity == BodySensor::Quantity::fx ||
                              b.quantity == BodySensor::Quantity::fy ||
                              b.quantity == BodySensor::Quantity::moment;
            return fmt::format("{} {} body {}", words[static_cast<int>(b.quantity)], load ? "on" : "of",
                               b.body >= 0 && static_cast<std::size_t>(b.body) < bodies.size()
                                   ? bodies[b.body].label()
                                   : std::string("?"));
          },
      },
      sensor.kind);
}

/// How many fluid particles of `p` are in the region a sensor reads: a probe's disc or box, a gauge's
/// column, the disc of a wall probe's radius around its surface point; -1 for the sensors that read no
/// region (the front, the fluid's speed, wall forces, bodies). 0 at t = 0 means the sensor is dry there.
template <int Dim>
Index fluid_in_region(const Sensor<Dim>& sensor, const ParticleSet<Dim>& p) {
  const auto count = [&](auto&& inside) {
    Index n = 0;
    for (Index i = 0; i < p.n_active(); ++i) n += p.kind[i] == ParticleKind::fluid && inside(p.position[i]);
    return n;
  };
  if (const auto* probe = std::get_if<PressureProbe<Dim>>(&sensor.kind))
    return count([&](const Vec<Dim>& x) { return probe->contains(x); });
  if (const auto* gauge = std::get_if<WaterLevelGauge<Dim>>(&sensor.kind))
    return count([&](const Vec<Dim>& x) {
      Real d2 = 0;
      for (int d = 0; d < Dim - 1; ++d) d2 += (x[d] - gauge->position[d]) * (x[d] - gauge->position[d]);
      return d2 <= gauge->half_width * gauge->half_width;
    });
  if (const auto* probe = std::get_if<WallPressureProbe<Dim>>(&sensor.kind))
    return count([&](const Vec<Dim>& x) { return (x - probe->point).norm() <= probe->radius; });
  return -1;
}

namespace detail {
/// A sum and a count, added together in one `ordered_sum` pass.
struct SumCount {
  Real sum = 0;
  Index count = 0;
  SumCount& operator+=(const SumCount& o) {
    sum += o.sum;
    count += o.count;
    return *this;
  }
};
}  // namespace detail

/// The reading of one sensor for the active particles of `p` at time t [s]; `l0` is the particle spacing [m];
/// `bodies` the floating bodies' states.
template <int Dim>
Real measure(const Sensor<Dim>& sensor, const ParticleSet<Dim>& p, Real l0, Real t = 0,
             std::span<const BodyState<Dim>> bodies = {}) {
  const Index n = p.n_active();
  return std::visit(
      detail::Overloaded{
          [&](const BodySensor& b) -> Real {
            if constexpr (Dim == 2) {
              constexpr Real degrees = 180 / 3.14159265358979323846;
              const BodyState<Dim>& s = bodies[b.body];
              const RigidFrame<Dim>& f = s.frame;
              switch (b.quantity) {
                case BodySensor::Quantity::sway:
                  return f.position[0] - b.start_x;
                case BodySensor::Quantity::heave:
                  return f.position[1] - b.start_y;
                case BodySensor::Quantity::roll:
                  return -(b.start_angle + f.orientation.angle) * degrees;
                case BodySensor::Quantity::vx:
                  return f.velocity[0];
                case BodySensor::Quantity::vy:
                  return f.velocity[1];
                case BodySensor::Quantity::roll_rate:
                  return -f.omega * degrees;
                case BodySensor::Quantity::fx:
                  return s.force[0];
                case BodySensor::Quantity::fy:
                  return s.force[1];
                case BodySensor::Quantity::moment:
                  return s.moment;
              }
              return 0;
            } else {
              (void)b;  // the case reader refuses body sensors in 3D (no 3D bodies yet)
              return std::numeric_limits<Real>::quiet_NaN();
            }
          },
          [&](const PressureProbe<Dim>& probe) -> Real {
            const auto s = ordered_sum<detail::SumCount>(n, [&](Index i) {
              return carries_pressure(p.kind[i]) && probe.contains(p.position[i])
                         ? detail::SumCount{p.pressure[i], 1}
                         : detail::SumCount{};
            });
            return s.count > 0 ? s.sum / s.count : 0;
          },
          [&](const WaterLevelGauge<Dim>& gauge) -> Real {
            std::vector<Real> heights;
            return surface_height(p, gauge.position, gauge.half_width, gauge.max_gap, l0, heights) -
                   gauge.datum;
          },
          [&](const FrontSensor<Dim>& front) -> Real {
            const Real lead = parallel_max<Real>(n, std::numeric_limits<Real>::lowest(), [&](Index i) {
              return p.kind[i] == ParticleKind::fluid ? (p.position[i] - front.origin).dot(front.direction)
                                                      : std::numeric_limits<Real>::lowest();
            });
            return lead + l0 / 2;
          },
          [&](const FluidSpeedSensor& speed) -> Real {
            if (speed.maximum)
              return std::sqrt(parallel_max<Real>(n, Real(0), [&](Index i) {
                return p.kind[i] == ParticleKind::fluid ? p.velocity[i].squaredNorm() : Real(0);
              }));
            const auto s = ordered_sum<detail::SumCount>(n, [&](Index i) {
              return p.kind[i] == ParticleKind::fluid ? detail::SumCount{p.velocity[i].squaredNorm(), 1}
                                                      : detail::SumCount{};
            });
            return s.count > 0 ? std::sqrt(s.sum / s.count) : 0;
          },
          [&](const WallPressureProbe<Dim>& probe) -> Real {
            const auto s = ordered_sum<detail::SumCount>(n, [&](Index i) {
              return probe.is_member[p.id[i]] ? detail::SumCount{p.pressure[i], 1} : detail::SumCount{};
            });
            return s.count > 0 ? s.sum / s.count : 0;
          },
          [&](const WallForce<Dim>& force) -> Real {
            const auto turn = [&](const Vec<Dim>& v) { return force.motion ? force.motion->turn(v, t) : v; };
            const Vec<Dim> about = force.motion ? force.motion->place(force.about, t).first : force.about;
            return ordered_sum<Real>(n, [&](Index i) -> Real {
              const Real a = force.area[p.id[i]];
              if (!(a > 0)) return 0;
              const Vec<Dim> f = (p.pressure[i] * a) * turn(force.normal[p.id[i]]);
              const Vec<Dim> r = p.position[i] - about;
              switch (force.component) {
                case WallForce<Dim>::Component::fx:
                  return f[0];
                case WallForce<Dim>::Component::fy:
                  return f[1];
                case WallForce<Dim>::Component::moment:
                  return (p.position[i][0] - about[0]) * f[1] - (p.position[i][1] - about[1]) * f[0];
                case WallForce<Dim>::Component::fz:
                  if constexpr (Dim == 3) return f[2];
                  return 0;
                case WallForce<Dim>::Component::mx:
                  if constexpr (Dim == 3) return r[1] * f[2] - r[2] * f[1];
                  return 0;
                case WallForce<Dim>::Component::my:
                  if constexpr (Dim == 3) return r[2] * f[0] - r[0] * f[2];
                  return 0;
              }
              return 0;
            });
          },
      },
      sensor.kind);
}

}  // namespace mps
