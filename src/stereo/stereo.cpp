#include "stereo/stereo.hpp"

#include "stereo/fattening.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

namespace graspcell {
namespace {

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

/// A CV_8UC1 or CV_8UC3 (BGR) image as CV_32F grey levels.
cv::Mat grey_float(const cv::Mat& image) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  cv::Mat out;
  grey.convertTo(out, CV_32F);
  return out;
}

/// One Gauss-Newton step of the grey-level match L(u, v) = R(u - d - delta, v)
/// per pixel, summed over a window x window box: each window pixel is warped
/// by its own disparity (bicubic), so one box filter gives every pixel's sums.
/// delta = -sum(G e) / sum(G^2) with e = L - R_warped and G the warped x
/// gradient of R. SGBM's parabola over its aggregated cost pulls sub-pixel
/// values towards whole pixels (pixel locking); this re-fit on the images
/// does not. Pixels whose 5x5 SGBM disparities spread by more than
/// kMaxSpread (a seen side, an edge) and updates over kMaxStep are left alone.
/// `grey_left`, `grey_right`: the pair as CV_32F grey levels (grey_float).
void refine_subpixel(const cv::Mat& grey_left, const cv::Mat& grey_right, int window, cv::Mat& disparity) {
  // px: where SGBM matched, its sub-pixel error is under ~0.25 px (pixel
  // locking); larger steps come from windows whose residuals disagree.
  constexpr float kMaxStep = 0.3f;
  constexpr float kMaxSpread = 0.5f;  // px, standard deviation of SGBM's disparities around a pixel
  constexpr int kSpreadWindow = 5;    // px, the neighbourhood of that deviation
  constexpr float kMinMeanSquaredGradient = 1.0f;  // (grey levels / px)^2: below, the window has no texture
  const float min_energy = kMinMeanSquaredGradient * static_cast<float>(window * window);
  cv::Mat gradient;
  cv::Sobel(grey_right, gradient, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Mat right_and_gradient;
  cv::merge(std::vector<cv::Mat>{grey_right, gradient}, right_and_gradient);

  const int rows = disparity.rows, cols = disparity.cols;
  cv::Mat map(rows, cols, CV_32FC2);
  for (int v = 0; v < rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    cv::Vec2f* m = map.ptr<cv::Vec2f>(v);
    for (int u = 0; u < cols; ++u) m[u] = cv::Vec2f(std::isfinite(d[u]) ? u - d[u] : -1.0f, static_cast<float>(v));
  }
  cv::Mat warped;
  cv::remap(right_and_gradient, warped, map, cv::noArray(), cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  // Per pixel: G e, G^2, and (for the window's disparity spread) the
  // disparity relative to the pixel's SGBM value rounded, its square and 1.
  cv::Mat sums(rows, cols, CV_32FC4), spread(rows, cols, CV_32FC3);
  for (int v = 0; v < rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    const float* l = grey_left.ptr<float>(v);
    const cv::Vec2f* w = warped.ptr<cv::Vec2f>(v);
    cv::Vec4f* out = sums.ptr<cv::Vec4f>(v);
    cv::Vec3f* moments = spread.ptr<cv::Vec3f>(v);
    for (int u = 0; u < cols; ++u) {
      const bool usable = std::isfinite(d[u]) && u - d[u] >= 1.0f;
      const float g = w[u][1];
      out[u] = usable ? cv::Vec4f(g * (l[u] - w[u][0]), g * g, 0.0f, 0.0f) : cv::Vec4f(0.0f, 0.0f, 0.0f, 0.0f);
      moments[u] = usable ? cv::Vec3f(d[u], d[u] * d[u], 1.0f) : cv::Vec3f(0.0f, 0.0f, 0.0f);
    }
  }
  cv::boxFilter(sums, sums, -1, cv::Size(window, window), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  cv::boxFilter(spread, spread, -1, cv::Size(kSpreadWindow, kSpreadWindow), cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  for (int v = 0; v < rows; ++v) {
    float* d = disparity.ptr<float>(v);
    const cv::Vec4f* sum = sums.ptr<cv::Vec4f>(v);
    const cv::Vec3f* moments = spread.ptr<cv::Vec3f>(v);
    for (int u = 0; u < cols; ++u) {
      if (!std::isfinite(d[u]) || sum[u][1] < min_energy || moments[u][2] < 1.0f) continue;
      // Steep or broken neighbourhoods (a seen side, an edge): the window's
      // residuals disagree there, so the SGBM value is kept.
      const float mean = moments[u][0] / moments[u][2];
      if (moments[u][1] / moments[u][2] - mean * mean > kMaxSpread * kMaxSpread) continue;
      // L - R(u - d) = e and R(u - d - delta) ~ R(u - d) - G delta.
      const float step = -sum[u][0] / sum[u][1];
      if (std::abs(step) <= kMaxStep) d[u] += step;
    }
  }
}

/// 5x5 median of the valid disparities, kept where it is within half a pixel
/// of the pixel's own value (edges stay where they are). Averages the
/// per-pixel noise of the re-fit.
void median_smooth(cv::Mat& disparity) {
  constexpr float kMaxChange = 0.5f;  // px
  cv::Mat zeroed = disparity.clone();
  zeroed.setTo(0.0f, disparity == std::numeric_limits<float>::infinity());
  cv::Mat median;
  cv::medianBlur(zeroed, median, 5);
  for (int v = 0; v < disparity.rows; ++v) {
    float* d = disparity.ptr<float>(v);
    const float* m = median.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u)
      if (std::isfinite(d[u]) && std::abs(m[u] - d[u]) < kMaxChange) d[u] = m[u];
  }
}

/// Fills runs of at most max_run invalid pixels between two valid ones along
/// one line (stride between elements). A row run whose right neighbour is
/// nearer (larger d) is an occlusion in the left view: it takes the farther
/// (left) value, what the left camera sees there. Any other run is split at
/// its middle, each half taking its nearer neighbour's value.
void fill_line(float* line, int length, std::ptrdiff_t stride, int max_run, bool is_row) {
  int i = 0;
  while (i < length) {
    if (std::isfinite(line[i * stride])) {
      ++i;
      continue;
    }
    const int start = i;
    while (i < length && !std::isfinite(line[i * stride])) ++i;
    if (start == 0 || i == length || i - start > max_run) continue;
    const float before = line[(start - 1) * stride], after = line[i * stride];
    const int middle = (is_row && after > before) ? i : start + (i - start + 1) / 2;
    for (int k = start; k < i; ++k) line[k * stride] = k < middle ? before : after;
  }
}

void fill_holes(cv::Mat& disparity, int max_run) {
  CV_Assert(disparity.isContinuous());
  float* data = disparity.ptr<float>(0);
  for (int v = 0; v < disparity.rows; ++v) fill_line(data + v * disparity.cols, disparity.cols, 1, max_run, true);
  for (int u = 0; u < disparity.cols; ++u) fill_line(data + u, disparity.rows, disparity.cols, max_run, false);
}

void check_inputs(const cv::Mat& left, const cv::Mat& right, const SensorParams& params) {
  require(!left.empty() && left.size() == right.size() && left.type() == right.type(),
          "compute_disparity: left and right must be non-empty images of the same size and type");
  require(left.type() == CV_8UC1 || left.type() == CV_8UC3,
          "compute_disparity: images must be CV_8UC1 or CV_8UC3");
  std::ostringstream why;
  why << "compute_disparity: bad sensor params (num_disparities " << params.num_disparities
      << ", block_size " << params.block_size << ", p1 " << params.p1_per_channel << ", p2 "
      << params.p2_per_channel << ", pre_filter_cap " << params.pre_filter_cap << ", subpixel_window "
      << params.subpixel_window << ", max_hole_fill " << params.max_hole_fill << ", edge_trim " << params.edge_trim
      << ")";
  require(params.num_disparities > 0 && params.num_disparities % 16 == 0 &&
              params.block_size >= 1 && params.block_size <= 11 && params.block_size % 2 == 1 &&
              params.p1_per_channel >= 0 && params.p2_per_channel > params.p1_per_channel &&
              params.pre_filter_cap >= 1 && params.pre_filter_cap <= 63 &&
              params.subpixel_window >= 0 && (params.subpixel_window == 0 || params.subpixel_window % 2 == 1) &&
              params.max_hole_fill >= 0 && params.edge_trim >= 0,
          why.str());
}

/// OpenCV's x16 fixed point at `fixed`'s columns [x0, x0 + out.cols) into
/// `out` (px, + `offset`); its invalid marker, and any match at u - d < 0
/// (into the padding; u = `u0` + column of out), become +inf.
void to_pixels(const cv::Mat& fixed, int x0, int min_fixed, float offset, int u0, cv::Mat out) {
  const float inf = std::numeric_limits<float>::infinity();
  for (int v = 0; v < out.rows; ++v) {
    const std::int16_t* in = fixed.ptr<std::int16_t>(v) + x0;
    float* o = out.ptr<float>(v);
    for (int u = 0; u < out.cols; ++u) {
      const float d = static_cast<float>(in[u]) / cv::StereoMatcher::DISP_SCALE + offset;
      o[u] = (in[u] < min_fixed || d > static_cast<float>(u0 + u)) ? inf : d;
    }
  }
}

cv::Ptr<cv::StereoSGBM> make_sgbm(const SensorParams& params, int channels, int min_disparity, int num_disparities) {
  const int block_area = params.block_size * params.block_size;
  return cv::StereoSGBM::create(min_disparity, num_disparities, params.block_size,
                                params.p1_per_channel * channels * block_area,
                                params.p2_per_channel * channels * block_area, params.disp12_max_diff,
                                params.pre_filter_cap, params.uniqueness, params.speckle_window,
                                params.speckle_range, cv::StereoSGBM::MODE_SGBM_3WAY);
}

void post_process(const cv::Mat& left, const cv::Mat& right, const SensorParams& params, cv::Mat& disparity) {
  cv::Mat grey_left, grey_right;
  if (params.subpixel_window > 0 || params.edge_trim > 0) {
    grey_left = grey_float(left);
    grey_right = grey_float(right);
  }
  if (params.subpixel_window > 0) {
    refine_subpixel(grey_left, grey_right, params.subpixel_window, disparity);
    median_smooth(disparity);
  }
  if (params.max_hole_fill > 0) fill_holes(disparity, params.max_hole_fill);
  if (params.edge_trim > 0) stereo_detail::trim_fattening(grey_left, grey_right, params.edge_trim, disparity);
}

}  // namespace

cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const SensorParams& params) {
  check_inputs(left, right, params);
  cv::Mat fixed_point;
  make_sgbm(params, left.channels(), params.min_disparity, params.num_disparities)->compute(left, right, fixed_point);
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
  post_process(left, right, params, disparity);
  return disparity;
}

WorkspaceWindow workspace_window(const CameraRig& rig, const Platform& platform, const SensorParams& sensor,
                                 double margin) {
  WorkspaceWindow full{cv::Rect(0, 0, rig.width, rig.height), sensor.min_disparity, sensor.num_disparities};
  if (!(sensor.workspace_height > 0.0)) return full;
  const Eigen::Isometry3d X_LW = rig.X_WL.inverse();
  const double hx = platform.size.x() / 2 + margin, hy = platform.size.y() / 2 + margin;
  double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
  double d_lo = u_lo, d_hi = -u_lo;
  // Depth and the projection's extremes over a box are at its corners
  // (depth is linear; the box is convex and wholly in front of the camera).
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d p_W(i & 1 ? hx : -hx, i & 2 ? hy : -hy, i & 4 ? sensor.workspace_height : -sensor.workspace_below);
    const Eigen::Vector3d p_L = X_LW * p_W;
    if (!(p_L.z() > rig.near)) return full;
    const double d = rig.fx * rig.baseline / p_L.z();
    d_lo = std::min(d_lo, d);
    d_hi = std::max(d_hi, d);
    const double u = rig.fx * p_L.x() / p_L.z() + rig.cx, v = rig.fy * p_L.y() / p_L.z() + rig.cy;
    u_lo = std::min(u_lo, u);
    u_hi = std::max(u_hi, u);
    v_lo = std::min(v_lo, v);
    v_hi = std::max(v_hi, v);
  }
  // One pixel more on each end: SGBM fits no sub-pixel parabola at the ends
  // of its range, and the re-fit moves values by up to kMaxStep.
  const int sensor_max = sensor.min_disparity + sensor.num_disparities;
  const int lo = std::max(sensor.min_disparity, static_cast<int>(std::floor(d_lo)) - 1);
  const int hi = std::min(sensor_max, static_cast<int>(std::ceil(d_hi)) + 2);
  if (hi <= lo) return full;
  WorkspaceWindow w;
  w.num_disparities = (hi - lo + 15) / 16 * 16;
  w.min_disparity = lo + w.num_disparities > sensor_max ? std::max(sensor.min_disparity, sensor_max - w.num_disparities) : lo;
  // Half a block beyond the box: SGBM's windows there still see the box.
  const int r = sensor.block_size / 2 + 1;
  const cv::Rect box(cv::Point(static_cast<int>(std::floor(u_lo)) - r, static_cast<int>(std::floor(v_lo)) - r),
                     cv::Point(static_cast<int>(std::ceil(u_hi)) + r + 1, static_cast<int>(std::ceil(v_hi)) + r + 1));
  w.roi = box & full.roi;
  return w.roi.area() > 0 ? w : full;
}

cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const SensorParams& params,
                          const WorkspaceWindow& window) {
  check_inputs(left, right, params);
  const cv::Rect& roi = window.roi;
  require(roi.area() > 0 && (roi & cv::Rect(0, 0, left.cols, left.rows)) == roi && window.num_disparities > 0 &&
              window.num_disparities % 16 == 0 && window.min_disparity >= 0,
          "compute_disparity: the workspace window must be a non-empty ROI inside the image, min_disparity >= 0 "
          "and num_disparities a positive multiple of 16");
  const int m = window.min_disparity, n = window.num_disparities;
  // Left columns [roi.x - n, roi end) against right columns shifted by m:
  // OpenCV then searches d - m in [0, n) and leaves only its first n columns
  // unmatched. Columns left of the image are replicated padding.
  const int pad = std::max(0, n + m - roi.x);
  const int x0 = roi.x - n + pad;  // first left column in padded coordinates
  cv::Mat left_rows = left.rowRange(roi.y, roi.y + roi.height), right_rows = right.rowRange(roi.y, roi.y + roi.height);
  cv::Mat left_padded, right_padded;
  const int end = roi.x + roi.width;
  cv::copyMakeBorder(left_rows.colRange(0, end), left_padded, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(right_rows.colRange(0, end - m), right_padded, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  const cv::Mat left_in = left_padded.colRange(x0, end + pad).clone();
  const cv::Mat right_in = right_padded.colRange(x0 - m, end + pad - m).clone();
  cv::Mat fixed_point;
  make_sgbm(params, left.channels(), 0, n)->compute(left_in, right_in, fixed_point);
  cv::Mat disparity(left.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  to_pixels(fixed_point, n, 0, static_cast<float>(m), roi.x, disparity(roi));
  post_process(left, right, params, disparity);
  return disparity;
}

cv::Mat compute_scene_disparity(const cv::Mat& left, const cv::Mat& right, const Scene& scene) {
  return compute_disparity(left, right, scene.sensor,
                           workspace_window(scene.rig, scene.platform, scene.sensor, scene.model.workspace_margin));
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
