// Model stage on synthetic top-down clouds (ray-cast in synthetic_cloud.hpp)
// with a platform offset, 0.5 mm depth noise and seeded generators.
#include <gtest/gtest.h>

#include <cmath>

#include "model/model.hpp"
#include "synthetic_cloud.hpp"

namespace graspcell {
namespace {

using synthetic::Box;
using synthetic::Cylinder;
using synthetic::SceneSpec;

constexpr double kOffset = 0.003;  // platform top seen 3 mm above z_W = 0

SurfaceModel build(const SceneSpec& spec, const std::vector<ObstacleSpec>& obstacles = {},
                   const ModelParams& params = {}) {
  return build_model(synthetic::make_cloud(spec), Platform{}, obstacles, params, 42);
}

SceneSpec with_offset() {
  SceneSpec spec;
  spec.platform_offset = kOffset;
  return spec;
}

/// Corners of an upright box's footprint (CCW), world xy.
Polygon2 footprint(const Box& b) {
  const Eigen::Rotation2Dd R(b.yaw);
  Polygon2 corners;
  for (const auto& s : {Eigen::Vector2d(-1, -1), Eigen::Vector2d(1, -1), Eigen::Vector2d(1, 1),
                        Eigen::Vector2d(-1, 1)})
    corners.push_back(b.centre_xy + R * Eigen::Vector2d(0.5 * s.x() * b.size.x(), 0.5 * s.y() * b.size.y()));
  return corners;
}

double nearest(const Eigen::Vector2d& p, const Polygon2& points) {
  double best = 1e9;
  for (const auto& q : points) best = std::min(best, (p - q).norm());
  return best;
}

/// Every corner has a vertex within tol and every vertex a corner within tol.
void expect_polygon_matches_corners(const Polygon2& polygon, const Polygon2& corners, double tol) {
  for (const auto& c : corners) EXPECT_LT(nearest(c, polygon), tol) << "corner " << c.transpose();
  for (const auto& v : polygon) EXPECT_LT(nearest(v, corners), tol) << "vertex " << v.transpose();
  EXPECT_GT(signed_area(polygon), 0.0);  // CCW
  EXPECT_NEAR(signed_area(polygon) / signed_area(corners), 1.0, 0.05);
}

TEST(BuildModel, BoxGivesOneExtrusionMatchingItsFootprint) {
  SceneSpec spec = with_offset();
  const Box box{{-0.1, 0.05}, {0.06, 0.04, 0.05}, 0.0, kOffset};
  spec.boxes = {box};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 1u);
  const ModelObject& object = model.objects[0];
  ASSERT_EQ(object.extrusions.size(), 1u);
  const Extrusion& e = object.extrusions[0];
  EXPECT_EQ(e.polygon.size(), 4u);  // the model stays small: 4 segments
  expect_polygon_matches_corners(e.polygon, footprint(box), 0.003);
  EXPECT_NEAR(e.z_top, 0.05, 0.003);
  EXPECT_NEAR(e.z_bottom, 0.0, 1e-9);
  EXPECT_NEAR(object.z_top, e.z_top, 1e-12);
  // Volume centroid of a box: its centre (heights above the fitted plane).
  EXPECT_LT((object.centroid_W - Eigen::Vector3d(-0.1, 0.05, 0.025)).norm(), 0.003);
  // The top (0.06 x 0.04 m at ~1.17 mm spacing) has ~1750 points, plus seen sides.
  EXPECT_GT(object.point_count, 1500);
  EXPECT_LT(object.point_count, 3000);
}

TEST(BuildModel, CylinderPolygonApproximatesItsCircle) {
  SceneSpec spec = with_offset();
  spec.cylinders = {Cylinder{{0.1, -0.05}, 0.03, 0.08, kOffset}};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 1u);
  const ModelObject& object = model.objects[0];
  ASSERT_EQ(object.extrusions.size(), 1u);
  const Extrusion& e = object.extrusions[0];
  EXPECT_GE(e.polygon.size(), 8u);
  EXPECT_LE(e.polygon.size(), 32u);
  for (const auto& v : e.polygon) EXPECT_NEAR((v - Eigen::Vector2d(0.1, -0.05)).norm(), 0.03, 0.003);
  EXPECT_NEAR(signed_area(e.polygon) / (M_PI * 0.03 * 0.03), 1.0, 0.05);
  EXPECT_NEAR(e.z_top, 0.08, 0.003);
  EXPECT_NEAR(e.z_bottom, 0.0, 1e-9);
}

TEST(BuildModel, RotatedBoxFootprint) {
  SceneSpec spec = with_offset();
  const Box box{{0.05, 0.08}, {0.08, 0.05, 0.04}, M_PI / 6.0, kOffset};
  spec.boxes = {box};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 1u);
  ASSERT_EQ(model.objects[0].extrusions.size(), 1u);
  expect_polygon_matches_corners(model.objects[0].extrusions[0].polygon, footprint(box), 0.003);
  EXPECT_NEAR(model.objects[0].z_top, 0.04, 0.003);
}

TEST(BuildModel, TouchingBoxesOfDifferentHeightsAreTwoObjects) {
  SceneSpec spec = with_offset();
  // Touching along x = 0.0 (heights differ by 20 mm > discontinuity 12 mm).
  const Box low{{-0.03, 0.0}, {0.06, 0.05, 0.03}, 0.0, kOffset};
  const Box high{{0.025, 0.0}, {0.05, 0.05, 0.05}, 0.0, kOffset};
  spec.boxes = {low, high};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 2u);
  std::vector<double> tops;
  for (const auto& o : model.objects) {
    ASSERT_EQ(o.extrusions.size(), 1u);
    EXPECT_NEAR(o.extrusions[0].z_bottom, 0.0, 1e-9);  // both rest on the platform
    tops.push_back(o.z_top);
  }
  std::sort(tops.begin(), tops.end());
  EXPECT_NEAR(tops[0], 0.03, 0.003);
  EXPECT_NEAR(tops[1], 0.05, 0.003);
  for (const auto& o : model.objects) {
    const Box& b = o.z_top > 0.04 ? high : low;
    EXPECT_NEAR(signed_area(o.extrusions[0].polygon) / (b.size.x() * b.size.y()), 1.0, 0.05);
  }
}

TEST(BuildModel, LBracketIsOneObjectButAWideTallBoxBesideALowOneIsTwo) {
  // An L bracket: a flat arm 10 mm thick and an upright arm 12 mm wide rising
  // 50 mm above it along its edge (over the 12 mm discontinuity; its 6 cm^2
  // over min_object_area, so no fragment). The arm is slender
  // (12 mm < 0.5 x 50 mm) and touches only the flat arm, along its whole
  // 50 mm side: one object.
  SceneSpec bracket = with_offset();
  bracket.boxes = {Box{{-0.035, 0.0}, {0.07, 0.05, 0.01}, 0.0, kOffset},
                   Box{{0.006, 0.0}, {0.012, 0.05, 0.06}, 0.0, kOffset}};
  const SurfaceModel one = build(bracket);
  ASSERT_EQ(one.objects.size(), 1u);
  EXPECT_NEAR(one.objects[0].z_top, 0.06, 0.003);
  double area = 0.0;  // footprint: the extrusions standing on the platform
  for (const Extrusion& e : one.objects[0].extrusions)
    if (e.z_bottom < 1e-9) area += signed_area(e.polygon);
  EXPECT_NEAR(area / (0.082 * 0.05), 1.0, 0.1);
  // The same contact with a 30 mm wide box 40 mm above its low neighbour
  // (30 mm > 0.5 x 40 mm): two objects.
  SceneSpec boxes = with_offset();
  boxes.boxes = {Box{{-0.03, 0.0}, {0.06, 0.05, 0.01}, 0.0, kOffset},
                 Box{{0.015, 0.0}, {0.03, 0.05, 0.05}, 0.0, kOffset}};
  const SurfaceModel two = build(boxes);
  ASSERT_EQ(two.objects.size(), 2u);
  std::vector<double> tops{two.objects[0].z_top, two.objects[1].z_top};
  std::sort(tops.begin(), tops.end());
  EXPECT_NEAR(tops[0], 0.01, 0.003);
  EXPECT_NEAR(tops[1], 0.05, 0.003);
}

TEST(BuildModel, FitsOffsetAndTiltedPlatform) {
  SceneSpec spec;
  spec.platform_offset = 0.003;
  spec.platform_slope_x = 0.01;  // z = 0.003 + 0.01 x
  const SurfaceModel model = build(spec);
  const Eigen::Vector3d truth = Eigen::Vector3d(-0.01, 0.0, 1.0).normalized();
  EXPECT_LT(std::acos(std::min(1.0, model.platform_normal.dot(truth))), 0.5 * M_PI / 180.0);
  // n·p + d = 0 holds at the plane point (0, 0, 0.003) within 0.5 mm.
  EXPECT_NEAR(model.platform_normal.dot(Eigen::Vector3d(0, 0, 0.003)) + model.platform_offset, 0.0,
              5e-4);
  EXPECT_TRUE(model.objects.empty());
}

TEST(BuildModel, StackAboveDiscontinuityIsTwoObjectsTheUpperRestingOnTheLower) {
  SceneSpec spec = with_offset();
  const Box big{{0.0, 0.0}, {0.10, 0.08, 0.03}, 0.0, kOffset};
  const Box small{{0.01, 0.005}, {0.04, 0.03, 0.03}, 0.0, kOffset + 0.03};
  spec.boxes = {big, small};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 2u);
  const ModelObject& upper = model.objects[0].z_top > model.objects[1].z_top ? model.objects[0] : model.objects[1];
  const ModelObject& lower = &upper == &model.objects[0] ? model.objects[1] : model.objects[0];
  ASSERT_EQ(upper.extrusions.size(), 1u);
  EXPECT_NEAR(upper.extrusions[0].z_top, 0.06, 0.003);
  EXPECT_NEAR(upper.extrusions[0].z_bottom, 0.03, 0.003);  // rests on the big box
  expect_polygon_matches_corners(upper.extrusions[0].polygon, footprint(small), 0.003);
  // The lower object is seen as a frame around the upper one; its outer
  // contour is the big box.
  ASSERT_EQ(lower.extrusions.size(), 1u);
  EXPECT_NEAR(lower.z_top, 0.03, 0.003);
  EXPECT_NEAR(lower.extrusions[0].z_bottom, 0.0, 1e-9);
  expect_polygon_matches_corners(lower.extrusions[0].polygon, footprint(big), 0.003);
}

TEST(BuildModel, SmallStepIsOneObjectWithExtrusionsAtTwoHeights) {
  SceneSpec spec = with_offset();
  ModelParams params;
  // A 10 mm step (< discontinuity 12 mm): one object, two layers of extrusions.
  const Box big{{0.0, 0.0}, {0.10, 0.08, 0.04}, 0.0, kOffset};
  const Box small{{0.01, 0.005}, {0.04, 0.03, 0.01}, 0.0, kOffset + 0.04};
  spec.boxes = {big, small};
  const SurfaceModel model = build(spec, {}, params);
  ASSERT_EQ(model.objects.size(), 1u);
  const auto& ex = model.objects[0].extrusions;
  ASSERT_EQ(ex.size(), 2u);
  const Extrusion& top = ex[0].z_top > ex[1].z_top ? ex[0] : ex[1];
  const Extrusion& bottom = &top == &ex[0] ? ex[1] : ex[0];
  EXPECT_NEAR(top.z_top, 0.05, 0.003);
  EXPECT_NEAR(top.z_bottom, bottom.z_top, 1e-12);  // stacked layers
  EXPECT_NEAR(bottom.z_top, 0.04, 0.5 * params.layer_height + 0.001);
  EXPECT_NEAR(bottom.z_bottom, 0.0, 1e-9);
  expect_polygon_matches_corners(top.polygon, footprint(small), 0.003);
  expect_polygon_matches_corners(bottom.polygon, footprint(big), 0.003);
  // Volume centroid of the two extrusions, hand-computed from the truth:
  // big 0.1 x 0.08 x 0.04 at z 0.02, small 0.04 x 0.03 x 0.01 at z 0.045.
  const double vb = 0.1 * 0.08 * 0.04, vs = 0.04 * 0.03 * 0.01;
  const Eigen::Vector3d c = (vb * Eigen::Vector3d(0, 0, 0.02) + vs * Eigen::Vector3d(0.01, 0.005, 0.045)) / (vb + vs);
  EXPECT_LT((model.objects[0].centroid_W - c).norm(), 0.003);
}

TEST(BuildModel, PeakIsTheHighestSurfaceSeenNotTheTopLayersMedian) {
  SceneSpec spec = with_offset();
  // A 6 mm spike of 8 x 8 mm on a 40 mm box: too small to start a layer
  // (under the smallest polygon's 25 cells), so the top extrusion ends at the
  // box's top; z_peak is the spike's.
  const Box body{{0.0, 0.0}, {0.06, 0.04, 0.04}, 0.0, kOffset};
  const Box spike{{0.01, 0.0}, {0.008, 0.008, 0.006}, 0.0, kOffset + 0.04};
  spec.boxes = {body, spike};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 1u);
  const ModelObject& object = model.objects[0];
  EXPECT_NEAR(object.z_top, 0.04, 0.003);
  EXPECT_NEAR(object.z_peak, 0.046, 0.002);
  // A plain box's peak is its top.
  spec.boxes = {body};
  const SurfaceModel plain = build(spec);
  ASSERT_EQ(plain.objects.size(), 1u);
  EXPECT_NEAR(plain.objects[0].z_peak, plain.objects[0].z_top, 0.002);
  EXPECT_GE(plain.objects[0].z_peak, plain.objects[0].z_top);
}

TEST(BuildModel, ThinWalledTubeIsOneObjectWithItsBoreOpen) {
  SceneSpec spec = with_offset();
  // A 4 mm wall (2 cells) seen from 0.14 m off axis: its boundary cells mix
  // the rim with the seen outer and inner walls.
  const Cylinder tube{{0.12, -0.08}, 0.025, 0.06, kOffset, 0.021};
  spec.cylinders = {tube};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 1u);
  const ModelObject& object = model.objects[0];
  EXPECT_NEAR(object.z_top, 0.06, 0.003);
  // The bore (platform seen through it) is in no polygon: the annulus is cut
  // into two parts meeting along the cut.
  double top_area = 0.0;
  for (const Extrusion& e : object.extrusions) {
    EXPECT_FALSE(point_in_polygon(e.polygon, tube.centre_xy));
    if (e.z_top == object.z_top) top_area += signed_area(e.polygon);
  }
  const double annulus = M_PI * (0.025 * 0.025 - 0.021 * 0.021);
  // Polygons bound their cells: each circle may move out by about a cell.
  EXPECT_GT(top_area, 0.8 * annulus);
  EXPECT_LT(top_area, 1.6 * annulus);
}

TEST(BuildModel, SmallTopAboveDiscontinuityStaysWithItsBody) {
  SceneSpec spec = with_offset();
  // A bottle-like neck: r 8 mm (2 cm^2, under min_object_area 4 cm^2), 20 mm
  // above the body's top (more than the 12 mm discontinuity).
  spec.cylinders = {Cylinder{{-0.1, 0.05}, 0.03, 0.06, kOffset}, Cylinder{{-0.1, 0.05}, 0.008, 0.02, kOffset + 0.06}};
  const SurfaceModel model = build(spec);
  ASSERT_EQ(model.objects.size(), 1u);
  const ModelObject& object = model.objects[0];
  EXPECT_NEAR(object.z_top, 0.08, 0.003);
  bool neck = false;
  for (const Extrusion& e : object.extrusions)
    if (e.z_top > 0.07) {
      neck = true;
      EXPECT_NEAR(signed_area(e.polygon) / (M_PI * 0.008 * 0.008), 1.0, 0.35);
      EXPECT_LT((polygon_centroid(e.polygon) - Eigen::Vector2d(-0.1, 0.05)).norm(), 0.002);
    }
  EXPECT_TRUE(neck);
}

TEST(BuildModel, PointsInsideObstaclesAreIgnored) {
  SceneSpec spec = with_offset();
  const Box object{{-0.1, 0.05}, {0.06, 0.04, 0.05}, 0.0, kOffset};
  const Box fixture{{0.15, -0.1}, {0.08, 0.05, 0.06}, 0.0, kOffset};
  spec.boxes = {object, fixture};
  ObstacleSpec obstacle;
  obstacle.shape.kind = ShapeKind::Box;
  obstacle.shape.size = fixture.size;
  obstacle.X_WO.translation() = Eigen::Vector3d(0.15, -0.1, 0.03);
  EXPECT_EQ(build(spec).objects.size(), 2u);  // unknown to the model: an object
  const SurfaceModel model = build(spec, {obstacle});
  ASSERT_EQ(model.objects.size(), 1u);
  EXPECT_LT((model.objects[0].centroid_W.head<2>() - object.centre_xy).norm(), 0.003);
}

TEST(BuildModel, EmptyCloudAndPlatformOnlyGiveNoObjects) {
  const SurfaceModel empty = build_model(PointCloud{}, Platform{}, {}, ModelParams{}, 1);
  EXPECT_TRUE(empty.objects.empty());
  EXPECT_EQ(empty.platform_normal, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(empty.platform_offset, 0.0);
  const SurfaceModel flat = build(with_offset());
  EXPECT_TRUE(flat.objects.empty());
  EXPECT_NEAR(flat.platform_offset, -kOffset, 5e-4);
}

TEST(BuildModel, DeterministicForASeed) {
  SceneSpec spec = with_offset();
  spec.boxes = {Box{{-0.1, 0.05}, {0.06, 0.04, 0.05}, 0.3, kOffset}};
  spec.cylinders = {Cylinder{{0.1, -0.05}, 0.03, 0.08, kOffset}};
  const PointCloud cloud = synthetic::make_cloud(spec);
  const SurfaceModel a = build_model(cloud, Platform{}, {}, ModelParams{}, 7);
  const SurfaceModel b = build_model(cloud, Platform{}, {}, ModelParams{}, 7);
  ASSERT_EQ(a.objects.size(), 2u);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  EXPECT_EQ(a.platform_normal, b.platform_normal);
  EXPECT_EQ(a.platform_offset, b.platform_offset);
  for (size_t i = 0; i < a.objects.size(); ++i) {
    ASSERT_EQ(a.objects[i].extrusions.size(), b.objects[i].extrusions.size());
    EXPECT_EQ(a.objects[i].centroid_W, b.objects[i].centroid_W);
    for (size_t j = 0; j < a.objects[i].extrusions.size(); ++j)
      EXPECT_EQ(a.objects[i].extrusions[j].polygon, b.objects[i].extrusions[j].polygon);
  }
}

TEST(BuildModel, RejectsBadParams) {
  ModelParams bad;
  bad.cell_size = 0.0;
  EXPECT_THROW(build_model(PointCloud{}, Platform{}, {}, bad, 1), std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
