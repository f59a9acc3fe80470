// End to end: render the demo scene, stereo, triangulate, build the model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <numeric>

#include "model/model.hpp"
#include "render/render.hpp"
#include "stereo/stereo.hpp"

#include "../stereo/demo_scene.hpp"

/// LeakSanitizer hook (read only in sanitizer builds): Mesa 22's OSMesa keeps
/// about 200 bytes per context after OSMesaDestroyContext (tools/lsan.supp).
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace graspcell {
namespace {

TEST(ModelPipeline, DemoSceneGivesTheBoxAndTheCylinder) {
  const Scene scene = testing::demo_scene();
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame = renderer.render(scene, {scene.objects[0].X_WO, scene.objects[1].X_WO});
  const PointCloud cloud =
      triangulate(compute_disparity(frame.left, frame.right, scene.sensor), frame.left, scene.rig);
  const SurfaceModel model = build_model(cloud, scene.platform, scene.obstacles, scene.model, scene.seed, frame.left);

  EXPECT_LT(std::acos(std::min(1.0, model.platform_normal.z())), 0.5 * M_PI / 180.0);
  ASSERT_EQ(model.objects.size(), 2u);
  // Objects come in row-major order of their first cell: the cylinder
  // (y = -0.05) before the box (y = 0.05).
  const ModelObject& cylinder = model.objects[0];
  const ModelObject& box = model.objects[1];
  // Stereo depth at 0.7 m is biased by up to ~3 mm (SGBM sub-pixel locking),
  // so heights get 5 mm; the model stays small.
  EXPECT_NEAR(box.z_top, 0.05, 0.005);
  EXPECT_NEAR(cylinder.z_top, 0.08, 0.005);
  EXPECT_LT((box.centroid_W.head<2>() - Eigen::Vector2d(-0.1, 0.05)).norm(), 0.005);
  EXPECT_LT((cylinder.centroid_W.head<2>() - Eigen::Vector2d(0.1, -0.05)).norm(), 0.005);
  EXPECT_EQ(box.extrusions.size(), 1u);
  EXPECT_LE(cylinder.extrusions.size(), 2u);
  double box_area = 0.0;
  for (const auto& e : box.extrusions) box_area = std::max(box_area, signed_area(e.polygon));
  EXPECT_NEAR(box_area / (0.06 * 0.04), 1.0, 0.10);
}

/// IoU of each ground-truth object (index i: InstanceId first_object + i)
/// with its best-overlapping model object over left-image pixels, the model
/// object's pixels being its projected extrusions (project_model_labels).
std::vector<double> best_ious(const cv::Mat& labels, size_t n_model, const cv::Mat& mask, size_t truth_objects) {
  std::vector<long> model_pixels(n_model, 0), truth_pixels(truth_objects, 0),
      overlap(n_model * truth_objects, 0);
  for (int v = 0; v < mask.rows; ++v)
    for (int u = 0; u < mask.cols; ++u) {
      const int m = labels.at<int>(v, u);
      const int g = mask.at<std::uint16_t>(v, u) - InstanceId::first_object;
      const bool truth = g >= 0 && static_cast<size_t>(g) < truth_objects;
      if (m >= 0) ++model_pixels[static_cast<size_t>(m)];
      if (truth) ++truth_pixels[static_cast<size_t>(g)];
      if (m >= 0 && truth) ++overlap[static_cast<size_t>(m) * truth_objects + static_cast<size_t>(g)];
    }
  std::vector<double> best(truth_objects, 0.0);
  for (size_t g = 0; g < truth_objects; ++g)
    for (size_t m = 0; m < n_model; ++m) {
      const long inter = overlap[m * truth_objects + g];
      best[g] = std::max(best[g], static_cast<double>(inter) / (model_pixels[m] + truth_pixels[g] - inter));
    }
  return best;
}

std::vector<double> best_ious(const SurfaceModel& model, const CameraRig& rig, const cv::Mat& mask,
                              size_t truth_objects) {
  return best_ious(project_model_labels(model, rig), model.objects.size(), mask, truth_objects);
}

struct Sensed {
  StereoFrame frame;
  PointCloud cloud;
  SurfaceModel model;
};

Sensed sense(const Scene& scene) {
  Renderer renderer(scene.rig.width, scene.rig.height);
  std::vector<Eigen::Isometry3d> X_WO;
  for (const auto& o : scene.objects) X_WO.push_back(o.X_WO);
  Sensed s;
  s.frame = renderer.render(scene, X_WO);
  s.cloud = triangulate(compute_disparity(s.frame.left, s.frame.right, scene.sensor), s.frame.left, scene.rig);
  s.model = build_model(s.cloud, scene.platform, scene.obstacles, scene.model, scene.seed, s.frame.left);
  return s;
}

TEST(ModelPipeline, SeparatedObjectsAreSegmentedWithIouAboveNinetyPercent) {
  const Scene scene = testing::demo_scene();
  const Sensed s = sense(scene);
  ASSERT_EQ(s.model.point_object.size(), s.cloud.points_W.size());
  ASSERT_EQ(s.model.objects.size(), 2u);
  // Lost to IoU: polygons bound the height-map cells (up to a cell, 2 mm
  // ~ 1.7 px, outward) and SGBM's edge fattening of about a pixel.
  for (double iou : best_ious(s.model, scene.rig, s.frame.mask, scene.objects.size())) {
    EXPECT_GT(iou, 0.9);
  }
}

TEST(ModelPipeline, TouchingBoxesAreTwoObjects) {
  Scene scene = testing::demo_scene();
  // Touching along x = 0 (tops 30 and 50 mm: the step exceeds the 12 mm discontinuity).
  scene.objects[0].shape.size = Eigen::Vector3d(0.06, 0.05, 0.03);
  scene.objects[0].X_WO.translation() = Eigen::Vector3d(-0.03, 0.0, 0.015);
  scene.objects[1].shape.kind = ShapeKind::Box;
  scene.objects[1].shape.size = Eigen::Vector3d(0.05, 0.05, 0.05);
  scene.objects[1].X_WO.translation() = Eigen::Vector3d(0.025, 0.0, 0.025);
  const Sensed s = sense(scene);
  ASSERT_EQ(s.model.objects.size(), 2u);
  // Touching objects lose more IoU than separated ones (measured down to
  // 0.848): besides the outward cell of each polygon, SGBM smears the 20 mm
  // step across the shared edge.
  const std::vector<double> ious = best_ious(s.model, scene.rig, s.frame.mask, 2);
  for (double iou : ious) {
    EXPECT_GT(iou, 0.8);
  }
  std::vector<double> tops{s.model.objects[0].z_top, s.model.objects[1].z_top};
  std::sort(tops.begin(), tops.end());
  EXPECT_NEAR(tops[0], 0.03, 0.002);
  EXPECT_NEAR(tops[1], 0.05, 0.002);
}

TEST(ModelPipeline, GeneratedSeparatedObjectsKeepEveryObjectWhole) {
  // graspcell generate --seed S --objects 5 (boxes, cylinders, tubes, broken
  // cylinders, blobs, L-brackets, bottles; about 600-4000 px each), rendered
  // at the generated poses: measured mean IoU 0.79, lowest 0.68 (a bottle).
  // Before thin rims, bores and small tops were kept whole a tube was lost
  // (IoU 0) and the mean was 0.66. The rest is mostly stereo (seen sides
  // snapped to the top, fattened left edges): from ground-truth depth 0.88.
  std::vector<double> all;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene scene = testing::generated_scene(seed, 5);
    const Sensed s = sense(scene);
    const std::vector<double> ious = best_ious(s.model, scene.rig, s.frame.mask, scene.objects.size());
    for (size_t i = 0; i < ious.size(); ++i) {
      EXPECT_GT(ious[i], 0.5) << "seed " << seed << " " << scene.objects[i].name;  // found, mostly whole
      all.push_back(ious[i]);
    }
  }
  EXPECT_GT(std::accumulate(all.begin(), all.end(), 0.0) / static_cast<double>(all.size()), 0.74);
}

TEST(ModelPipeline, ColourSilhouettesRaiseTheSegmentationIouOfGeneratedObjects) {
  // The same frames modelled with colour_band 0, with the default band (4)
  // but colour_refit off, and with colour_refit. Measured over seeds 1-3
  // (15 objects): segmentation IoU 0.822 -> 0.965; the model's projection
  // 0.829 unchanged without colour_refit, 0.863 re-fitted (docs/sensing.md,
  // "Silhouettes by colour").
  const auto mean = [](const std::vector<double>& v) {
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  };
  std::vector<double> by_depth, by_colour, model_by_depth, model_by_colour, model_refitted;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Scene scene = testing::generated_scene(seed, 5);
    const Sensed s = sense(scene);
    ModelParams off = scene.model, labels = scene.model, refit = scene.model;
    off.colour_band = 0;
    labels.colour_refit = false;
    refit.colour_refit = true;
    const SurfaceModel depth_only = build_model(s.cloud, scene.platform, scene.obstacles, off, scene.seed, s.frame.left);
    const SurfaceModel labels_only =
        build_model(s.cloud, scene.platform, scene.obstacles, labels, scene.seed, s.frame.left);
    const SurfaceModel refitted = build_model(s.cloud, scene.platform, scene.obstacles, refit, scene.seed, s.frame.left);
    const size_t n = scene.objects.size();
    const cv::Size size = s.frame.mask.size();
    for (double iou : best_ious(point_label_image(depth_only.point_object, s.cloud, size, -1), depth_only.objects.size(), s.frame.mask, n))
      by_depth.push_back(iou);
    for (double iou : best_ious(point_label_image(labels_only.point_object, s.cloud, size, -1), labels_only.objects.size(), s.frame.mask, n))
      by_colour.push_back(iou);
    for (double iou : best_ious(depth_only, scene.rig, s.frame.mask, n)) model_by_depth.push_back(iou);
    for (double iou : best_ious(labels_only, scene.rig, s.frame.mask, n)) model_by_colour.push_back(iou);
    for (double iou : best_ious(refitted, scene.rig, s.frame.mask, n)) model_refitted.push_back(iou);
  }
  EXPECT_GT(mean(by_colour), 0.9);
  EXPECT_GT(mean(by_colour), mean(by_depth) + 0.05);
  EXPECT_GT(*std::min_element(by_colour.begin(), by_colour.end()), 0.5);
  EXPECT_EQ(model_by_colour, model_by_depth);
  EXPECT_GT(mean(model_refitted), mean(model_by_depth) + 0.005);
}

}  // namespace
}  // namespace graspcell
