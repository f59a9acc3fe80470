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

/// Distance (m) from `p` to the closed convex mesh `hull` (e.g. a
/// convex_hull result): 0 if p is inside or on it (within 1e-12 of the
/// hull's extent, rounding).
double hull_distance(const TriangleMesh& hull, const Eigen::Vector3d& p);

/// A hull on a subset of another hull's vertices, and how far it falls short.
struct SimplifiedHull {
  TriangleMesh hull;          ///< closed, convex, triangles CCW seen from outside
  double max_distance = 0.0;  ///< m, largest hull_distance of an original hull vertex to `hull`
};

/// The hull of at most `max_vertices` (>= 4) of the vertices of
/// convex_hull(points), chosen by greedy farthest-point insertion: start
/// from the four vertices that span convex_hull's first tetrahedron (lowest
/// x, farthest from it, farthest from their line, farthest from their plane)
/// and the extreme vertices along -x, +x, -y, +y, -z, +z (while the budget
/// allows: then the bounding box is kept), then repeatedly add the original
/// vertex farthest (Euclidean) outside the current hull, lowest index first
/// on ties; stop when none is farther than `max_error` (m, >= 0) or the
/// budget is spent. Deterministic. The
/// result lies inside convex_hull(points), so its volume is at most that
/// hull's, and every point of convex_hull(points) is within max_distance of
/// it: max_distance <= max_error unless the budget stopped the insertion.
/// Throws std::invalid_argument for max_vertices < 4, max_error < 0 or NaN,
/// or points spanning no volume (as convex_hull).
SimplifiedHull simplified_hull(const std::vector<Eigen::Vector3d>& points, int max_vertices, double max_error);

/// Centres of the cubic cells of edge `h` (m, > 0) that lie inside the
/// closed, outward mesh `mesh` (ray parity along z, one ray per column of
/// cells; columns start half a cell plus an irrational sliver from the
/// mesh's lowest x and y, so rays miss the mesh's edges). Each centre stands
/// for h^3 of solid: their count × h^3 estimates the mesh's volume.
/// Meaningless for an open mesh (mesh_open_edges > 0).
std::vector<Eigen::Vector3d> solid_voxel_centres(const TriangleMesh& mesh, double h);

/// Parameters of decompose_mesh (docs/physics.md, "Convex decomposition").
struct DecompositionParams {
  int max_pieces = 16;          ///< at most this many pieces, >= 1
  double max_excess = 0.03;     ///< stop when every piece's hull exceeds its solid by <= this × the mesh volume
  int voxels = 48;              ///< voxel cells along the mesh's longest extent (solid volume estimate)
  int cut_positions = 5;        ///< candidate cut planes per axis, evenly spread over the middle half
  int max_hull_vertices = 64;   ///< vertices per piece at most (simplified_hull), >= 4
  double max_hull_error = 2e-4; ///< m, >= 0: simplification stops once every exact-hull vertex is within this of the piece
};

/// Approximate convex decomposition of a closed, outward mesh: greedy
/// recursive cuts along a part's principal axes, each cut chosen to minimise
/// the two halves' hull volumes, always splitting the part whose hull
/// exceeds its (voxel-estimated) solid volume most. Each piece is the
/// simplified_hull of its part (max_hull_vertices, max_hull_error), so it
/// lies inside the part's exact hull and pieces do not overlap.
/// Deterministic. An open mesh (mesh_open_edges > 0) gives its single
/// (simplified) hull. Throws std::invalid_argument for max_hull_vertices < 4
/// or max_hull_error < 0.
std::vector<ConvexPiece> decompose_mesh(const TriangleMesh& mesh, const DecompositionParams& params = {});

}  // namespace graspcell
