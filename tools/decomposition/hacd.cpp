#include "hacd.hpp"

#include <HACD/hacdHACD.h>

#include <stdexcept>

#include "shapes/convex.hpp"

namespace graspcell {

std::vector<ConvexPiece> hacd_decompose(const TriangleMesh& mesh, const HacdParams& params) {
  // HACD normalises these in place and restores them afterwards: its own copy.
  std::vector<HACD::Vec3<HACD::Real>> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
  std::vector<HACD::Vec3<long>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);

  HACD::HACD hacd;
  hacd.SetPoints(points.data());
  hacd.SetNPoints(points.size());
  hacd.SetTriangles(triangles.data());
  hacd.SetNTriangles(triangles.size());
  hacd.SetConcavity(params.concavity);
  hacd.SetNClusters(params.min_clusters);
  hacd.SetCompacityWeight(params.compacity_weight);
  hacd.SetVolumeWeight(params.volume_weight);
  hacd.SetNVerticesPerCH(params.max_hull_vertices);
  hacd.SetConnectDist(params.connect_distance);
  hacd.SetAddFacesPoints(params.add_face_points);
  hacd.SetAddExtraDistPoints(params.add_extra_points);
  hacd.SetAddNeighboursDistPoints(params.add_neighbour_points);
  if (!hacd.Compute()) return {};

  std::vector<ConvexPiece> pieces;
  for (std::size_t c = 0; c < hacd.GetNClusters(); ++c) {
    std::vector<HACD::Vec3<HACD::Real>> hull_points(hacd.GetNPointsCH(c));
    std::vector<HACD::Vec3<long>> hull_triangles(hacd.GetNTrianglesCH(c));
    if (hull_points.size() < 4 || !hacd.GetCH(c, hull_points.data(), hull_triangles.data())) continue;
    std::vector<Eigen::Vector3d> hull;
    hull.reserve(hull_points.size());
    for (const auto& p : hull_points) hull.emplace_back(p.X(), p.Y(), p.Z());
    try {
      pieces.push_back(make_piece(hull));
    } catch (const std::invalid_argument&) {
      // a flat cluster (one planar patch of the scan) spans no volume
    }
  }
  return pieces;
}

}  // namespace graspcell
