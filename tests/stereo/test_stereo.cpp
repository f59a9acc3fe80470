// Stereo stage: hand-computed triangulation and depth, SGBM on synthetic
// rectified pairs with known disparity, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/stereo.hpp"

namespace graspcell {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

/// The demo rig: left camera at (0, 0, 0.75) looking straight down.
CameraRig demo_rig() {
  CameraRig rig;
  rig.X_WL = Eigen::Isometry3d::Identity();
  rig.X_WL.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  rig.X_WL.translation() = Eigen::Vector3d(0.0, 0.0, 0.75);
  return rig;
}

SensorParams demo_sensor() {
  SensorParams s;
  s.num_disparities = 64;
  s.min_disparity = 16;
  return s;
}

/// Seeded random texture, lightly blurred so sub-pixel shifts are meaningful.
cv::Mat random_texture(int rows, int cols, int type, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat tex(rows, cols, type);
  rng.fill(tex, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 0.8);
  return tex;
}

TEST(Triangulate, ConstantDisparityGivesPlaneAndHandComputedPoints) {
  const CameraRig rig = demo_rig();
  // d = 48 px: z = 600 * 0.06 / 48 = 0.75 m, i.e. the world plane z = 0.
  cv::Mat disparity(rig.height, rig.width, CV_32F, cv::Scalar(48.0f));
  const PointCloud cloud = triangulate(disparity, cv::Mat(), rig);
  ASSERT_EQ(cloud.points_W.size(), static_cast<size_t>(rig.width * rig.height));
  ASSERT_EQ(cloud.pixel.size(), cloud.points_W.size());
  EXPECT_TRUE(cloud.rgb.empty());
  for (const auto& p : cloud.points_W) ASSERT_NEAR(p.z(), 0.0f, 1e-6f);

  // Pixel (u, v) = (439, 119): u - cx = 119.5, v - cy = -120.5, z = 0.75:
  // p_L = (0.149375, -0.150625, 0.75) -> p_W = (0.149375, 0.150625, 0).
  const int index = 119 * rig.width + 439;
  EXPECT_EQ(cloud.pixel[index], index);
  EXPECT_NEAR(cloud.points_W[index].x(), 0.149375f, 1e-6f);
  EXPECT_NEAR(cloud.points_W[index].y(), 0.150625f, 1e-6f);
  EXPECT_NEAR(cloud.points_W[index].z(), 0.0f, 1e-6f);
  // Pixel (0, 0): p_L = (-319.5, -239.5) * 0.75 / 600 = (-0.399375, -0.299375, 0.75).
  EXPECT_NEAR(cloud.points_W[0].x(), -0.399375f, 1e-6f);
  EXPECT_NEAR(cloud.points_W[0].y(), 0.299375f, 1e-6f);
}

TEST(Triangulate, SkipsInvalidAndOutOfRangeAndKeepsColour) {
  const CameraRig rig = demo_rig();
  cv::Mat disparity(2, 3, CV_32F, cv::Scalar(kInf));
  disparity.at<float>(0, 1) = 72.0f;   // z = 0.5 m -> world z = 0.25
  disparity.at<float>(1, 2) = 1.0f;    // z = 36 m > far: dropped
  disparity.at<float>(1, 0) = 800.0f;  // z = 0.045 m < near: dropped
  disparity.at<float>(0, 2) = -3.0f;   // invalid
  cv::Mat left(2, 3, CV_8UC3, cv::Scalar(0, 0, 0));
  left.at<cv::Vec3b>(0, 1) = cv::Vec3b(10, 20, 30);  // BGR
  CameraRig small = rig;
  small.width = 3;
  small.height = 2;
  const PointCloud cloud = triangulate(disparity, left, small);
  ASSERT_EQ(cloud.points_W.size(), 1u);
  EXPECT_EQ(cloud.pixel[0], 1);
  // u - cx = 1 - 319.5 = -318.5, v - cy = -239.5, z = 0.5.
  EXPECT_NEAR(cloud.points_W[0].x(), -318.5f * 0.5f / 600.0f, 1e-6f);
  EXPECT_NEAR(cloud.points_W[0].y(), 239.5f * 0.5f / 600.0f, 1e-6f);
  EXPECT_NEAR(cloud.points_W[0].z(), 0.25f, 1e-6f);
  ASSERT_EQ(cloud.rgb.size(), 1u);
  EXPECT_EQ(cloud.rgb[0](0), 30);
  EXPECT_EQ(cloud.rgb[0](1), 20);
  EXPECT_EQ(cloud.rgb[0](2), 10);
}

TEST(DepthFromDisparity, HandCases) {
  const CameraRig rig = demo_rig();  // fx * b = 36 px m
  cv::Mat d = (cv::Mat_<float>(1, 6) << 48.0f, 36.0f, 0.0f, -2.0f, kInf, 16.0f);
  const cv::Mat z = depth_from_disparity(d, rig);
  ASSERT_EQ(z.type(), CV_32F);
  EXPECT_NEAR(z.at<float>(0, 0), 0.75f, 1e-6f);
  EXPECT_NEAR(z.at<float>(0, 1), 1.0f, 1e-6f);
  EXPECT_EQ(z.at<float>(0, 2), kInf);
  EXPECT_EQ(z.at<float>(0, 3), kInf);
  EXPECT_EQ(z.at<float>(0, 4), kInf);
  EXPECT_NEAR(z.at<float>(0, 5), 2.25f, 1e-6f);
  EXPECT_EQ(depth_from_disparity(cv::Mat(1, 1, CV_32F, cv::Scalar(std::nanf(""))), rig).at<float>(0, 0),
            kInf);
}

/// Share of finite pixels in `roi` within `tol` px of `expected(u)`.
template <typename F>
double share_within(const cv::Mat& disparity, cv::Rect roi, F expected, double tol) {
  int good = 0;
  for (int v = roi.y; v < roi.y + roi.height; ++v)
    for (int u = roi.x; u < roi.x + roi.width; ++u)
      if (std::abs(disparity.at<float>(v, u) - expected(u)) <= tol) ++good;
  return static_cast<double>(good) / roi.area();
}

TEST(ComputeDisparity, RecoversConstantShiftOfColourTexture) {
  const SensorParams sensor = demo_sensor();
  const int rows = 240, cols = 320, d = 40;
  const cv::Mat wide = random_texture(rows, cols + d, CV_8UC3, 7);
  // right(u) = wide(u + d) = left(u + d): a left pixel u appears at u - d.
  const cv::Mat left = wide(cv::Rect(0, 0, cols, rows)).clone();
  const cv::Mat right = wide(cv::Rect(d, 0, cols, rows)).clone();
  const cv::Mat disparity = compute_disparity(left, right, sensor);
  ASSERT_EQ(disparity.type(), CV_32F);
  ASSERT_EQ(disparity.size(), left.size());
  // Interior: beyond the band with no full search range, and the block border.
  const int x0 = sensor.min_disparity + sensor.num_disparities + sensor.block_size;
  const cv::Rect interior(x0, sensor.block_size, cols - x0 - sensor.block_size,
                          rows - 2 * sensor.block_size);
  EXPECT_GE(share_within(disparity, interior, [&](int) { return d; }, 0.5), 0.95);
  // OpenCV searches only where the whole range fits in the right image:
  // the band u < min_disparity + num_disparities is invalid.
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < sensor.min_disparity + sensor.num_disparities; ++u)
      ASSERT_EQ(disparity.at<float>(v, u), kInf) << u << ", " << v;
}

TEST(ComputeDisparity, RecoversSlantedPlaneWarpedWithRemap) {
  const SensorParams sensor = demo_sensor();
  const int rows = 240, cols = 320;
  // d(u) = a + b u, from 24 px at u = 0 to 48 px at u = cols.
  const double a = 24.0, b = 24.0 / cols;
  const cv::Mat left = random_texture(rows, cols, CV_8UC1, 11);
  // Right pixel u' sees left u with u - d(u) = u'  ->  u = (u' + a) / (1 - b).
  cv::Mat map_x(rows, cols, CV_32F), map_y(rows, cols, CV_32F);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < cols; ++u) {
      map_x.at<float>(v, u) = static_cast<float>((u + a) / (1.0 - b));
      map_y.at<float>(v, u) = static_cast<float>(v);
    }
  cv::Mat right;
  cv::remap(left, right, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  const cv::Mat disparity = compute_disparity(left, right, sensor);
  const int x0 = sensor.min_disparity + sensor.num_disparities + sensor.block_size;
  const cv::Rect interior(x0, sensor.block_size, cols - x0 - sensor.block_size,
                          rows - 2 * sensor.block_size);
  EXPECT_GE(share_within(disparity, interior, [&](int u) { return a + b * u; }, 0.5), 0.95);
  for (int v = 0; v < rows; ++v)
    for (int u = 0; u < sensor.min_disparity + sensor.num_disparities; ++u)
      ASSERT_EQ(disparity.at<float>(v, u), kInf) << u << ", " << v;
}

TEST(ComputeDisparity, DeterministicAcrossRunsAndThreadCounts) {
  const SensorParams sensor = demo_sensor();
  const cv::Mat wide = random_texture(200, 300, CV_8UC3, 3);
  const cv::Mat left = wide(cv::Rect(0, 0, 270, 200)).clone();
  const cv::Mat right = wide(cv::Rect(30, 0, 270, 200)).clone();
  const int threads = cv::getNumThreads();
  const cv::Mat first = compute_disparity(left, right, sensor);
  const cv::Mat second = compute_disparity(left, right, sensor);
  cv::setNumThreads(1);
  const cv::Mat single = compute_disparity(left, right, sensor);
  cv::setNumThreads(threads);
  ASSERT_EQ(first.total() * first.elemSize(), second.total() * second.elemSize());
  EXPECT_EQ(0, std::memcmp(first.data, second.data, first.total() * first.elemSize()));
  EXPECT_EQ(0, std::memcmp(first.data, single.data, first.total() * first.elemSize()));
}

TEST(ComputeDisparity, RejectsBadInput) {
  const SensorParams sensor = demo_sensor();
  const cv::Mat a(20, 40, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(compute_disparity(a, cv::Mat(20, 40, CV_8UC1, cv::Scalar(0)), sensor),
               std::invalid_argument);
  SensorParams bad = sensor;
  bad.num_disparities = 60;
  EXPECT_THROW(compute_disparity(a, a, bad), std::invalid_argument);
  EXPECT_THROW(triangulate(cv::Mat(2, 2, CV_16S), cv::Mat(), demo_rig()), std::invalid_argument);
}

}  // namespace
}  // namespace graspcell
