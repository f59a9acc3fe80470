// Hull distance and hull simplification (shapes/convex.hpp): hand-computed
// distances to a cube, a finely tessellated sphere simplified within a
// tolerance or a vertex budget, the budget on decompose_mesh's pieces, and
// the solid cells of a box and an L-bracket.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "shapes/convex.hpp"
#include "shapes/generators.hpp"
#include "shapes/mesh.hpp"

namespace graspcell {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Points of a UV sphere of radius r at the origin: the two poles and
/// `rings` circles of `segments` points, evenly spaced in latitude.
std::vector<Eigen::Vector3d> sphere_points(double r, int rings, int segments) {
  std::vector<Eigen::Vector3d> points = {{0, 0, r}, {0, 0, -r}};
  for (int i = 1; i <= rings; ++i) {
    const double polar = kPi * i / (rings + 1);
    for (int j = 0; j < segments; ++j) {
      const double azimuth = 2 * kPi * j / segments;
      points.emplace_back(r * std::sin(polar) * std::cos(azimuth), r * std::sin(polar) * std::sin(azimuth),
                          r * std::cos(polar));
    }
  }
  return points;
}

bool contains(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p) {
  return std::find(points.begin(), points.end(), p) != points.end();
}

// Unit cube [0, 1]^3: inside and on the boundary 0; beyond a face, an edge
// and a corner the distance to that face, edge and corner.
TEST(HullDistance, UnitCubeHandComputed) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const TriangleMesh cube = convex_hull(corners);
  EXPECT_EQ(hull_distance(cube, {0.5, 0.5, 0.5}), 0.0);
  EXPECT_EQ(hull_distance(cube, {0.5, 0.5, 1.0}), 0.0);
  EXPECT_NEAR(hull_distance(cube, {0.3, 0.6, 1.5}), 0.5, 1e-15);
  EXPECT_NEAR(hull_distance(cube, {1.5, 1.5, 0.7}), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(hull_distance(cube, {2.0, -1.0, 3.0}), std::sqrt(1.0 + 1.0 + 4.0), 1e-15);
}

// Sphere r = 0.05 m, 30 rings x 60 segments (1802 points, all hull
// vertices), tolerance 1 mm, budget 300. The simplified hull S lies inside
// the original hull H, and H's vertices within t of S put H inside S + a
// ball of radius t; with area(S) <= 4 pi r^2 and mean curvature integral
// <= 4 pi r (S inside the sphere), Steiner's formula bounds the volume lost:
// vol(H) - vol(S) <= 4/3 pi ((r + t)^3 - r^3).
TEST(SimplifiedHull, SphereWithinToleranceAndVolumeBound) {
  const double r = 0.05, t = 1e-3;
  const std::vector<Eigen::Vector3d> points = sphere_points(r, 30, 60);
  const TriangleMesh full = convex_hull(points);
  ASSERT_EQ(full.vertices.size(), points.size());
  const SimplifiedHull s = simplified_hull(points, 300, t);
  EXPECT_LT(s.hull.vertices.size(), 300u) << "the tolerance, not the budget, should stop it";
  EXPECT_GT(s.hull.vertices.size(), 20u);
  EXPECT_EQ(mesh_open_edges(s.hull), 0);
  for (const auto& v : s.hull.vertices) EXPECT_TRUE(contains(full.vertices, v));
  double worst = 0.0;
  for (const auto& p : points) worst = std::max(worst, hull_distance(s.hull, p));
  EXPECT_LE(worst, t);
  EXPECT_DOUBLE_EQ(s.max_distance, worst);
  const double lost_bound = 4.0 / 3.0 * kPi * (std::pow(r + t, 3) - std::pow(r, 3));
  EXPECT_LE(mesh_volume(s.hull), mesh_volume(full));
  EXPECT_GE(mesh_volume(s.hull), mesh_volume(full) - lost_bound);
}

// With tolerance 0 every sphere point not yet chosen lies outside, so the
// budget alone stops the insertion, at exactly that many vertices; the
// reported distance is the farthest point's.
TEST(SimplifiedHull, BudgetBindsAndResultIsDeterministic) {
  const std::vector<Eigen::Vector3d> points = sphere_points(0.05, 30, 60);
  const SimplifiedHull s = simplified_hull(points, 32, 0.0);
  EXPECT_EQ(s.hull.vertices.size(), 32u);
  EXPECT_EQ(mesh_open_edges(s.hull), 0);
  EXPECT_GT(mesh_volume(s.hull), 0.0);
  double worst = 0.0;
  for (const auto& p : points) worst = std::max(worst, hull_distance(s.hull, p));
  EXPECT_GT(worst, 0.0);
  EXPECT_DOUBLE_EQ(s.max_distance, worst);
  const SimplifiedHull again = simplified_hull(points, 32, 0.0);
  EXPECT_EQ(again.hull.vertices, s.hull.vertices);
  ASSERT_EQ(again.hull.triangles.size(), s.hull.triangles.size());
  for (size_t i = 0; i < s.hull.triangles.size(); ++i) EXPECT_EQ(again.hull.triangles[i], s.hull.triangles[i]);
}

TEST(SimplifiedHull, BadParametersThrow) {
  const std::vector<Eigen::Vector3d> points = sphere_points(0.05, 4, 8);
  EXPECT_THROW(simplified_hull(points, 3, 1e-3), std::invalid_argument);
  EXPECT_THROW(simplified_hull(points, 64, -1e-3), std::invalid_argument);
  EXPECT_THROW(simplified_hull(points, 64, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  DecompositionParams p;
  p.max_hull_vertices = 2;
  EXPECT_THROW(decompose_mesh(make_l_bracket(LBracketParams{}).mesh, p), std::invalid_argument);
}

// A budget of 6 on the L-bracket's box-shaped parts (8 corners each): every
// piece keeps 6 of its corners, stays a closed solid, and the pieces, inside
// the exact ones, have less volume. Same input, identical pieces.
TEST(SimplifiedHull, BudgetRespectedOnDecomposedLShape) {
  const ShapeSpec s = make_l_bracket(LBracketParams{});
  DecompositionParams exact;
  exact.max_hull_error = 0.0;
  DecompositionParams small = exact;
  small.max_hull_vertices = 6;
  const std::vector<ConvexPiece> full = decompose_mesh(s.mesh, exact);
  const std::vector<ConvexPiece> pieces = decompose_mesh(s.mesh, small);
  ASSERT_EQ(pieces.size(), full.size());
  ASSERT_GE(pieces.size(), 2u);
  for (size_t i = 0; i < pieces.size(); ++i) {
    EXPECT_LE(pieces[i].points.size(), 6u);
    const TriangleMesh hull = convex_hull(pieces[i].points);
    EXPECT_EQ(mesh_open_edges(hull), 0);
    EXPECT_GT(mesh_volume(hull), 0.0);
    for (const auto& v : pieces[i].points) EXPECT_TRUE(contains(full[i].points, v));
  }
  EXPECT_LT(mesh_volume(pieces_mesh(pieces)), mesh_volume(pieces_mesh(full)));
  const std::vector<ConvexPiece> again = decompose_mesh(s.mesh, small);
  ASSERT_EQ(again.size(), pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) EXPECT_EQ(again[i].points, pieces[i].points);
}

// A 0.1 x 0.2 x 0.3 m box on 0.01 m cells: its 10 x 20 x 30 cells, every
// centre inside the box. The L-bracket (hand-computed volume x y t + (z - t)
// y t = 0.08 0.04 0.01 + 0.05 0.04 0.01 = 5.2e-5 m^3) on 2 mm cells: the
// count times the cell volume within 2 % of it.
TEST(SolidVoxelCentres, BoxCellsExactAndLBracketVolume) {
  std::vector<Eigen::Vector3d> corners;
  for (int i = 0; i < 8; ++i) corners.emplace_back(0.1 * (i & 1), 0.2 * ((i >> 1) & 1), 0.3 * ((i >> 2) & 1));
  const std::vector<Eigen::Vector3d> box = solid_voxel_centres(convex_hull(corners), 0.01);
  EXPECT_EQ(box.size(), 6000u);
  for (const auto& p : box) {
    EXPECT_TRUE((p.array() > 0.0).all() && p.x() < 0.1 && p.y() < 0.2 && p.z() < 0.3) << p.transpose();
  }
  const ShapeSpec l = make_l_bracket(LBracketParams{});
  ASSERT_NEAR(mesh_volume(l.mesh), 5.2e-5, 1e-12);
  const double h = 0.002;
  EXPECT_NEAR(static_cast<double>(solid_voxel_centres(l.mesh, h).size()) * h * h * h, 5.2e-5, 0.02 * 5.2e-5);
}

// A 2000-point blob is one convex part whose exact hull has far more than 64
// vertices: decompose_mesh's default budget caps it.
TEST(SimplifiedHull, DefaultBudgetCapsARoundPiece) {
  BlobParams b;
  b.points = 2000;
  b.roughness = 0.0;
  const ShapeSpec blob = make_blob(b);
  ASSERT_GT(convex_hull(blob.mesh.vertices).vertices.size(), 64u);
  const std::vector<ConvexPiece> pieces = decompose_mesh(blob.mesh);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_LE(pieces[0].points.size(), static_cast<size_t>(DecompositionParams{}.max_hull_vertices));
  EXPECT_GT(mesh_volume(convex_hull(pieces[0].points)), 0.85 * mesh_volume(blob.mesh));  // 64 greedy vertices on an ellipsoid
}

}  // namespace
}  // namespace graspcell
