// segmentation_report: the segmentation's own pixel IoU (point labels mapped
// to pixels) beside the model projection's, on hand-built label maps and on
// the rendered demo scene; depth_error_report's split by surface on a
// hand-built depth map.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "evaluate/sensing_report.hpp"
#include "parsing/load.hpp"
#include "render/render.hpp"
#include "stereo/stereo.hpp"

namespace graspcell {
namespace {

using nlohmann::json;

constexpr int kCols = 80, kRows = 60;

/// An 80 x 60 ground truth: platform everywhere, object 0 ("square") on rows
/// and columns 20..39 (400 pixels, above kMinSegmentationPixels).
cv::Mat square_mask() {
  cv::Mat mask(kRows, kCols, CV_16U, cv::Scalar(InstanceId::platform));
  mask(cv::Rect(20, 20, 20, 20)).setTo(InstanceId::first_object);
  return mask;
}

CameraRig small_rig() {
  CameraRig rig;
  rig.width = kCols;
  rig.height = kRows;
  return rig;
}

/// A cloud of one point per pixel (positions unused by the report) and a
/// model of `n_objects` objects without extrusions (so nothing projects:
/// the model measure is 0) whose point labels are `label(u, v)`.
template <class Label>
std::pair<PointCloud, SurfaceModel> labelled(int n_objects, Label label) {
  PointCloud cloud;
  SurfaceModel model;
  for (int i = 0; i < n_objects; ++i) model.objects.push_back(ModelObject{i, {}, {}, 0.0, 0});
  for (int v = 0; v < kRows; ++v)
    for (int u = 0; u < kCols; ++u) {
      cloud.points_W.emplace_back(0.0f, 0.0f, 0.0f);
      cloud.pixel.push_back(v * kCols + u);
      model.point_object.push_back(label(u, v));
    }
  return {cloud, model};
}

bool in_square(int u, int v) { return u >= 20 && u < 40 && v >= 20 && v < 40; }

TEST(SegmentationReport, PixelIoUIsTheSegmentedPixelsAgainstTheMask) {
  // Column 39 of the square unassigned (20 missed), column 19 beside it
  // assigned (20 false): IoU = 380 / (400 + 20).
  const auto [cloud, model] = labelled(1, [](int u, int v) {
    if (u == 39) return -1;
    return in_square(u, v) || (u == 19 && v >= 20 && v < 40) ? 0 : -1;
  });
  const json r = segmentation_report(model, cloud, small_rig(), square_mask(), {"square"});
  ASSERT_EQ(r["ground_truth"].size(), 1u) << r.dump(1);
  EXPECT_DOUBLE_EQ(r["ground_truth"][0]["iou"].get<double>(), 380.0 / 420.0) << r.dump(1);
  EXPECT_DOUBLE_EQ(r["mean_iou"].get<double>(), 380.0 / 420.0);
  EXPECT_EQ(r["objects"][0]["pixels"], 400);
  EXPECT_EQ(r["objects"][0]["ground_truth"], "square");
  EXPECT_EQ(r["matched"], 1);
  // No extrusions: the model measure sees nothing.
  EXPECT_EQ(r["objects"][0]["model_pixels"], 0);
  EXPECT_DOUBLE_EQ(r["mean_model_iou"].get<double>(), 0.0);
  EXPECT_EQ(r["model_matched"], 0);
}

TEST(SegmentationReport, ObjectSplitInTwoCostsHalfItsIoU) {
  // Columns 30..39 of the square given to a second object: each half holds
  // 200 of the 400 pixels; one is matched (0.5), the other is left over.
  const auto [cloud, model] = labelled(2, [](int u, int v) { return in_square(u, v) ? (u < 30 ? 0 : 1) : -1; });
  const json r = segmentation_report(model, cloud, small_rig(), square_mask(), {"square"});
  EXPECT_DOUBLE_EQ(r["mean_iou"].get<double>(), 0.5) << r.dump(1);
  EXPECT_EQ(r["ground_truth"][0]["model_object"], 0);
  EXPECT_TRUE(r["objects"][1]["ground_truth"].is_null());
  EXPECT_DOUBLE_EQ(r["objects"][1]["iou"].get<double>(), 0.0);
  EXPECT_EQ(r["merged_model_objects"], 0);  // neither holds more than half
}

TEST(SegmentationReport, OneObjectOverTwoTruthsIsAMerge) {
  cv::Mat mask = square_mask();
  mask(cv::Rect(50, 20, 20, 20)).setTo(InstanceId::first_object + 1);
  const auto [cloud, model] = labelled(1, [](int u, int v) { return v >= 20 && v < 40 && u >= 20 && u < 70 ? 0 : -1; });
  const json r = segmentation_report(model, cloud, small_rig(), mask, {"square", "other"});
  EXPECT_EQ(r["merged_model_objects"], 1) << r.dump(1);
  EXPECT_EQ(r["objects"][0]["covers"].size(), 2u);
  EXPECT_DOUBLE_EQ(r["mean_iou"].get<double>(), 0.5 * 400.0 / 1000.0);  // the other truth unmatched: 0
}

TEST(SegmentationReport, LabelsNotOnePerPointThrow) {
  auto [cloud, model] = labelled(1, [](int, int) { return -1; });
  model.point_object.pop_back();
  EXPECT_THROW(segmentation_report(model, cloud, small_rig(), square_mask(), {"square"}), std::invalid_argument);
  model.point_object.push_back(-1);
  cloud.pixel.back() = kRows * kCols;
  EXPECT_THROW(segmentation_report(model, cloud, small_rig(), square_mask(), {"square"}), std::invalid_argument);
  cloud.pixel.clear();
  EXPECT_THROW(segmentation_report(model, cloud, small_rig(), square_mask(), {"square"}), std::invalid_argument);
}

/// A 40 x 40 platform at 0.7 m with a flat square (object 0, rows and
/// columns 10..19, 0.65 m) and a ramp (object 1, rows 10..29, columns
/// 25..34) whose true disparity rises 0.5 px per column (steep) at
/// fx_baseline 36 px m. Stereo: the square's interior 1 mm too far, its edge
/// 2 mm too near; the ramp's interior 4 mm too far, its edge 8 mm too far on
/// rows below 20 and missing above.
TEST(DepthErrorReport, SplitsObjectPixelsBySlopeAndEdge) {
  constexpr double kFxBaseline = 36.0;
  cv::Mat truth(40, 40, CV_32F, cv::Scalar(0.7f)), mask(40, 40, CV_16U, cv::Scalar(InstanceId::platform));
  const cv::Rect square(10, 10, 10, 10), ramp(25, 10, 10, 20);
  truth(square).setTo(0.65f);
  mask(square).setTo(InstanceId::first_object);
  mask(ramp).setTo(InstanceId::first_object + 1);
  for (int r = ramp.y; r < ramp.y + ramp.height; ++r)
    for (int c = ramp.x; c < ramp.x + ramp.width; ++c)
      truth.at<float>(r, c) = static_cast<float>(kFxBaseline / (50.0 + 0.5 * (c - ramp.x)));
  cv::Mat stereo = truth.clone();
  const float inf = std::numeric_limits<float>::infinity();
  for (int r = 0; r < 40; ++r)
    for (int c = 0; c < 40; ++c) {
      const bool in_square = square.contains({c, r}), in_ramp = ramp.contains({c, r});
      // Interior: nothing else within kEdgeDistance (3) px, so 3 px or more
      // in from the object's outermost pixels.
      const auto interior = [&](const cv::Rect& b) {
        return c - b.x >= 3 && b.x + b.width - 1 - c >= 3 && r - b.y >= 3 && b.y + b.height - 1 - r >= 3;
      };
      if (in_square) stereo.at<float>(r, c) += interior(square) ? 0.001f : -0.002f;
      if (in_ramp) {
        if (interior(ramp)) stereo.at<float>(r, c) += 0.004f;
        else if (r < 20) stereo.at<float>(r, c) += 0.008f;
        else stereo.at<float>(r, c) = inf;
      }
    }
  const json report = depth_error_report(stereo, truth, mask, kFxBaseline);
  const json& by = report.at("objects").at("by_surface");
  // Square: 10 x 10, interior rows and columns 13..16 (16 px); ramp: 10 x
  // 20, interior columns 28..31 by rows 13..26 (56 px); 300 object pixels.
  EXPECT_EQ(by.at("flat_interior").at("truth_pixels").get<long>(), 16);
  EXPECT_EQ(by.at("flat_edge").at("truth_pixels").get<long>(), 84);
  EXPECT_EQ(by.at("steep_interior").at("truth_pixels").get<long>(), 56);
  EXPECT_EQ(by.at("steep_edge").at("truth_pixels").get<long>(), 144);
  EXPECT_EQ(by.at("sloped_interior").at("truth_pixels").get<long>(), 0);
  EXPECT_TRUE(by.at("sloped_edge").at("median_abs_mm").is_null());
  EXPECT_NEAR(by.at("flat_edge").at("share").get<double>(), 84.0 / 300.0, 1e-12);
  EXPECT_NEAR(by.at("flat_interior").at("median_signed_mm").get<double>(), 1.0, 1e-3);
  EXPECT_NEAR(by.at("flat_edge").at("median_signed_mm").get<double>(), -2.0, 1e-3);
  EXPECT_NEAR(by.at("flat_edge").at("median_abs_mm").get<double>(), 2.0, 1e-3);
  EXPECT_NEAR(by.at("steep_interior").at("median_signed_mm").get<double>(), 4.0, 1e-3);
  EXPECT_NEAR(by.at("steep_edge").at("median_signed_mm").get<double>(), 8.0, 1e-3);
  // Ramp edge rows 10..19 matched: 10 rows x 10 columns minus interior rows
  // 13..19 x columns 28..31 (28 px) = 72 of its 144 edge pixels.
  EXPECT_NEAR(by.at("steep_edge").at("valid_fraction").get<double>(), 72.0 / 144.0, 1e-12);
  EXPECT_EQ(report.at("objects").at("matched_pixels").get<long>(), 300 - 72);
}

TEST(DepthErrorReport, ImagesOfDifferentSizesThrow) {
  const cv::Mat depth(10, 10, CV_32F, cv::Scalar(0.7f)), mask(10, 12, CV_16U, cv::Scalar(InstanceId::platform));
  EXPECT_THROW(depth_error_report(depth, depth, mask, 36.0), std::invalid_argument);
}

TEST(SegmentationReport, RenderedDemoHasBothMeasuresHigh) {
  // scenes/demo.yaml at its written (unsettled) poses through the sensing
  // stages. Measured (2026-12-13): segmented pixels 0.894 (box), 0.889
  // (cylinder); model projection 0.910, 0.915. Bounds: (0.8, 1] for each
  // object, both measures.
  const Scene scene = load_scene(std::filesystem::path(GRASPCELL_SOURCE_DIR) / "scenes" / "demo.yaml");
  std::vector<Eigen::Isometry3d> X_WO;
  std::vector<std::string> names;
  for (const ObjectSpec& o : scene.objects) X_WO.push_back(o.X_WO), names.push_back(o.name);
  Renderer renderer(scene.rig.width, scene.rig.height);
  const StereoFrame frame = renderer.render(scene, X_WO);
  const PointCloud cloud = triangulate(compute_scene_disparity(frame.left, frame.right, scene), frame.left, scene.rig);
  const SurfaceModel model = build_model(cloud, scene.platform, scene.obstacles, scene.model, scene.seed, frame.left);

  const json r = segmentation_report(model, cloud, scene.rig, frame.mask, names);
  ASSERT_EQ(r["ground_truth_objects"], 2) << r.dump(1);
  EXPECT_EQ(r["matched"], 2) << r.dump(1);
  EXPECT_EQ(r["model_matched"], 2) << r.dump(1);
  for (const json& t : r["ground_truth"]) {
    EXPECT_GT(t["iou"].get<double>(), 0.8) << r.dump(1);
    EXPECT_LE(t["iou"].get<double>(), 1.0);
    EXPECT_GT(t["model_iou"].get<double>(), 0.8) << r.dump(1);
    EXPECT_LE(t["model_iou"].get<double>(), 1.0);
  }
}

}  // namespace
}  // namespace graspcell
