#include "stereo/stereo.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>

namespace graspcell {
namespace {

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

}  // namespace

cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const SensorParams& params) {
  require(!left.empty() && left.size() == right.size() && left.type() == right.type(),
          "compute_disparity: left and right must be non-empty images of the same size and type");
  require(left.type() == CV_8UC1 || left.type() == CV_8UC3,
          "compute_disparity: images must be CV_8UC1 or CV_8UC3");
  {
    std::ostringstream why;
    why << "compute_disparity: bad sensor params (num_disparities " << params.num_disparities
        << ", block_size " << params.block_size << ", p1 " << params.p1_per_channel << ", p2 "
        << params.p2_per_channel << ", pre_filter_cap " << params.pre_filter_cap << ")";
    require(params.num_disparities > 0 && params.num_disparities % 16 == 0 &&
                params.block_size >= 1 && params.block_size <= 11 && params.block_size % 2 == 1 &&
                params.p1_per_channel >= 0 && params.p2_per_channel > params.p1_per_channel &&
                params.pre_filter_cap >= 1 && params.pre_filter_cap <= 63,
            why.str());
  }
  const int channels = left.channels();
  const int block_area = params.block_size * params.block_size;
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      params.min_disparity, params.num_disparities, params.block_size,
      params.p1_per_channel * channels * block_area, params.p2_per_channel * channels * block_area,
      params.disp12_max_diff, params.pre_filter_cap, params.uniqueness, params.speckle_window,
      params.speckle_range, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat fixed_point;
  sgbm->compute(left, right, fixed_point);

  // OpenCV marks invalid pixels with (min_disparity - 1) * 16.
  const int min_fixed = params.min_disparity * cv::StereoMatcher::DISP_SCALE;
  cv::Mat disparity(fixed_point.size(), CV_32F);
  const float inf = std::numeric_limits<float>::infinity();
  for (int v = 0; v < fixed_point.rows; ++v) {
    const std::int16_t* in = fixed_point.ptr<std::int16_t>(v);
    float* out = disparity.ptr<float>(v);
    for (int u = 0; u < fixed_point.cols; ++u) {
      out[u] = in[u] < min_fixed ? inf
                                 : static_cast<float>(in[u]) / cv::StereoMatcher::DISP_SCALE;
    }
  }
  return disparity;
}

PointCloud triangulate(const cv::Mat& disparity, const cv::Mat& left, const CameraRig& rig) {
  require(disparity.type() == CV_32F, "triangulate: disparity must be CV_32F");
  require(left.empty() || (left.type() == CV_8UC3 && left.size() == disparity.size()),
          "triangulate: left must be empty or CV_8UC3 of the disparity's size");
  const bool with_colour = !left.empty();
  const Eigen::Matrix3d R_WL = rig.X_WL.rotation();
  const Eigen::Vector3d p_WLo = rig.X_WL.translation();
  const double fb = rig.fx * rig.baseline;

  PointCloud cloud;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d_row = disparity.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      const double d = d_row[u];
      if (!std::isfinite(d) || d <= 0.0) continue;
      const double z = fb / d;
      if (z < rig.near || z > rig.far) continue;
      const Eigen::Vector3d p_L((u - rig.cx) * z / rig.fx, (v - rig.cy) * z / rig.fy, z);
      cloud.points_W.push_back((R_WL * p_L + p_WLo).cast<float>());
      cloud.pixel.push_back(v * disparity.cols + u);
      if (with_colour) {
        const cv::Vec3b bgr = left.at<cv::Vec3b>(v, u);
        cloud.rgb.emplace_back(bgr[2], bgr[1], bgr[0]);
      }
    }
  }
  return cloud;
}

cv::Mat depth_from_disparity(const cv::Mat& disparity, const CameraRig& rig) {
  require(disparity.type() == CV_32F, "depth_from_disparity: disparity must be CV_32F");
  const double fb = rig.fx * rig.baseline;
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat depth(disparity.size(), CV_32F);
  for (int v = 0; v < disparity.rows; ++v) {
    const float* in = disparity.ptr<float>(v);
    float* out = depth.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      const double d = in[u];
      out[u] = (std::isfinite(d) && d > 0.0) ? static_cast<float>(fb / d) : inf;
    }
  }
  return depth;
}

}  // namespace graspcell
