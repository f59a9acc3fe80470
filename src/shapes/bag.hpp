#pragma once
/// Plastic-bag geometry: the wrinkled, loosely fitting shell around an item
/// (BagSpec::shell, what the camera sees) and its convex pieces for physics
/// (BagSpec::pieces). Built once at load time from the item's shape, in the
/// item's frame O. Model and parameters: docs/formats.md ("bag").
#include <cstddef>
#include <vector>

#include "scene/scene.hpp"

namespace graspcell {

/// Points on the surface of a shape in its frame O (m) whose convex hull is
/// the shape's hull: box corners, `cylinder_segments` samples on each rim of a
/// cylinder, mesh vertices, or (compound) every piece's points.
std::vector<Eigen::Vector3d> shape_surface_points(const ShapeSpec& shape, int cylinder_segments = 32);

/// A convex polytope: its vertices and its face planes n·x <= d (n unit,
/// outward; each plane stored as (n, d)).
struct PlaneHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector4d> planes;
};

/// Convex hull of points (Bullet's btConvexHullComputer). Throws
/// std::invalid_argument when the points span no volume (fewer than 4, or
/// coplanar).
PlaneHull plane_hull(const std::vector<Eigen::Vector3d>& points);

/// Signed distance of p to the hull's boundary measured along face normals:
/// max_i (n_i·p - d_i); <= 0 inside (its magnitude is then the distance to
/// the nearest face plane, the true distance to the boundary).
double hull_plane_distance(const PlaneHull& hull, const Eigen::Vector3d& p);

/// Fixed shape constants of the bag model (m unless noted), documented in
/// docs/formats.md. Everything user-tunable is in BagSpec.
struct BagGeometry {
  static constexpr double fold_size = 0.015;      ///< feature size of the fold noise
  static constexpr double fold_rounding = 0.35;   ///< softness of the fold ridges (fraction of the noise range)
  static constexpr double target_edge = 0.0025;   ///< shell triangle edge length aimed at
  static constexpr std::size_t max_item_vertices = 96; ///< item hulls with more vertices are bounded by a 48-direction polytope
  static constexpr double neck_height = 0.012;    ///< tied neck tuft's height above the bag's top
  static constexpr double neck_radius = 0.008;    ///< tuft's base radius (horizontal)
  static constexpr int neck_pleats = 7;           ///< gathered pleats around the neck
  static constexpr double pleat_reach = 2.0;      ///< pleats reach this many neck radii from the neck's axis
  static constexpr double pleat_depth = 0.25;     ///< pleat amplitude, fraction of the bag's wrinkle
  static constexpr double flap_length_min = 0.012;  ///< how far a flap sticks out beyond the shell
  static constexpr double flap_length_max = 0.025;
  static constexpr double flap_thickness = 0.0015;  ///< a flap's thickness (a flattened double film)
};

/// Builds `bag.shell` (closed triangle mesh, CCW from outside) and
/// `bag.pieces` (convex pieces: the inflated hull first, then one thin slab per
/// flap) around `item`, from bag.clearance, bag.wrinkle and bag.seed.
/// Deterministic in those. Throws std::invalid_argument if the item's points
/// span no volume.
void build_bag(const ShapeSpec& item, BagSpec& bag);

}  // namespace graspcell
