#pragma once
/// Procedural objects as convex compounds (docs/formats.md, "Generated
/// shapes"). Each returns a ShapeSpec in frame O: z_O up, the shape's
/// bounding box centred at O, resting on its flat bottom face (z = -height/2).
/// Compound kinds carry non-overlapping convex `pieces` (so masses add) and a
/// closed, outward render `mesh` (the pieces' hulls as separate shells).
/// All lengths in m. Throw std::invalid_argument on out-of-range parameters.
#include <cstdint>

#include "scene/scene.hpp"

namespace graspcell {

/// Solid (wall 0) or hollow cylinder whose top rim is broken off (the
/// paper's Figure 4): a base ring or disc plus `wedges` angular sectors whose
/// two top corners have random heights in [height (1 - break_depth), height].
struct ShatteredCylinderParams {
  double radius = 0.03;
  double height = 0.08;
  double wall = 0.0;          ///< wall thickness, 0 for a solid cylinder, else in (0, radius)
  int wedges = 10;            ///< [3, 64]
  double break_depth = 0.4;   ///< share of the height the break reaches down, [0, 0.9]
  std::uint64_t seed = 0;
};
ShapeSpec make_shattered_cylinder(const ShatteredCylinderParams& p);

/// An irregular convex lump: the hull of `points` directions (Fibonacci
/// sphere) on the ellipsoid of full extents `size`, each radius scaled by a
/// random factor in [1 - roughness, 1 + roughness]; cut flat at the bottom
/// (z = -size.z / 2) so it rests on a face.
struct BlobParams {
  Eigen::Vector3d size{0.05, 0.04, 0.04};
  double roughness = 0.15;   ///< [0, 0.5]
  int points = 64;           ///< [8, 2000]
  std::uint64_t seed = 0;
};
ShapeSpec make_blob(const BlobParams& p);

/// Two boxes: a base plate of `size.x` × `size.y` × `thickness` and an
/// upright plate of `thickness` × `size.y` × (`size.z` - `thickness`) on its
/// -x end. Bounding box `size` centred at O.
struct LBracketParams {
  Eigen::Vector3d size{0.08, 0.04, 0.06};
  double thickness = 0.01;   ///< (0, min(size.x, size.z))
};
ShapeSpec make_l_bracket(const LBracketParams& p);

/// A hollow annulus (pipe) standing on its end: `segments` wedge-shaped
/// convex pieces between `radius - wall` and `radius`, the polygon's corners
/// on both circles.
struct TubeParams {
  double radius = 0.03;
  double height = 0.08;
  double wall = 0.005;       ///< (0, radius)
  int segments = 16;         ///< [3, 256]
};
ShapeSpec make_tube(const TubeParams& p);

/// A bottle: body prism (`radius`), shoulder frustum and neck prism, each one
/// convex piece, `segments`-gons inscribed in the circles.
struct BottleParams {
  double radius = 0.03;
  double height = 0.14;          ///< total
  double neck_radius = 0.012;    ///< (0, radius]
  double neck_height = 0.03;     ///< neck + shoulder < height
  double shoulder_height = 0.03;
  int segments = 24;             ///< [3, 256]
};
ShapeSpec make_bottle(const BottleParams& p);

/// Fills a Compound shape's `mesh` from its `pieces` (pieces_mesh).
void finish_compound(ShapeSpec& shape);

}  // namespace graspcell
