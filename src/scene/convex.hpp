#pragma once
/// Convex hulls and convex decompositions of shapes in a body's frame O
/// (all lengths in m). Pieces feed Bullet's compound shapes (physics) and
/// the volumes of compound and mesh objects.
#include <vector>

#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// The convex hull of `points` as a closed triangle mesh, triangles CCW seen
/// from outside (positive mesh_volume). Its vertices are input points,
/// bit-exact (Bullet's btConvexHullComputer picks them). Throws
/// std::invalid_argument if the points span no volume (fewer than 4 or all
/// coplanar within 1e-12 of their extent cubed).
TriangleMesh convex_hull(const std::vector<Eigen::Vector3d>& points);

/// A convex piece whose points are the extreme points of `points` (points
/// inside the hull are dropped). Throws as convex_hull.
ConvexPiece make_piece(const std::vector<Eigen::Vector3d>& points);

/// The pieces' hulls as one mesh of separate closed shells (their union if
/// the pieces do not overlap); mesh_volume of it is the pieces' total volume.
TriangleMesh pieces_mesh(const std::vector<ConvexPiece>& pieces);

/// One convex piece per connected component of `mesh` (triangles sharing a
/// vertex), e.g. the hulls of a V-HACD `collision_vhacd.obj`. Components
/// spanning no volume are skipped; empty if none is left.
std::vector<ConvexPiece> pieces_from_components(const TriangleMesh& mesh);

/// Parameters of decompose_mesh (docs/physics.md, "Convex decomposition").
struct DecompositionParams {
  int max_pieces = 16;          ///< at most this many pieces, >= 1
  double max_excess = 0.03;     ///< stop when every piece's hull exceeds its solid by <= this × the mesh volume
  int voxels = 48;              ///< voxel cells along the mesh's longest extent (solid volume estimate)
  int cut_positions = 5;        ///< candidate cut planes per axis, evenly spread over the middle half
};

/// Approximate convex decomposition of a closed, outward mesh: greedy
/// recursive cuts along a part's principal axes, each cut chosen to minimise
/// the two halves' hull volumes, always splitting the part whose hull
/// exceeds its (voxel-estimated) solid volume most. Deterministic. An open
/// mesh (mesh_open_edges > 0) gives its single hull.
std::vector<ConvexPiece> decompose_mesh(const TriangleMesh& mesh, const DecompositionParams& params = {});

}  // namespace graspcell
