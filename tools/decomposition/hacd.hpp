#pragma once
/// Bullet Extras' HACD (Khaled Mamou's hierarchical approximate convex
/// decomposition, Debian libbullet-extras-dev) behind graspcell's piece type:
/// the comparison tool's second decomposition (docs/physics.md, "Convex
/// decomposition: graspcell's own against HACD"). Built only where HACD is
/// installed; the product does not use it.
#include <cstddef>
#include <vector>

#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// HACD's settings. HACD scales the mesh so that its bounding-box diagonal is
/// 2000 units; `concavity` is in those units (100 = 5 % of the diagonal).
struct HacdParams {
  double concavity = 100.0;           ///< largest concavity a cluster may reach, diagonal / 2000 units, > 0
  std::size_t min_clusters = 1;       ///< stop merging at this many clusters, >= 1
  double compacity_weight = 0.1;      ///< HACD's alpha: weight of perimeter^2 / (4 pi area) in a merge's cost
  double volume_weight = 0.0;         ///< HACD's beta: weight of the hull volume in a merge's cost
  std::size_t max_hull_vertices = 64; ///< vertices per output hull at most (graspcell's and V-HACD's budget)
  double connect_distance = 30.0;     ///< join disconnected parts closer than this (same units as concavity)
  bool add_face_points = false;       ///< also measure concavity at triangle centres
  bool add_extra_points = false;      ///< also measure it at the surface opposite each triangle (a ray cast, O(n^2))
  bool add_neighbour_points = false;  ///< also measure it at neighbouring clusters' points inside the hull
};

/// HACD's decomposition of `mesh` (frame O, m; a welded triangle mesh, as
/// load_mesh gives): one piece (make_piece) per cluster hull, hulls that span
/// no volume skipped. Deterministic. HACD's hulls may overlap. Empty if HACD
/// fails. Not thread-safe: HACD keeps process-wide state (a cancel flag).
std::vector<ConvexPiece> hacd_decompose(const TriangleMesh& mesh, const HacdParams& params);

}  // namespace graspcell
