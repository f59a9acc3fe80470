// The procedural generators (shapes/generators.hpp), hulls and convex
// decomposition (shapes/convex.hpp): one conformance suite over every
// generator and several seeds, plus hand-computed mass properties.
#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "physics/mass_properties.hpp"
#include "shapes/convex.hpp"
#include "shapes/generators.hpp"
#include "shapes/mesh.hpp"

namespace graspcell {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct Bounds {
  Eigen::Vector3d lo, hi;
};

Bounds bounds(const std::vector<Eigen::Vector3d>& points) {
  Bounds b{points.front(), points.front()};
  for (const auto& p : points) {
    b.lo = b.lo.cwiseMin(p);
    b.hi = b.hi.cwiseMax(p);
  }
  return b;
}

/// Largest signed distance of `p` above the hull's face planes (<= 0 inside).
double outside_distance(const TriangleMesh& hull, const Eigen::Vector3d& p) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d n = (hull.vertices[static_cast<size_t>(t[1])] - a)
                                  .cross(hull.vertices[static_cast<size_t>(t[2])] - a)
                                  .normalized();
    worst = std::max(worst, n.dot(p - a));
  }
  return worst;
}

/// Every property a generated compound must have.
void check_compound(const ShapeSpec& s) {
  ASSERT_EQ(s.kind, ShapeKind::Compound);
  ASSERT_FALSE(s.pieces.empty());
  std::vector<TriangleMesh> hulls;
  double pieces_volume = 0.0;
  for (const ConvexPiece& piece : s.pieces) {
    hulls.push_back(convex_hull(piece.points));
    for (const auto& p : piece.points) EXPECT_LE(outside_distance(hulls.back(), p), 1e-9);
    EXPECT_EQ(mesh_open_edges(hulls.back()), 0);
    pieces_volume += mesh_volume(hulls.back());
  }
  EXPECT_EQ(mesh_open_edges(s.mesh), 0);
  const double volume = mesh_volume(s.mesh);
  EXPECT_GT(volume, 0.0);
  EXPECT_NEAR(volume, pieces_volume, 1e-12);
  EXPECT_NEAR(shape_volume(s), volume, 1e-12);

  const MassProperties mp = mesh_mass_properties(s.mesh, 0.2);
  EXPECT_GT(mp.mass, 0.0);
  EXPECT_LT((mp.I_Cm_O - mp.I_Cm_O.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Vector3d I = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(mp.I_Cm_O).eigenvalues();
  EXPECT_GT(I.minCoeff(), 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_LE(I[k], I[(k + 1) % 3] + I[(k + 2) % 3] + 1e-15) << "triangle inequality";

  // Pieces do not overlap: no sample point is inside two of them (by more than 1e-9 m).
  const Bounds b = bounds(s.mesh.vertices);
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d p;
    for (int k = 0; k < 3; ++k) p[k] = b.lo[k] + (b.hi[k] - b.lo[k]) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    int inside = 0;
    for (const auto& h : hulls) inside += outside_distance(h, p) < -1e-9 ? 1 : 0;
    ASSERT_LE(inside, 1) << "point " << p.transpose() << " is inside two pieces";
  }
  // Resting on its bottom face, bounding box centred at O.
  EXPECT_NEAR(b.lo.z(), -b.hi.z(), 1e-12);
}

struct Case {
  std::string name;
  std::function<ShapeSpec(std::uint64_t seed)> make;
};

std::vector<Case> cases() {
  return {
      {"shattered_cylinder",
       [](std::uint64_t seed) {
         ShatteredCylinderParams p;
         p.seed = seed;
         return make_shattered_cylinder(p);
       }},
      {"shattered_cylinder_hollow",
       [](std::uint64_t seed) {
         ShatteredCylinderParams p;
         p.wall = 0.004;
         p.wedges = 7;
         p.seed = seed;
         return make_shattered_cylinder(p);
       }},
      {"blob",
       [](std::uint64_t seed) {
         BlobParams p;
         p.seed = seed;
         return make_blob(p);
       }},
      {"l_bracket",
       [](std::uint64_t seed) {
         LBracketParams p;
         p.size.x() += 0.001 * static_cast<double>(seed);
         return make_l_bracket(p);
       }},
      {"tube",
       [](std::uint64_t seed) {
         TubeParams p;
         p.segments = 8 + static_cast<int>(seed);
         return make_tube(p);
       }},
      {"bottle",
       [](std::uint64_t seed) {
         BottleParams p;
         p.segments = 12 + static_cast<int>(seed);
         return make_bottle(p);
       }},
  };
}

TEST(Generators, EveryGeneratorGivesConvexNonOverlappingPiecesAndAClosedOutwardMesh) {
  for (const Case& c : cases()) {
    for (const std::uint64_t seed : {0u, 1u, 2u, 5u, 11u}) {
      SCOPED_TRACE(c.name + " seed " + std::to_string(seed));
      check_compound(c.make(seed));
    }
  }
}

TEST(Generators, SameSeedSameShapeDifferentSeedDifferentShape) {
  const std::vector<Case> all = cases();
  for (const std::string& name : {std::string("shattered_cylinder"), std::string("blob")}) {
    SCOPED_TRACE(name);
    const Case c = *std::find_if(all.begin(), all.end(), [&](const Case& k) { return k.name == name; });
    const ShapeSpec a = c.make(3), b = c.make(3), d = c.make(4);
    ASSERT_EQ(a.mesh.vertices.size(), b.mesh.vertices.size());
    for (size_t i = 0; i < a.mesh.vertices.size(); ++i) EXPECT_EQ(a.mesh.vertices[i], b.mesh.vertices[i]);
    EXPECT_NE(mesh_volume(a.mesh), mesh_volume(d.mesh));
  }
}

TEST(Generators, ShapesHaveTheirRequestedSize) {
  ShatteredCylinderParams sc;
  const Bounds a = bounds(make_shattered_cylinder(sc).mesh.vertices);
  EXPECT_NEAR(a.hi.z() - a.lo.z(), sc.height, 1e-12);
  EXPECT_NEAR(a.hi.x(), sc.radius, 1e-12);
  BlobParams bp;
  const Bounds b = bounds(make_blob(bp).mesh.vertices);
  EXPECT_LT((b.hi - b.lo - bp.size).cwiseAbs().maxCoeff(), 1e-12);
  BottleParams bo;
  const Bounds c = bounds(make_bottle(bo).mesh.vertices);
  EXPECT_NEAR(c.hi.z() - c.lo.z(), bo.height, 1e-12);
  EXPECT_NEAR(c.hi.x(), bo.radius, 1e-12);
}

// Tube: 16 wedges between regular 16-gons inscribed in r1 = 0.025 and
// r2 = 0.03. A regular N-gon of circumradius R has area N R^2 sin(a) / 2
// and polar moment N R^4 sin(a) (2 + cos a) / 12 about its centre (a = 2 pi
// / N; sum of the centre-apex triangles, J = A (|p|^2 + p.q + |q|^2) / 6), so
// the wedge ring's exact I_zz = m J / A. It is (2 + cos a) / 3 = 0.975 of the
// circular annulus' m (r1^2 + r2^2) / 2 for N = 16: 3 % is the stated
// tolerance against the analytic annulus.
TEST(Generators, TubeInertiaIsTheWedgeRingsExactValueAndNearTheAnnulus) {
  TubeParams p;
  p.radius = 0.03;
  p.wall = 0.005;
  p.height = 0.08;
  p.segments = 16;
  const ShapeSpec tube = make_tube(p);
  ASSERT_EQ(tube.pieces.size(), 16u);
  const double m = 0.1, r1 = 0.025, r2 = 0.03, a = 2 * kPi / 16;
  const double area = 16 * std::sin(a) * (r2 * r2 - r1 * r1) / 2;
  const double polar = 16 * std::sin(a) * (2 + std::cos(a)) * (std::pow(r2, 4) - std::pow(r1, 4)) / 12;
  const MassProperties mp = mesh_mass_properties(tube.mesh, m);
  EXPECT_NEAR(mp.volume, area * p.height, 1e-15);
  EXPECT_NEAR(mp.I_Cm_O(2, 2), m * polar / area, 1e-9 * m * polar / area);
  const double annulus = m * (r1 * r1 + r2 * r2) / 2;
  EXPECT_NEAR(mp.I_Cm_O(2, 2), annulus, 0.03 * annulus);
  EXPECT_LT(mp.p_OoCm_O.norm(), 1e-15);
}

// L-bracket of bounding box 0.08 x 0.04 x 0.06, thickness 0.01: base plate
// 0.08 x 0.04 x 0.01 centred at (0, 0, -0.025) and upright 0.01 x 0.04 x 0.05
// centred at (-0.035, 0, 0.005).
TEST(Generators, LBracketCentroidAndVolumeAreThoseOfItsTwoBoxes) {
  const ShapeSpec s = make_l_bracket(LBracketParams{});
  ASSERT_EQ(s.pieces.size(), 2u);
  const double v1 = 0.08 * 0.04 * 0.01, v2 = 0.01 * 0.04 * 0.05;
  const Eigen::Vector3d c1(0, 0, -0.025), c2(-0.035, 0, 0.005);
  const Eigen::Vector3d centroid = (v1 * c1 + v2 * c2) / (v1 + v2);  // (-0.013462, 0, -0.013462)
  const MassProperties mp = mesh_mass_properties(s.mesh, 0.3);
  EXPECT_NEAR(mp.volume, v1 + v2, 1e-15);
  EXPECT_LT((mp.p_OoCm_O - centroid).cwiseAbs().maxCoeff(), 1e-12);
  // I_yy about the centroid: each box's (m/12)(x^2 + z^2) plus m d^2 (parallel axes).
  const double rho = 0.3 / (v1 + v2), m1 = rho * v1, m2 = rho * v2;
  const double iyy = m1 * (0.08 * 0.08 + 0.01 * 0.01) / 12 + m1 * (c1 - centroid).squaredNorm() +
                     m2 * (0.01 * 0.01 + 0.05 * 0.05) / 12 + m2 * (c2 - centroid).squaredNorm();
  EXPECT_NEAR(mp.I_Cm_O(1, 1), iyy, 1e-12 * iyy);
}

TEST(Generators, BadParametersThrow) {
  TubeParams t;
  t.wall = t.radius;
  EXPECT_THROW(make_tube(t), std::invalid_argument);
  LBracketParams l;
  l.thickness = 0.1;
  EXPECT_THROW(make_l_bracket(l), std::invalid_argument);
  BottleParams b;
  b.neck_radius = 2 * b.radius;
  EXPECT_THROW(make_bottle(b), std::invalid_argument);
  EXPECT_THROW(convex_hull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}}), std::invalid_argument);
}

TEST(ConvexHull, BoxCornersAndInteriorPointsGiveTheBox) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(i & 1 ? 0.1 : 0, i & 2 ? 0.2 : 0, i & 4 ? 0.3 : 0);
  points.emplace_back(0.05, 0.1, 0.15);
  points.emplace_back(0.05, 0.0, 0.15);  // on a face
  const TriangleMesh hull = convex_hull(points);
  EXPECT_EQ(hull.vertices.size(), 8u);
  EXPECT_EQ(mesh_open_edges(hull), 0);
  EXPECT_NEAR(mesh_volume(hull), 0.1 * 0.2 * 0.3, 1e-15);
}

// The L-bracket's own surface is concave: its decomposition finds the two
// plates (total hull volume close to the solid's), and no piece fills the
// corner between them.
TEST(Decomposition, LBracketMeshSplitsIntoPiecesThatLeaveTheCornerEmpty) {
  const ShapeSpec s = make_l_bracket(LBracketParams{});
  const std::vector<ConvexPiece> pieces = decompose_mesh(s.mesh);
  ASSERT_GE(pieces.size(), 2u);
  const double volume = mesh_volume(s.mesh);
  EXPECT_NEAR(mesh_volume(pieces_mesh(pieces)), volume, 0.05 * volume);
  const Eigen::Vector3d corner(0.02, 0.0, 0.015);  // above the base, right of the upright
  for (const auto& piece : pieces) EXPECT_GT(outside_distance(convex_hull(piece.points), corner), 0.0);
  // Deterministic.
  const std::vector<ConvexPiece> again = decompose_mesh(s.mesh);
  ASSERT_EQ(again.size(), pieces.size());
  for (size_t i = 0; i < pieces.size(); ++i) EXPECT_EQ(again[i].points, pieces[i].points);
}

TEST(Decomposition, ConvexMeshStaysOnePieceAndOpenMeshGivesItsHull) {
  BlobParams p;
  const ShapeSpec blob = make_blob(p);
  EXPECT_EQ(decompose_mesh(blob.mesh).size(), 1u);
  TriangleMesh open = blob.mesh;
  open.triangles.pop_back();
  EXPECT_EQ(decompose_mesh(open).size(), 1u);
}

TEST(Decomposition, ComponentsOfAMeshArePieces) {
  const ShapeSpec bottle = make_bottle(BottleParams{});
  const std::vector<ConvexPiece> pieces = pieces_from_components(bottle.mesh);
  EXPECT_EQ(pieces.size(), 3u);
}

}  // namespace
}  // namespace graspcell
