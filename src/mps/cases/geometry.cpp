#include "mps/cases/geometry.hpp"

#include <cmath>
#include <unordered_map>

#include <fmt/format.h>

#include "mps/core/error.hpp"
#include "mps/core/rigid_frame.hpp"

namespace mps {

namespace {

constexpr Real pi = 3.14159265358979323846;

/// Points closer than a tolerance are one point: a hash grid of the accepted points.
class PointSet {
 public:
  explicit PointSet(Real tolerance) : tol_(tolerance) {}

  /// Index of an accepted point within the tolerance of x, or -1.
  Index find(const Vec<2>& x) const {
    const long cx = cell(x[0]), cy = cell(x[1]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        auto it = grid_.find(key(cx + dx, cy + dy));
        if (it == grid_.end()) continue;
        for (Index k : it->second)
          if ((points_[k] - x).squaredNorm() < tol_ * tol_) return k;
      }
    return -1;
  }
  /// Accepts x whatever is near it.
  void add(const Vec<2>& x) {
    grid_[key(cell(x[0]), cell(x[1]))].push_back(static_cast<Index>(points_.size()));
    points_.push_back(x);
  }
  /// Accepts x unless a point is already there; returns whether it was accepted.
  bool insert(const Vec<2>& x) {
    if (find(x) >= 0) return false;
    grid_[key(cell(x[0]), cell(x[1]))].push_back(static_cast<Index>(points_.size()));
    points_.push_back(x);
    return true;
  }

 private:
  long cell(Real v) const { return static_cast<long>(std::floor(v / tol_)); }
  static long long key(long a, long b) { return (static_cast<long long>(a) << 32) ^ (b & 0xffffffffLL); }

  Real tol_;
  std::vector<Vec<2>> points_;
  std::unordered_map<long long, std::vector<Index>> grid_;
};

Vec<2> solid_normal(const Vec<2>& tangent, bool solid_on_right) {
  return solid_on_right ? Vec<2>(tangent[1], -tangent[0]) : Vec<2>(-tangent[1], tangent[0]);
}

/// The layers' particles that fill a corner where a wall traced along `ta` turns to `tb`, when the solid side
/// is convex there: the lattice block for a right angle, arcs of each layer's radius otherwise.
void fill_corner(const Vec<2>& corner, const Vec<2>& ta, const Vec<2>& tb, bool solid_on_right, int layers,
                 Real l0, std::vector<LayeredPoint>& out) {
  const Real turn = ta[0] * tb[1] - ta[1] * tb[0];  // > 0: left turn
  const bool convex_solid = solid_on_right ? turn > 1e-12 : turn < -1e-12;
  if (!convex_solid) return;
  const Vec<2> na = solid_normal(ta, solid_on_right), nb = solid_normal(tb, solid_on_right);
  const Real angle = std::acos(std::clamp(na.dot(nb), Real(-1), Real(1)));
  if (std::abs(angle - pi / 2) < 1e-3) {
    // a right angle: the square block of the lattice
    for (int i = 0; i < layers; ++i)
      for (int j = 0; j < layers; ++j)
        out.push_back({corner + (i + 0.5) * l0 * na + (j + 0.5) * l0 * nb, std::max(i, j)});
    return;
  }
  // any other angle: arcs of each layer's radius between the two normals
  for (int m = 0; m < layers; ++m) {
    const Real radius = (m + 0.5) * l0;
    const int count = static_cast<int>(std::lround(radius * angle / l0));
    for (int k = 0; k < count; ++k) {
      const Real phi = angle * (k + 0.5) / count;
      // rotate na towards nb by phi
      const Real sign = (na[0] * nb[1] - na[1] * nb[0]) >= 0 ? 1 : -1;
      const Vec<2> dir(std::cos(phi) * na[0] - sign * std::sin(phi) * na[1],
                       sign * std::sin(phi) * na[0] + std::cos(phi) * na[1]);
      out.push_back({corner + radius * dir, m});
    }
  }
}

}  // namespace

std::vector<LayeredPoint> wall_points(const WallPolyline& w, Real l0) {
  std::vector<LayeredPoint> out;
  const int layers = w.wall_layers + w.dummy_layers;
  const std::size_t n_points = w.points.size();
  const std::size_t n_segments = w.closed ? n_points : n_points - 1;
  auto segment = [&](std::size_t s) { return std::pair{w.points[s], w.points[(s + 1) % n_points]}; };
  for (std::size_t s = 0; s < n_segments; ++s) {
    const auto [a, b] = segment(s);
    const Real length = (b - a).norm();
    const Vec<2> t = (b - a) / length;
    const Vec<2> n = solid_normal(t, w.solid_on_right);
    const int count = std::max(1, static_cast<int>(std::lround(length / l0)));
    const Real h = length / count;
    for (int m = 0; m < layers; ++m)
      for (int k = 0; k < count; ++k) out.push_back({a + (k + 0.5) * h * t + (m + 0.5) * l0 * n, m});
  }
  // corners: vertex v joins segment `in` and segment `out`
  for (std::size_t v = 0; v < n_points; ++v) {
    if (!w.closed && (v == 0 || v == n_points - 1)) continue;
    const std::size_t in = (v + n_segments - 1) % n_segments, outs = v % n_segments;
    const auto [a0, a1] = segment(in);
    const auto [b0, b1] = segment(outs);
    fill_corner(w.points[v], (a1 - a0).normalized(), (b1 - b0).normalized(), w.solid_on_right, layers, l0,
                out);
  }
  return out;
}

bool on_solid_side(const WallPolyline& w, const Vec<2>& x) {
  const std::size_t n_points = w.points.size();
  const std::size_t n_segments = w.closed ? n_points : n_points - 1;
  Real best = std::numeric_limits<Real>::max();
  bool solid = false;
  for (std::size_t s = 0; s < n_segments; ++s) {
    const Vec<2> a = w.points[s], b = w.points[(s + 1) % n_points];
    const Vec<2> t = b - a;
    const Real u = std::clamp((x - a).dot(t) / t.squaredNorm(), Real(0), Real(1));
    const Real d = (a + u * t - x).squaredNorm();
    if (d < best) {
      best = d;
      const Real cross = t[0] * (x - a)[1] - t[1] * (x - a)[0];  // > 0: x on the left
      solid = w.solid_on_right ? cross < 0 : cross > 0;
    }
  }
  return solid;
}

namespace {

/// True when x lies inside the closed polygon (even-odd rule).
bool inside_polygon(const std::vector<Vec<2>>& poly, const Vec<2>& x) {
  bool inside = false;
  for (std::size_t k = 0, j = poly.size() - 1; k < poly.size(); j = k++) {
    const Vec<2>& a = poly[k];
    const Vec<2>& b = poly[j];
    if ((a[1] > x[1]) != (b[1] > x[1]) && x[0] < (b[0] - a[0]) * (x[1] - a[1]) / (b[1] - a[1]) + a[0])
      inside = !inside;
  }
  return inside;
}

/// The particles of a body: the lattice of its unturned outline's bounding box, the centres inside, turned.
std::vector<Vec<2>> body_points(const BodyShape& body, Real l0) {
  Vec<2> low = Vec<2>::Constant(std::numeric_limits<Real>::max()), high = -low;
  for (const auto& x : body.outline) low = low.cwiseMin(x), high = high.cwiseMax(x);
  const int nx = static_cast<int>(std::floor((high[0] - low[0]) / l0 + 1e-6));
  const int ny = static_cast<int>(std::floor((high[1] - low[1]) / l0 + 1e-6));
  // the lattice centred in the box, so that a rectangle whose sides are not multiples of l0 stays centred
  const Vec<2> start = 0.5 * (low + high) - 0.5 * l0 * Vec<2>(nx - 1, ny - 1);
  std::vector<Vec<2>> out;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Vec<2> x = start + l0 * Vec<2>(i, j);
      if (inside_polygon(body.outline, x)) out.push_back(placed(body, x));
    }
  return out;
}

/// How messages name wall k.
std::string wall_label(const Geometry<2>& g, std::size_t k) {
  return g.walls[k].label.empty() ? fmt::format("wall {}", k) : g.walls[k].label;
}

/// Where a fluid block is refused: the walls that have its centre on their solid side, as the likely
/// mistake (a polyline traced the other way round, or its solid_side the wrong one); "" when none has.
std::string reversed_side_hint(const Geometry<2>& g, const FluidRectangle& block) {
  const Vec<2> centre = 0.5 * (block.lower + block.upper);
  std::string walls;
  for (std::size_t k = 0; k < g.walls.size(); ++k)
    if (g.walls[k].sided && g.walls[k].points.size() >= 2 && on_solid_side(g.walls[k], centre))
      walls += (walls.empty() ? "" : ", ") + wall_label(g, k);
  if (walls.empty()) return "";
  return fmt::format(
      "; the block's centre ({:.6g}, {:.6g}) m lies on the solid side of {}: its solid_side may be reversed "
      "(\"right\" or \"left\" looking from one point to the next)",
      centre[0], centre[1], walls);
}

}  // namespace

Vec<2> placed(const BodyShape& body, const Vec<2>& x) {
  return body.centre + Orientation<2>{body.angle}.apply(Vec<2>(x - body.centre));
}

std::vector<Vec<2>> placed_outline(const BodyShape& body) {
  std::vector<Vec<2>> out;
  for (const auto& x : body.outline) out.push_back(placed(body, x));
  return out;
}

WallPolyline box_wall(const Vec<2>& lower, const Vec<2>& upper, bool open_top, int wall_layers,
                      int dummy_layers) {
  WallPolyline w;
  w.wall_layers = wall_layers;
  w.dummy_layers = dummy_layers;
  w.solid_on_right = true;
  // down the left side, along the floor, up the right side (and back along the top when closed): the solid
  // is on the right, outside the box
  w.points = {{lower[0], upper[1]}, {lower[0], lower[1]}, {upper[0], lower[1]}, {upper[0], upper[1]}};
  w.closed = !open_top;
  return w;
}

ParticleSet<2> build_particles(const Geometry<2>& geometry, Real l0) {
  ParticleSet<2> p;
  std::vector<InputProblem> problems;
  PointSet taken(0.5 * l0);
  PointSet wall_neighbourhood(0.75 * l0);
  Vec<2> wall_lower = Vec<2>::Constant(std::numeric_limits<Real>::max());
  Vec<2> wall_upper = Vec<2>::Constant(std::numeric_limits<Real>::lowest());
  for (std::size_t k = 0; k < geometry.walls.size(); ++k) {
    std::vector<LayeredPoint> points = wall_points(geometry.walls[k], l0);
    // where an open wall ends at the start of a later one (a floor and a wall built apart, so that each has
    // its name and sensors), their corner is filled as a polyline's would be; it belongs to the earlier wall
    const WallPolyline& a = geometry.walls[k];
    for (std::size_t j = k + 1; j < geometry.walls.size() && !a.closed && !a.moving; ++j) {
      const WallPolyline& b = geometry.walls[j];
      if (b.closed || b.moving || b.solid_on_right != a.solid_on_right) continue;
      const auto joint = [&](const WallPolyline& first, const WallPolyline& second) {
        if ((first.points.back() - second.points.front()).norm() > 1e-9 * std::max<Real>(1, l0)) return;
        const auto n = first.points.size();
        fill_corner(first.points.back(), (first.points[n - 1] - first.points[n - 2]).normalized(),
                    (second.points[1] - second.points[0]).normalized(), a.solid_on_right,
                    a.wall_layers + a.dummy_layers, l0, points);
      };
      joint(a, b);
      joint(b, a);
    }
    for (const auto& point : points) {
      if (!taken.insert(point.x)) continue;
      const auto kind =
          point.layer < geometry.walls[k].wall_layers ? ParticleKind::wall : ParticleKind::dummy;
      p.add(point.x, kind, static_cast<std::int32_t>(k));
      wall_neighbourhood.add(point.x);
      wall_lower = wall_lower.cwiseMin(point.x);
      wall_upper = wall_upper.cwiseMax(point.x);
    }
  }
  const Index n_wall = p.size();
  // the bodies: kept clear of the walls and of each other by 0.75 l0, like fluid clipped to walls
  PointSet body_neighbourhood(0.75 * l0);
  std::vector<std::vector<Vec<2>>> outlines;
  for (std::size_t k = 0; k < geometry.bodies.size(); ++k) {
    const std::string key = fmt::format("body[{}]", k);
    const std::vector<Vec<2>> points = body_points(geometry.bodies[k], l0);
    outlines.push_back(placed_outline(geometry.bodies[k]));
    if (points.empty()) {
      problems.push_back({key, fmt::format("holds no particle at spacing {} m", l0)});
      continue;
    }
    std::string why;
    for (const auto& x : points) {
      if (n_wall > 0 && ((x.array() < wall_lower.array()).any() || (x.array() > wall_upper.array()).any()))
        why = fmt::format("lies outside the walls (particle at ({:.6g}, {:.6g}) m)", x[0], x[1]);
      else if (const Index hit = wall_neighbourhood.find(x); hit >= 0)
        why = fmt::format("is closer than 0.75 l0 to wall {} (particle at ({:.6g}, {:.6g}) m)",
                          wall_label(geometry, static_cast<std::size_t>(p.group[hit])), x[0], x[1]);
      else if (body_neighbourhood.find(x) >= 0)
        why = fmt::format("overlaps or touches another body (particle at ({:.6g}, {:.6g}) m)", x[0], x[1]);
      if (!why.empty()) break;
    }
    if (!why.empty()) {
      problems.push_back({key, why});
      continue;
    }
    for (const auto& x : points) {
      p.add(x, ParticleKind::rigid, static_cast<std::int32_t>(k));
      taken.add(x);
      body_neighbourhood.add(x);
    }
  }
  for (std::size_t k = 0; k < geometry.fluid.size(); ++k) {
    const auto& block = geometry.fluid[k];
    const std::string key = fmt::format("geometry.fluid[{}]", k);
    const Vec<2> size = block.upper - block.lower;
    const int nx = static_cast<int>(std::floor(size[0] / l0 + 1e-6));
    const int ny = static_cast<int>(std::floor(size[1] / l0 + 1e-6));
    if (nx < 1 || ny < 1) {
      problems.push_back(
          {key, fmt::format("holds no particle at spacing {} m (size {} x {} m)", l0, size[0], size[1])});
      continue;
    }
    if (n_wall > 0 && ((block.lower.array() < wall_lower.array()).any() ||
                       (block.upper.array() > wall_upper.array()).any())) {
      problems.push_back(
          {key,
           fmt::format("lies outside the walls (the walls span ({:.6g}, {:.6g}) to ({:.6g}, {:.6g}) m){}",
                       wall_lower[0], wall_lower[1], wall_upper[0], wall_upper[1],
                       reversed_side_hint(geometry, block))});
      continue;
    }
    bool reported = false;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec<2> x = block.lower + Vec<2>((i + 0.5) * l0, (j + 0.5) * l0);
        if (!outlines.empty() && (body_neighbourhood.find(x) >= 0 ||
                                  std::any_of(outlines.begin(), outlines.end(),
                                              [&](const auto& o) { return inside_polygon(o, x); })))
          continue;
        if (block.clip_to_walls && (wall_neighbourhood.find(x) >= 0 ||
                                    std::any_of(geometry.walls.begin(), geometry.walls.end(),
                                                [&](const WallPolyline& w) { return on_solid_side(w, x); })))
          continue;
        if (n_wall > 0 && !reported) {
          const bool outside =
              (x.array() < wall_lower.array()).any() || (x.array() > wall_upper.array()).any();
          const Index hit = taken.find(x);
          if (outside || (hit >= 0 && hit < n_wall)) {
            problems.push_back(
                {key,
                 (outside ? fmt::format("lies outside the walls (particle at ({:.6g}, {:.6g}) m)", x[0], x[1])
                          : fmt::format("overlaps wall {} (particle at ({:.6g}, {:.6g}) m)",
                                        wall_label(geometry, static_cast<std::size_t>(p.group[hit])), x[0],
                                        x[1])) +
                     reversed_side_hint(geometry, block)});
            reported = true;
          }
        }
        if (reported) continue;
        if (taken.insert(x)) p.add(x, ParticleKind::fluid, static_cast<std::int32_t>(k));
      }
  }
  if (!problems.empty()) throw InputError(problems);
  p.shrink_to_fit();
  return p;
}

}  // namespace mps
