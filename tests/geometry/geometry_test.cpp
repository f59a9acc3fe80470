// Hand-computed cases for src/geometry/geometry.cpp. Tolerances: 1e-12 for
// exact arithmetic on small integers, 1e-9 where trigonometry is involved.
#include "geometry/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace graspcell {
namespace {

const Polygon2 kUnitSquare{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
// Union of [0,2]x[0,1] and [0,1]x[1,2]: area 3, concave at (1, 1).
const Polygon2 kL{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};

TEST(SignedArea, CounterClockwiseIsPositive) {
  EXPECT_NEAR(signed_area(kUnitSquare), 1.0, 1e-12);
  EXPECT_NEAR(signed_area({{0, 0}, {4, 0}, {0, 3}}), 6.0, 1e-12);  // right triangle 4 x 3 / 2
  EXPECT_NEAR(signed_area(kL), 3.0, 1e-12);
}

TEST(SignedArea, ClockwiseIsNegative) {
  const Polygon2 cw(kUnitSquare.rbegin(), kUnitSquare.rend());
  EXPECT_NEAR(signed_area(cw), -1.0, 1e-12);
}

TEST(SignedArea, DegenerateIsZero) {
  EXPECT_EQ(signed_area({}), 0.0);
  EXPECT_NEAR(signed_area({{0, 0}, {1, 1}, {2, 2}}), 0.0, 1e-12);
}

TEST(PolygonCentroid, RectangleTriangleAndConcave) {
  const Eigen::Vector2d rect = polygon_centroid({{0, 0}, {2, 0}, {2, 1}, {0, 1}});
  EXPECT_NEAR(rect.x(), 1.0, 1e-12);
  EXPECT_NEAR(rect.y(), 0.5, 1e-12);
  // Triangle centroid is the vertex mean: (3 + 0 + 0) / 3.
  const Eigen::Vector2d tri = polygon_centroid({{0, 0}, {3, 0}, {0, 3}});
  EXPECT_NEAR(tri.x(), 1.0, 1e-12);
  EXPECT_NEAR(tri.y(), 1.0, 1e-12);
  // L: (2 * (1, 0.5) + 1 * (0.5, 1.5)) / 3 = (5/6, 5/6), not the vertex mean (1, 1).
  const Eigen::Vector2d l = polygon_centroid(kL);
  EXPECT_NEAR(l.x(), 5.0 / 6.0, 1e-12);
  EXPECT_NEAR(l.y(), 5.0 / 6.0, 1e-12);
}

TEST(PolygonCentroid, FarFromOriginKeepsPrecision) {
  Polygon2 square = kUnitSquare;
  for (auto& v : square) v += Eigen::Vector2d(1e6, -1e6);
  const Eigen::Vector2d c = polygon_centroid(square);
  EXPECT_NEAR(c.x(), 1e6 + 0.5, 1e-9);
  EXPECT_NEAR(c.y(), -1e6 + 0.5, 1e-9);
}

TEST(PolygonCentroid, DegenerateFallsBackToVertexMean) {
  const Eigen::Vector2d c = polygon_centroid({{0, 0}, {1, 1}, {5, 5}});
  EXPECT_NEAR(c.x(), 2.0, 1e-12);
  EXPECT_NEAR(c.y(), 2.0, 1e-12);
}

TEST(PointInPolygon, InsideOutsideBoundary) {
  EXPECT_TRUE(point_in_polygon(kUnitSquare, {0.5, 0.5}));
  EXPECT_FALSE(point_in_polygon(kUnitSquare, {1.5, 0.5}));
  EXPECT_FALSE(point_in_polygon(kUnitSquare, {-1e-6, 0.5}));
  EXPECT_TRUE(point_in_polygon(kUnitSquare, {1.0, 0.5}));  // on an edge
  EXPECT_TRUE(point_in_polygon(kUnitSquare, {0.0, 0.0}));  // on a vertex
}

TEST(PointInPolygon, ConcaveNotchIsOutside) {
  EXPECT_TRUE(point_in_polygon(kL, {0.5, 1.5}));
  EXPECT_TRUE(point_in_polygon(kL, {1.5, 0.5}));
  EXPECT_FALSE(point_in_polygon(kL, {1.5, 1.5}));
}

TEST(PointSegmentDistance, InteriorEndsAndDegenerate) {
  const Eigen::Vector2d a(0, 0), b(4, 0);
  EXPECT_NEAR(point_segment_distance({2, 3}, a, b), 3.0, 1e-12);   // perpendicular foot inside
  EXPECT_NEAR(point_segment_distance({7, 4}, a, b), 5.0, 1e-12);   // beyond b: 3-4-5
  EXPECT_NEAR(point_segment_distance({-3, -4}, a, b), 5.0, 1e-12); // before a
  EXPECT_NEAR(point_segment_distance({1, 0}, a, b), 0.0, 1e-12);   // on it
  EXPECT_NEAR(point_segment_distance({3, 4}, a, a), 5.0, 1e-12);   // a == b
}

TEST(Pose, MakePoseRotatesAndTranslates) {
  const double s = std::sqrt(0.5);
  const Eigen::Isometry3d X = make_pose({1, 2, 3}, {0, 0, s, s});  // +90 deg about z
  const Eigen::Vector3d p = X * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR((p - Eigen::Vector3d(1, 3, 3)).norm(), 0.0, 1e-12);
}

TEST(Pose, MakePoseNormalisesTheQuaternion) {
  const Eigen::Isometry3d X = make_pose(Eigen::Vector3d::Zero(), {0, 0, 2, 2});
  EXPECT_NEAR((X.linear() * X.linear().transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((X.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
}

TEST(Pose, QuaternionRoundTripWithCanonicalSign) {
  const Eigen::Vector4d q = Eigen::Vector4d(0.1, -0.5, 0.3, 0.8).normalized();
  const Eigen::Vector4d back = quaternion_xyzw(make_pose({0, 0, 0}, q));
  EXPECT_NEAR((back - q).norm(), 0.0, 1e-12);
  // -q is the same rotation; the canonical form has w >= 0.
  const Eigen::Vector4d again = quaternion_xyzw(make_pose({0, 0, 0}, -q));
  EXPECT_NEAR((again - q).norm(), 0.0, 1e-12);
  EXPECT_GE(again[3], 0.0);
}

TEST(Rpy, SingleAxes) {
  const double h = M_PI / 2;
  EXPECT_NEAR((rotation_from_rpy(h, 0, 0) * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR((rotation_from_rpy(0, h, 0) * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 0, 1e-12);
  EXPECT_NEAR((rotation_from_rpy(0, 0, h) * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
}

TEST(Rpy, OrderIsYawAfterRoll) {
  // R = Rz(90) Rx(90): y -> z (roll) -> z (yaw). The other order, Rx Rz,
  // would give y -> -x -> -x.
  const Eigen::Matrix3d R = rotation_from_rpy(M_PI / 2, 0, M_PI / 2);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 0, 1e-12);
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
}

TEST(NearestOrigin, HandComputedDistancesFirstOnTiesNoneWhenEmpty) {
  const auto at = [](double x, double y, double z) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Eigen::Vector3d(x, y, z);
    X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // rotation plays no part
    return X;
  };
  const std::vector<Eigen::Isometry3d> X_WO{at(1, 0, 0), at(0, 0.5, 0), at(0, -0.5, 0)};
  // Distances from the origin: 1, 0.5, 0.5: the first of the tied two.
  EXPECT_EQ(nearest_origin(X_WO, Eigen::Vector3d::Zero()), 1);
  // From (0.9, 0, 0.1): 0.141 to the first, sqrt(0.81 + 0.25 + 0.01) = 1.03 to the others.
  EXPECT_EQ(nearest_origin(X_WO, Eigen::Vector3d(0.9, 0, 0.1)), 0);
  EXPECT_EQ(nearest_origin(X_WO, Eigen::Vector3d(0, -0.4, 0)), 2);
  EXPECT_EQ(nearest_origin({}, Eigen::Vector3d::Zero()), -1);
}

}  // namespace
}  // namespace graspcell
