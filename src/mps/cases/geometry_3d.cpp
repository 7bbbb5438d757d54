/// The particles of a 3D geometry: box tanks and obstacles with their layers, then the fluid boxes.
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <utility>

#include <fmt/format.h>

#include "mps/cases/geometry.hpp"
#include "mps/core/error.hpp"

namespace mps {

namespace {

/// The number of particles along a face of length `length` at spacing l0, and their spacing: the length over
/// the nearest whole number of l0 (at least one), as a 2D wall's segment has, so that a face whose length is
/// not a multiple of l0 has no gap wider than l0 in its layers (a 3.22 m tank at l0 = 0.05 m: 64 particles
/// 0.0503 m apart, where the lattice would leave 1.4 l0 at one end).
std::pair<long, Real> face_spacing(Real length, Real l0) {
  const long n = std::max(1L, std::lround(length / l0));
  return {n, length / static_cast<Real>(n)};
}

/// The coordinates of one axis of a tank's layers and inside, each with its layer (-1: inside the box):
/// layer m at (m + 1/2) l0 outside each closed face, the inside at lower + (i + 1/2) s, s the face spacing.
std::vector<std::pair<Real, int>> tank_axis(Real lower, Real upper, int layers, bool open_high, Real l0) {
  std::vector<std::pair<Real, int>> out;
  for (int m = layers - 1; m >= 0; --m) out.emplace_back(lower - (m + 0.5) * l0, m);
  const auto [n, s] = face_spacing(upper - lower, l0);
  for (long i = 0; i < n; ++i) out.emplace_back(lower + (static_cast<Real>(i) + 0.5) * s, -1);
  if (!open_high)
    for (int m = 0; m < layers; ++m) out.emplace_back(upper + (m + 0.5) * l0, m);
  return out;
}

/// The coordinates lower + (i + 1/2) s of an obstacle's axis, s its face spacing.
std::vector<Real> face_axis(Real lower, Real upper, Real l0) {
  std::vector<Real> out;
  const auto [n, s] = face_spacing(upper - lower, l0);
  for (long i = 0; i < n; ++i) out.push_back(lower + (static_cast<Real>(i) + 0.5) * s);
  return out;
}

/// The lattice coordinates lower + (i + 1/2) l0 of one axis below upper (a fluid block's).
std::vector<Real> lattice_axis(Real lower, Real upper, Real l0) {
  std::vector<Real> out;
  for (long i = 0;; ++i) {
    const Real x = lower + (static_cast<Real>(i) + 0.5) * l0;
    if (!(x < upper)) break;
    out.push_back(x);
  }
  return out;
}

/// The part of the convex counter-clockwise polygon `poly` at least d inside every side of `outline` (the
/// sides' lines moved inwards by d, each clipping the polygon: Sutherland-Hodgman); empty when nothing is
/// left.
std::vector<Vec<2>> inset(const std::vector<Vec<2>>& outline, Real d) {
  std::vector<Vec<2>> poly = outline;
  for (std::size_t k = 0; k < outline.size() && !poly.empty(); ++k) {
    const Vec<2> a = outline[k], t = (outline[(k + 1) % outline.size()] - a).normalized();
    const Vec<2> inward(-t[1], t[0]);
    const auto depth = [&](const Vec<2>& x) { return (x - a).dot(inward) - d; };  // >= 0: kept
    std::vector<Vec<2>> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec<2> p = poly[i], q = poly[(i + 1) % poly.size()];
      const Real dp = depth(p), dq = depth(q);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) out.push_back(p + dp / (dp - dq) * (q - p));
    }
    poly = std::move(out);
  }
  return poly.size() < 3 ? std::vector<Vec<2>>{} : poly;
}

/// Points spaced evenly along a closed polygon: its perimeter over the nearest whole number of l0, the first
/// half a spacing from its first vertex; one point, its centroid, when the perimeter is shorter than l0.
std::vector<Vec<2>> along(const std::vector<Vec<2>>& poly, Real l0) {
  Real perimeter = 0;
  for (std::size_t k = 0; k < poly.size(); ++k) perimeter += (poly[(k + 1) % poly.size()] - poly[k]).norm();
  if (perimeter < l0) {
    Vec<2> c = Vec<2>::Zero();
    for (const auto& x : poly) c += x;
    return {c / static_cast<Real>(poly.size())};
  }
  const auto [n, s] = face_spacing(perimeter, l0);
  std::vector<Vec<2>> out;
  std::size_t k = 0;
  Real start = 0;  // the arc length at poly[k]
  for (long i = 0; i < n; ++i) {
    const Real arc = (static_cast<Real>(i) + 0.5) * s;
    Real length = (poly[(k + 1) % poly.size()] - poly[k]).norm();
    while (arc > start + length && k + 1 < poly.size()) {
      start += length;
      ++k;
      length = (poly[(k + 1) % poly.size()] - poly[k]).norm();
    }
    const Real w = length > 0 ? std::min<Real>(1, (arc - start) / length) : 0;
    out.push_back(poly[k] + w * (poly[(k + 1) % poly.size()] - poly[k]));
  }
  return out;
}

/// A column's first ring, side by side: on each side its length over the nearest whole number of l0 (at least
/// one) apart, l0 / 2 behind it, as a box's face has them, so that each stands for its side's length over
/// their number (the wall sensors' rule).
std::vector<Vec<2>> first_ring(const std::vector<Vec<2>>& outline, Real l0) {
  std::vector<Vec<2>> out;
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Vec<2> a = outline[k], e = outline[(k + 1) % outline.size()] - a;
    const Vec<2> t = e.normalized(), inward(-t[1], t[0]);
    const auto [n, s] = face_spacing(e.norm(), l0);
    for (long i = 0; i < n; ++i) out.push_back(a + (static_cast<Real>(i) + 0.5) * s * t + (l0 / 2) * inward);
  }
  return out;
}

/// Whether x lies within the column's outline grown by `margin` (its signed distance to every side below it).
bool in_outline(const std::vector<Vec<2>>& outline, const Vec<2>& x, Real margin) {
  for (std::size_t k = 0; k < outline.size(); ++k) {
    const Vec<2> a = outline[k], t = (outline[(k + 1) % outline.size()] - a).normalized();
    if ((x - a).dot(Vec<2>(-t[1], t[0])) <= -margin) return false;
  }
  return true;
}

/// Whether a wall box is an obstacle resting on a tank's floor (its bottom face then has no layers).
bool rests_on_floor(const Geometry<3>& g, const WallBox& w, Real l0) {
  for (const auto& t : g.walls)
    if (!t.obstacle && std::abs(w.lower[2] - t.lower[2]) <= l0 / 2) return true;
  return false;
}

/// Points within a distance of each other are one: a hash grid of cells of that size.
class NearPoints {
 public:
  explicit NearPoints(Real distance) : d_(distance) {}
  bool near(const Vec<3>& x) const {
    const auto c = cell(x);
    for (long i = -1; i <= 1; ++i)
      for (long j = -1; j <= 1; ++j)
        for (long k = -1; k <= 1; ++k) {
          const auto it = grid_.find(key({c[0] + i, c[1] + j, c[2] + k}));
          if (it == grid_.end()) continue;
          for (const auto& y : it->second)
            if ((x - y).squaredNorm() < d_ * d_) return true;
        }
    return false;
  }
  void add(const Vec<3>& x) { grid_[key(cell(x))].push_back(x); }

 private:
  std::array<long, 3> cell(const Vec<3>& x) const {
    return {static_cast<long>(std::floor(x[0] / d_)), static_cast<long>(std::floor(x[1] / d_)),
            static_cast<long>(std::floor(x[2] / d_))};
  }
  static long long key(const std::array<long, 3>& c) {
    return (static_cast<long long>(c[0] & 0x1fffff) << 42) ^ (static_cast<long long>(c[1] & 0x1fffff) << 21) ^
           static_cast<long long>(c[2] & 0x1fffff);
  }
  Real d_;
  std::unordered_map<long long, std::vector<Vec<3>>> grid_;
};

/// Whether x lies behind a tank's faces (in its layers or beyond: outside its inner box, or under its floor).
bool behind_tanks(const Geometry<3>& g, const Vec<3>& x) {
  bool any = false;
  for (const auto& t : g.walls) {
    if (t.obstacle) continue;
    any = true;
    if (x[0] >= t.lower[0] && x[0] <= t.upper[0] && x[1] >= t.lower[1] && x[1] <= t.upper[1] &&
        x[2] >= t.lower[2])
      return false;
  }
  return any;
}

}  // namespace

ParticleSet<3> build_particles(const Geometry<3>& g, Real l0) {
  ParticleSet<3> p;
  // the fluid keeps 0.75 l0 from a profile's particles, as from a 2D wall's (by wall)
  std::vector<std::pair<std::size_t, NearPoints>> profiles;
  for (std::size_t k = 0; k < g.walls.size(); ++k) {
    const WallBox& w = g.walls[k];
    const int layers = w.wall_layers + w.dummy_layers;
    const auto kind_of = [&](int layer) {
      return layer < w.wall_layers ? ParticleKind::wall : ParticleKind::dummy;
    };
    const auto group = static_cast<std::int32_t>(k);
    if (!w.profile.points.empty()) {
      // a profile: the 2D wall's layers in the x-z plane (coincident points once), at each y of the span;
      // none behind a tank's faces, where the tank's layers are
      std::vector<LayeredPoint> section;
      NearPoints merged(l0 / 2);
      for (const LayeredPoint& q : wall_points(w.profile, l0)) {
        const Vec<3> r(q.x[0], 0, q.x[1]);
        if (merged.near(r)) continue;
        merged.add(r);
        section.push_back(q);
      }
      profiles.emplace_back(k, NearPoints(0.75 * l0));
      for (Real y : face_axis(w.lower[1], w.upper[1], l0))
        for (const LayeredPoint& q : section) {
          const Vec<3> r(q.x[0], y, q.x[1]);
          if (behind_tanks(g, r)) continue;
          p.add(r, kind_of(q.layer), group);
          profiles.back().second.add(r);
        }
    } else if (!w.obstacle) {
      const auto xs = tank_axis(w.lower[0], w.upper[0], layers, false, l0);
      const auto ys = tank_axis(w.lower[1], w.upper[1], layers, false, l0);
      const auto zs = tank_axis(w.lower[2], w.upper[2], layers, true, l0);
      for (const auto& [z, lz] : zs)
        for (const auto& [y, ly] : ys)
          for (const auto& [x, lx] : xs) {
            const int layer = std::max({lx, ly, lz});
            if (layer >= 0) p.add(Vec<3>(x, y, z), kind_of(layer), group);
          }
    } else if (!w.outline.empty()) {
      // a column: ring m at (m + 1/2) l0 inside its sides, down to the last ring that has room; every ring
      // at the levels within the layers of its top (and bottom), the outer rings at every level
      const bool on_floor = rests_on_floor(g, w, l0);
      std::vector<std::vector<Vec<2>>> rings{first_ring(w.outline, l0)};
      for (int m = 1;; ++m) {
        const auto ring = inset(w.outline, (m + 0.5) * l0);
        if (ring.empty()) break;
        rings.push_back(along(ring, l0));
      }
      for (Real z : face_axis(w.lower[2], w.upper[2], l0)) {
        NearPoints level(l0 / 2);  // where two sides meet at a right angle their end particles coincide
        for (std::size_t m = 0; m < rings.size(); ++m) {
          Real d = std::min((static_cast<Real>(m) + 0.5) * l0, w.upper[2] - z);
          if (!on_floor) d = std::min(d, z - w.lower[2]);
          const int layer = static_cast<int>(std::floor(d / l0));
          if (layer >= layers) continue;
          for (const Vec<2>& x : rings[m]) {
            const Vec<3> r(x[0], x[1], z);
            if (level.near(r)) continue;
            level.add(r);
            p.add(r, kind_of(layer), group);
          }
        }
      }
    } else {
      const bool on_floor = rests_on_floor(g, w, l0);
      const auto xs = face_axis(w.lower[0], w.upper[0], l0);
      const auto ys = face_axis(w.lower[1], w.upper[1], l0);
      const auto zs = face_axis(w.lower[2], w.upper[2], l0);
      for (Real z : zs)
        for (Real y : ys)
          for (Real x : xs) {
            // the distance to the nearest face that has layers
            Real d =
                std::min({x - w.lower[0], w.upper[0] - x, y - w.lower[1], w.upper[1] - y, w.upper[2] - z});
            if (!on_floor) d = std::min(d, z - w.lower[2]);
            const int layer = static_cast<int>(std::floor(d / l0));
            if (layer < layers) p.add(Vec<3>(x, y, z), kind_of(layer), group);
          }
    }
  }
  std::vector<InputProblem> problems;
  bool any_tank = false;
  for (const auto& w : g.walls) any_tank = any_tank || !w.obstacle;
  NearPoints placed(l0 / 2);
  const Real clear = l0 / 4;  // closer than 0.75 l0 to the wall particles, which stand l0 / 2 behind a face
  for (std::size_t b = 0; b < g.fluid.size(); ++b) {
    const FluidBox<3>& block = g.fluid[b];
    const std::string key = fmt::format("geometry.fluid[{}]", b);
    Index added = 0;
    std::string outside, overlap;
    for (Real z : lattice_axis(block.lower[2], block.upper[2], l0))
      for (Real y : lattice_axis(block.lower[1], block.upper[1], l0))
        for (Real x : lattice_axis(block.lower[0], block.upper[0], l0)) {
          const Vec<3> r(x, y, z);
          bool in_tank = !any_tank, in_obstacle = false;
          std::string obstacle;  // how it overlaps which wall
          for (const auto& w : g.walls) {
            if (!w.profile.points.empty()) {
              if (r[1] > w.lower[1] - clear && r[1] < w.upper[1] + clear &&
                  on_solid_side(w.profile, Vec<2>(x, z))) {
                in_obstacle = true;
                obstacle = "lies on the solid side of the profile " + w.label +
                           " (if that is the water's side, its solid_side may be reversed)";
              }
            } else if (!w.obstacle) {
              in_tank = in_tank || (r[0] - w.lower[0] >= clear && w.upper[0] - r[0] >= clear &&
                                    r[1] - w.lower[1] >= clear && w.upper[1] - r[1] >= clear &&
                                    r[2] - w.lower[2] >= clear);
            } else if (((r.array() > w.lower.array() - clear) && (r.array() < w.upper.array() + clear))
                           .all() &&
                       (w.outline.empty() || in_outline(w.outline, Vec<2>(x, y), clear))) {
              in_obstacle = true;
              obstacle = "overlaps the obstacle " + w.label + " (within l0 / 4 of its faces)";
            }
          }
          for (const auto& [wall, near] : profiles)
            if (!in_obstacle && near.near(r)) {
              in_obstacle = true;
              obstacle = "is closer than 0.75 l0 to the particles of the profile " + g.walls[wall].label;
            }
          if (!in_tank || in_obstacle) {
            if (!block.clip_to_walls) {
              if (!in_tank && outside.empty())
                outside = fmt::format(
                    "its particle at ({:.4g}, {:.4g}, {:.4g}) m lies outside the tank walls (or "
                    "within l0 / 4 of their faces)",
                    x, y, z);
              if (in_obstacle && overlap.empty())
                overlap = fmt::format("its particle at ({:.4g}, {:.4g}, {:.4g}) m {}", x, y, z, obstacle);
            }
            continue;
          }
          if (placed.near(r)) continue;  // an earlier block's particle is there: overlapping blocks merge
          placed.add(r);
          p.add(r, ParticleKind::fluid, static_cast<std::int32_t>(b));
          ++added;
        }
    if (!outside.empty())
      problems.push_back(
          {key, outside + "; make the block smaller, or set clip_to_walls = true to drop such particles"});
    if (!overlap.empty())
      problems.push_back({key, overlap + "; set clip_to_walls = true to leave the wall's solid side dry"});
    if (outside.empty() && overlap.empty() && added == 0)
      problems.push_back({key, fmt::format("holds no fluid particle at l0 = {:g} m", l0)});
  }
  if (!problems.empty()) throw InputError(problems);
  p.shrink_to_fit();
  return p;
}

}  // namespace mps
