// Step 4a of build_model (silhouettes by colour) on a synthetic top-down
// cloud whose box silhouette is fattened the way SGBM fattens it: a ring of
// platform pixels triangulated at the box top's height.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <random>

#include "model/model.hpp"
#include "synthetic_cloud.hpp"

namespace graspcell {
namespace {

struct FattenedBox {
  synthetic::SceneSpec spec;
  synthetic::Box box;
  cv::Mat truth;      // CV_8U, 255 where the camera sees the box
  cv::Mat fattening;  // CV_8U, 255 on the ring of platform pixels raised to the box top
  cv::Mat left;       // CV_8UC3 BGR: orange box, grey platform, both with texture noise
  PointCloud cloud;
};

/// A 60 x 40 x 50 mm box, yawed 0.3 rad; its silhouette fattened by `ring` px.
FattenedBox fattened_box(int ring) {
  FattenedBox f;
  f.box.centre_xy = {0.02, -0.01};
  f.box.size = {0.06, 0.04, 0.05};
  f.box.yaw = 0.3;
  f.spec.boxes = {f.box};
  const synthetic::SceneSpec& s = f.spec;
  f.truth = cv::Mat::zeros(s.height, s.width, CV_8U);
  const Eigen::Vector3d o(0.0, 0.0, s.camera_z);
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      const Eigen::Vector3d d((u - s.cx) / s.fx, -(v - s.cy) / s.fx, -1.0);
      if (std::isfinite(synthetic::hit_box(f.box, o, d))) f.truth.at<uchar>(v, u) = 255;
    }
  cv::Mat grown;
  cv::dilate(f.truth, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * ring + 1, 2 * ring + 1}));
  f.fattening = grown & ~f.truth;

  std::mt19937 rng(7);
  std::normal_distribution<double> texture(0.0, 12.0);
  f.left.create(s.height, s.width, CV_8UC3);
  for (int v = 0; v < s.height; ++v)
    for (int u = 0; u < s.width; ++u) {
      const cv::Vec3d base = f.truth.at<uchar>(v, u) ? cv::Vec3d(40, 115, 205) : cv::Vec3d(95, 90, 90);
      const double t = texture(rng);
      f.left.at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(base[0] + t), cv::saturate_cast<uchar>(base[1] + t),
                                             cv::saturate_cast<uchar>(base[2] + t));
    }

  f.cloud = synthetic::make_cloud(s);
  const double top = f.box.z_base + f.box.size.z();
  for (size_t i = 0; i < f.cloud.pixel.size(); ++i) {
    const int v = f.cloud.pixel[i] / s.width, u = f.cloud.pixel[i] % s.width;
    if (!f.fattening.at<uchar>(v, u)) continue;
    const Eigen::Vector3d d((u - s.cx) / s.fx, -(v - s.cy) / s.fx, -1.0);
    f.cloud.points_W[i] = (o + (s.camera_z - top) * d).cast<float>();
  }
  return f;
}

/// Pixels of `where` whose point the model put on an object.
int on_object(const FattenedBox& f, const SurfaceModel& model, const cv::Mat& where) {
  int n = 0;
  for (size_t i = 0; i < f.cloud.pixel.size(); ++i) {
    const int v = f.cloud.pixel[i] / f.spec.width, u = f.cloud.pixel[i] % f.spec.width;
    if (where.at<uchar>(v, u) && model.point_object[i] >= 0) ++n;
  }
  return n;
}

double footprint_area(const SurfaceModel& model) {
  double area = 0.0;
  for (const Extrusion& e : model.objects.at(0).extrusions) area = std::max(area, signed_area(e.polygon));
  return area;
}

TEST(ModelColour, FattenedSilhouetteReturnsToThePlatformByColour) {
  const FattenedBox f = fattened_box(2);
  const int ring = cv::countNonZero(f.fattening), box = cv::countNonZero(f.truth);
  ASSERT_GT(ring, 300);
  ModelParams off;
  off.colour_band = 0;
  ModelParams labels_only;
  labels_only.colour_refit = false;
  const SurfaceModel by_depth = build_model(f.cloud, Platform{}, {}, off, 42, f.left);
  const SurfaceModel by_colour = build_model(f.cloud, Platform{}, {}, labels_only, 42, f.left);
  const SurfaceModel refitted = build_model(f.cloud, Platform{}, {}, ModelParams{}, 42, f.left);
  ASSERT_EQ(by_depth.objects.size(), 1u);
  ASSERT_EQ(by_colour.objects.size(), 1u);
  ASSERT_EQ(refitted.objects.size(), 1u);

  // Depth alone takes the raised ring for the box; colour gives it back.
  EXPECT_GT(on_object(f, by_depth, f.fattening), 0.9 * ring);
  EXPECT_LT(on_object(f, by_colour, f.fattening), 0.05 * ring);
  EXPECT_GT(on_object(f, by_colour, f.truth), 0.99 * box);

  EXPECT_LT(on_object(f, refitted, f.fattening), 0.05 * ring);
  EXPECT_GT(on_object(f, refitted, f.truth), 0.99 * box);

  // Without colour_refit the extrusions are depth's; with it (the default)
  // they are re-built without the ring and the footprint nears the box's
  // 24 cm^2 (the ring adds 2 px, about 2.5 mm, all round: +7 cm^2 to depth
  // alone).
  const double truth_area = f.box.size.x() * f.box.size.y();
  EXPECT_GT(footprint_area(by_depth), 1.15 * truth_area);
  EXPECT_DOUBLE_EQ(footprint_area(by_colour), footprint_area(by_depth));
  EXPECT_NEAR(footprint_area(refitted), truth_area, 0.08 * truth_area);
}

TEST(ModelColour, WithoutAnImageOrBandTheModelIsTheDepthModel) {
  const FattenedBox f = fattened_box(2);
  ModelParams off;
  off.colour_band = 0;
  const SurfaceModel no_image = build_model(f.cloud, Platform{}, {}, ModelParams{}, 42);
  const SurfaceModel no_band = build_model(f.cloud, Platform{}, {}, off, 42, f.left);
  EXPECT_EQ(no_image.point_object, no_band.point_object);
  ASSERT_EQ(no_image.objects.size(), 1u);
  EXPECT_DOUBLE_EQ(footprint_area(no_image), footprint_area(no_band));
}

TEST(ModelColour, ALeftImageTheCloudDoesNotIndexIsRejected) {
  const FattenedBox f = fattened_box(2);
  EXPECT_THROW(build_model(f.cloud, Platform{}, {}, ModelParams{}, 42, cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0))),
               std::invalid_argument);
  EXPECT_THROW(build_model(f.cloud, Platform{}, {}, ModelParams{}, 42, cv::Mat(480, 640, CV_8U, cv::Scalar(0))),
               std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
