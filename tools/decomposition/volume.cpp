#include "volume.hpp"

#include <algorithm>
#include <cmath>

#include "shapes/convex.hpp"
#include "shapes/mesh.hpp"

namespace graspcell {

namespace {

/// A convex piece as its hull's outward face planes n.x <= d, and its box.
struct Halfspaces {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
  Eigen::Vector3d lo, hi;
};

Halfspaces halfspaces(const ConvexPiece& piece) {
  const TriangleMesh hull = convex_hull(piece.points);
  Halfspaces h;
  h.lo = h.hi = hull.vertices.front();
  for (const Eigen::Vector3d& v : hull.vertices) {
    h.lo = h.lo.cwiseMin(v);
    h.hi = h.hi.cwiseMax(v);
  }
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                  .cross(hull.vertices[static_cast<size_t>(t[2])] - a)
                                  .normalized();
    h.normals.push_back(n);
    h.offsets.push_back(n.dot(a));
  }
  return h;
}

bool inside_any(const std::vector<Halfspaces>& pieces, const Eigen::Vector3d& p) {
  for (const Halfspaces& h : pieces) {
    if ((p.array() < h.lo.array()).any() || (p.array() > h.hi.array()).any()) continue;
    bool inside = true;
    for (size_t k = 0; k < h.normals.size() && inside; ++k) inside = h.normals[k].dot(p) <= h.offsets[k];
    if (inside) return true;
  }
  return false;
}

/// Number of cell centres (edge `cell`, lattice from the pieces' lowest
/// corner) inside the pieces' union.
long union_cells(const std::vector<Halfspaces>& pieces, double cell) {
  Eigen::Vector3d lo = pieces.front().lo, hi = pieces.front().hi;
  for (const Halfspaces& h : pieces) {
    lo = lo.cwiseMin(h.lo);
    hi = hi.cwiseMax(h.hi);
  }
  const Eigen::Vector3i n = ((hi - lo) / cell).array().ceil().cast<int>().max(1);
  long count = 0;
  for (int i = 0; i < n.x(); ++i) {
    for (int j = 0; j < n.y(); ++j) {
      for (int k = 0; k < n.z(); ++k) {
        const Eigen::Vector3d p = lo + (Eigen::Vector3d(i, j, k).array() + 0.5).matrix() * cell;
        if (inside_any(pieces, p)) ++count;
      }
    }
  }
  return count;
}

}  // namespace

Coverage coverage(const TriangleMesh& mesh, const std::vector<ConvexPiece>& pieces, int cells) {
  Coverage c;
  const double volume = mesh_volume(mesh);
  if (pieces.empty() || !(volume > 0.0)) return c;
  c.hull_sum = mesh_volume(pieces_mesh(pieces)) / volume - 1.0;

  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double cell = (hi - lo).maxCoeff() / std::max(4, cells);
  std::vector<Halfspaces> spaces;
  for (const ConvexPiece& piece : pieces) spaces.push_back(halfspaces(piece));
  const std::vector<Eigen::Vector3d> solid = solid_voxel_centres(mesh, cell);
  const long both = std::count_if(solid.begin(), solid.end(),
                                  [&](const Eigen::Vector3d& p) { return inside_any(spaces, p); });
  const double solid_count = static_cast<double>(solid.size());
  c.filled = static_cast<double>(union_cells(spaces, cell) - both) / solid_count;
  c.missed = (solid_count - static_cast<double>(both)) / solid_count;
  return c;
}

}  // namespace graspcell
