#pragma once
/// Geometry primitives of a case and the particles they make. 2D: fluid rectangles and walls as polylines (a
/// box is a polyline), each wall with its layers of wall and dummy particles. 3D: fluid boxes, rectangular
/// tanks open at the top and solid box obstacles, each with its layers; the vertical axis is the last (y in
/// 2D, z in 3D).
#include <string>
#include <vector>

#include "mps/core/particle_set.hpp"

namespace mps {

/// A rectangle (box) filled with fluid particles at lower + (i + 1/2) l0 (every centre inside it).
template <int Dim>
struct FluidBox {
  Vec<Dim> lower = Vec<Dim>::Zero(), upper = Vec<Dim>::Zero();  ///< [m]
  /// Drop the particles on the solid side of a wall or closer than 0.75 l0 to a wall particle (water over a
  /// beach), instead of refusing the block.
  bool clip_to_walls = false;
};
using FluidRectangle = FluidBox<2>;

/// A wall traced along its fluid-side surface. Layer m (m = 0, 1, ...) lies at (m + 1/2) l0 from that surface
/// on the solid side; the first `wall_layers` layers are wall particles, the next `dummy_layers` dummies.
struct WallPolyline {
  std::vector<Vec<2>> points;  ///< vertices [m], at least two
  bool closed = false;         ///< last vertex joins the first
  bool solid_on_right = true;  ///< solid side, looking along the polyline from one vertex to the next
  int wall_layers = 1;
  int dummy_layers = 2;
  bool moving = false;  ///< a wave maker: its ends are not joined to the walls they touch
  std::string label;    ///< how messages name it ("'tank' (geometry.wall[0])"); "wall k" when empty
  bool sided = false;   ///< its solid side was chosen by the case (a polyline's solid_side), not implied
};

/// A rigid body: a closed polygon filled with rigid particles on the lattice of its unturned outline (at
/// lower + (i + 1/2) l0 of its bounding box, every centre inside), then turned by `angle` about `centre`.
struct BodyShape {
  std::vector<Vec<2>> outline;     ///< vertices before the turn, counter-clockwise [m]
  Vec<2> centre = Vec<2>::Zero();  ///< the point it turns about (its centre of mass) [m]
  Real angle = 0;                  ///< counter-clockwise [rad]
};

/// A 3D box-shaped wall, with its layers of wall and dummy particles at (m + 1/2) l0 behind its faces; along
/// a face its particles are spaced by the face's length over the nearest whole number of l0 (as a 2D wall's
/// segment), so that no gap wider than l0 opens where the length is not a multiple of l0.
/// A tank: its faces are the inner faces of the box lower..upper (the floor and four sides, open at the
/// top), its layers outside. An obstacle: a solid box standing in the fluid, its faces the box's outer
/// faces and its layers inside; the face it stands on (within l0 / 2 of a tank's floor) has none.
/// A column: a solid vertical prism standing in the fluid, a convex polygon of the x-y plane from z =
/// lower[2] to upper[2] (lower and upper then bound it), its layers inside on rings (m + 1/2) l0 behind its
/// sides, each ring's particles spaced evenly along it (the ring's perimeter over the nearest whole number of
/// l0), so that a cylinder (a polygon of many sides) has the same spacing all round; its top has layers, and
/// its bottom too unless it stands on the floor.
/// A profile: a 2D wall polyline in the x-z plane (its points [x, z]), its layers as a 2D wall's, extruded
/// along y from lower[1] to upper[1] (lower and upper then bound it), its particles along y spaced as a box's
/// face (the span over the nearest whole number of l0): a beach or a sloping floor across a flume, a
/// horizontal cylinder when closed.
struct WallBox {
  Vec<3> lower = Vec<3>::Zero(), upper = Vec<3>::Zero();  ///< [m]
  bool obstacle = false;                                  ///< solid inside (else a tank, solid outside)
  std::vector<Vec<2>> outline;  ///< a column's cross-section, convex, counter-clockwise [m]; empty: a box
  WallPolyline profile;         ///< a profile's polyline in the x-z plane [m]; no points: not a profile
  int wall_layers = 1;
  int dummy_layers = 2;
  std::string label;  ///< how messages name it
};

template <int Dim>
struct Geometry;

template <>
struct Geometry<2> {
  std::vector<FluidRectangle> fluid;
  std::vector<WallPolyline> walls;
  std::vector<BodyShape> bodies;
};

/// A 3D case's geometry: fluid boxes and box walls (tanks and obstacles), the walls in the order of the
/// case (a wall's index is its particles' group).
template <>
struct Geometry<3> {
  std::vector<FluidBox<3>> fluid;
  std::vector<WallBox> walls;
};

/// A point of a body's unturned outline where it is: turned by the body's angle about its centre.
Vec<2> placed(const BodyShape& body, const Vec<2>& x);
/// The outline of a body where its particles are.
std::vector<Vec<2>> placed_outline(const BodyShape& body);

/// A wall particle of a 2D polyline's layers: where it is and its layer (0: the first, l0 / 2 behind the
/// surface).
struct LayeredPoint {
  Vec<2> x;
  int layer;
};

/// The particles of one wall polyline's layers: each segment's, its length over the nearest whole number of
/// l0 apart, plus the corners' fill where the solid side is convex (coincident points not merged).
std::vector<LayeredPoint> wall_points(const WallPolyline& wall, Real l0);

/// Whether x lies on the solid side of the polyline, judged from the segment nearest to it.
bool on_solid_side(const WallPolyline& wall, const Vec<2>& x);

/// The polyline of a box whose inner faces are at lower and upper (open at the top when `open_top`).
WallPolyline box_wall(const Vec<2>& lower, const Vec<2>& upper, bool open_top, int wall_layers,
                      int dummy_layers);

/// The particles of the geometry at spacing l0 [m]: walls first (group = wall index), then bodies (kind
/// rigid, group = body index), then fluid (group = block index); fluid is left out inside a body and closer
/// than 0.75 l0 to one of its particles. Coincident wall particles of different walls or corners are merged
/// (into the earlier wall); where an open wall ends where a later one starts (or the reverse), their corner
/// is filled as a polyline's; overlapping fluid blocks are merged. Throws InputError (keys
/// "geometry.fluid[k]" / "geometry.wall[k]") for fluid that overlaps a wall, lies outside the walls, or
/// blocks that hold no particle, and ("body[k]") for a body that holds no particle, lies outside the walls or
/// comes closer than 0.75 l0 to a wall or another body.
ParticleSet<2> build_particles(const Geometry<2>& geometry, Real l0);

/// The particles of a 3D geometry at spacing l0 [m]: walls first (group = wall index), then fluid (group =
/// block index). A tank's layer of a point outside its inner box is the largest of its per-axis layers
/// (the corners filled), an obstacle's the smallest over its faces. A profile's particles behind a tank's
/// faces (where the tank's own layers are: a beach's foot under the floor) are left out. Throws InputError
/// ("geometry.fluid[k]") for fluid outside the tanks or within 0.25 l0 of an obstacle (closer than 0.75 l0 to
/// its wall particles), on a profile's solid side or closer than 0.75 l0 to its particles, unless the block
/// clips to the walls, and for blocks that hold no particle.
ParticleSet<3> build_particles(const Geometry<3>& geometry, Real l0);

}  // namespace mps
