#pragma once
/// A wall as the run sees it: its name, its fluid-side surface at rest (in 2D the polyline its layers were
/// built behind, in 3D its flat faces), the side of the solid and its prescribed motion. The checks of a run
/// ask which particles crossed into a wall and how far a point is from it; the moving walls and the wall
/// sensors ask where its particles are.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "mps/boundary/wall_motion.hpp"
#include "mps/core/rigid_frame.hpp"

namespace mps {

/// A flat face of a 3D wall's surface: the rectangle origin + u edge_u + v edge_v (u, v in [0, 1], the two
/// edges at right angles), with its unit normal into the fluid.
struct WallFace {
  Vec<3> origin = Vec<3>::Zero(), edge_u = Vec<3>::Zero(), edge_v = Vec<3>::Zero();  ///< [m]
  Vec<3> normal = Vec<3>::Zero();

  /// The point of the face nearest to x.
  Vec<3> nearest(const Vec<3>& x) const {
    const Real u = std::clamp((x - origin).dot(edge_u) / edge_u.squaredNorm(), Real(0), Real(1));
    const Real v = std::clamp((x - origin).dot(edge_v) / edge_v.squaredNorm(), Real(0), Real(1));
    return origin + u * edge_u + v * edge_v;
  }
};

/// A wall: its name, its surface at rest, the side of the solid and, for a wave maker, its motion. Its
/// particles are the wall and dummy particles whose group is its index among the case's walls.
template <int Dim>
struct Wall {
  std::string name;                       ///< its name in the case ("" when it has none)
  std::string key;                        ///< where the case defines it, e.g. "geometry.wall[0]"
  std::vector<Vec<Dim>> points;           ///< vertices of the surface at rest [m] (2D: a polyline)
  std::vector<WallFace> faces;            ///< 3D: the surface at rest, face by face
  bool closed = false;                    ///< the last vertex joins the first
  bool solid_on_right = true;             ///< side of the solid, looking from one vertex to the next
  std::optional<WallMotion<Dim>> motion;  ///< none: the wall is fixed

  /// (0 for fewer than two points: a wall the case reader has refused)
  std::size_t n_segments() const {
    if (points.size() < 2) return 0;
    return closed ? points.size() : points.size() - 1;
  }
  /// How messages name it: "'tank' (geometry.wall[0])", or the key alone.
  std::string label() const { return name.empty() ? key : "'" + name + "' (" + key + ")"; }
  /// The point of the wall's rest frame that is at x at time t (x itself for a fixed wall).
  Vec<Dim> at_rest(const Vec<Dim>& x, Real t) const { return motion ? motion->rest_of(x, t) : x; }
};

/// How the path of a particle during one step met a wall surface.
enum class SurfaceCrossing {
  none,
  into_solid,    ///< from the fluid side of a segment to its solid side
  out_of_solid,  ///< back from the solid side to the fluid side
};

/// Whether the straight path from `from` to `to` crosses the surface at rest (a segment in 2D, a face in
/// 3D), and in which direction (the first crossing along the path); for a moving wall, pass the path in the
/// wall's rest frame (`at_rest`).
template <int Dim>
SurfaceCrossing crossing(const Wall<Dim>& wall, const Vec<Dim>& from, const Vec<Dim>& to) {
  const Vec<Dim> d = to - from;
  Real first = std::numeric_limits<Real>::infinity();
  SurfaceCrossing found = SurfaceCrossing::none;
  if constexpr (Dim == 3) {
    for (const WallFace& f : wall.faces) {
      const Real denominator = d.dot(f.normal);
      if (denominator == 0) continue;  // parallel
      const Real t = (f.origin - from).dot(f.normal) / denominator;
      if (!(t > 0 && t <= 1) || !(t < first)) continue;
      const Vec<3> x = from + t * d - f.origin;
      const Real u = x.dot(f.edge_u) / f.edge_u.squaredNorm(), v = x.dot(f.edge_v) / f.edge_v.squaredNorm();
      if (!(u >= 0 && u <= 1 && v >= 0 && v <= 1)) continue;
      first = t;
      // from the fluid side (normal side) into the solid, or back
      found = denominator < 0 ? SurfaceCrossing::into_solid : SurfaceCrossing::out_of_solid;
    }
  } else {
    const std::size_t n = wall.points.size();
    for (std::size_t s = 0; s < wall.n_segments(); ++s) {
      const Vec<2> a = wall.points[s], b = wall.points[(s + 1) % n];
      // boxes first: almost every path is far from almost every segment
      if (std::max(from[0], to[0]) < std::min(a[0], b[0]) ||
          std::min(from[0], to[0]) > std::max(a[0], b[0]) ||
          std::max(from[1], to[1]) < std::min(a[1], b[1]) || std::min(from[1], to[1]) > std::max(a[1], b[1]))
        continue;
      const Vec<2> e = b - a;
      // path from + t d meets segment a + u e: solve with 2D cross products
      const Real denominator = cross<2>(d, e);
      if (denominator == 0) continue;  // parallel
      const Vec<2> w = a - from;
      const Real t = cross<2>(w, e) / denominator;
      const Real u = cross<2>(w, d) / denominator;
      if (!(t > 0 && t <= 1 && u >= 0 && u <= 1) || !(t < first)) continue;
      // the side `from` lies on: the solid is on the right of e when solid_on_right (cross(e, x - a) < 0); a
      // path that ends on the surface has crossed it (t = 1), one that starts there has not (t = 0)
      const Real side = cross<2>(e, from - a);
      const bool from_fluid = wall.solid_on_right ? side > 0 : side < 0;
      first = t;
      found = from_fluid ? SurfaceCrossing::into_solid : SurfaceCrossing::out_of_solid;
    }
  }
  return found;
}

/// Distance from x to the surface at rest [m]; for a moving wall, pass x in its rest frame.
template <int Dim>
Real distance_to(const Wall<Dim>& wall, const Vec<Dim>& x) {
  Real best = std::numeric_limits<Real>::infinity();
  if constexpr (Dim == 3) {
    for (const WallFace& f : wall.faces) best = std::min(best, (f.nearest(x) - x).norm());
  } else {
    const std::size_t n = wall.points.size();
    for (std::size_t s = 0; s < wall.n_segments(); ++s) {
      const Vec<2> a = wall.points[s], e = wall.points[(s + 1) % n] - a;
      const Real u = std::clamp((x - a).dot(e) / e.squaredNorm(), Real(0), Real(1));
      best = std::min(best, (a + u * e - x).norm());
    }
  }
  return best;
}

/// Lower and upper corners of the box around a surface.
template <int Dim>
std::pair<Vec<Dim>, Vec<Dim>> bounding_box(const Wall<Dim>& wall) {
  Vec<Dim> low = Vec<Dim>::Constant(std::numeric_limits<Real>::infinity()), high = -low;
  for (const auto& p : wall.points) low = low.cwiseMin(p), high = high.cwiseMax(p);
  if constexpr (Dim == 3)
    for (const WallFace& f : wall.faces)
      for (const Vec<3>& p : {f.origin, Vec<3>(f.origin + f.edge_u + f.edge_v)})
        low = low.cwiseMin(p), high = high.cwiseMax(p);
  return {low, high};
}

}  // namespace mps
