#pragma once
/// How well a set of convex pieces covers a closed mesh, measured on a grid
/// of cubic cells (the comparison tool's volume columns).
#include <vector>

#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Volumes of a decomposition against its mesh, relative to the mesh's own
/// (dimensionless; 0.05 = 5 % of the mesh volume).
struct Coverage {
  double hull_sum = 0.0;  ///< sum of the pieces' hull volumes / mesh volume - 1 (overlaps counted twice)
  double filled = 0.0;    ///< volume inside some piece but outside the mesh / mesh volume (filled-in concavities, bulges)
  double missed = 0.0;    ///< volume inside the mesh but in no piece / mesh volume (gaps between pieces, cut-off parts)
};

/// Coverage of the closed mesh `mesh` by `pieces` (both frame O), on cells of
/// edge = the mesh's longest extent / `cells` (>= 4): the union of the pieces
/// and its intersection with the mesh are counted at cell centres
/// (solid_voxel_centres for the mesh's inside). hull_sum is exact.
Coverage coverage(const TriangleMesh& mesh, const std::vector<ConvexPiece>& pieces, int cells);

}  // namespace graspcell
