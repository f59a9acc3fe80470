#include "stereo/refine.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace graspcell {
namespace {

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}

void require_pair(const cv::Mat& left, const cv::Mat& right, const char* who) {
  require(!left.empty() && left.size() == right.size() && left.type() == right.type(),
          std::string(who) + ": left and right must be non-empty images of the same size and type");
  require(left.type() == CV_8UC1 || left.type() == CV_8UC3,
          std::string(who) + ": images must be CV_8UC1 or CV_8UC3");
}

void require_range(int min_disparity, int num_disparities, const char* who) {
  require(num_disparities > 0 && num_disparities % 16 == 0,
          std::string(who) + ": num_disparities must be a positive multiple of 16");
  require(min_disparity >= 0, std::string(who) + ": min_disparity must be >= 0");
}

/// OpenCV's fixed-point (x16) disparities of the columns [x0, x0 + cols) of
/// `fixed`, as CV_32F px; +inf below min_disparity, and (when `drop_beyond_x`)
/// wherever d > x, i.e. where the match would lie left of the right image.
cv::Mat to_float(const cv::Mat& fixed, int x0, int cols, int min_disparity, bool drop_beyond_x) {
  const int min_fixed = min_disparity * cv::StereoMatcher::DISP_SCALE;
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat disparity(fixed.rows, cols, CV_32F);
  for (int v = 0; v < fixed.rows; ++v) {
    const std::int16_t* in = fixed.ptr<std::int16_t>(v) + x0;
    float* out = disparity.ptr<float>(v);
    for (int u = 0; u < cols; ++u) {
      const float d = static_cast<float>(in[u]) / cv::StereoMatcher::DISP_SCALE;
      out[u] = (in[u] < min_fixed || (drop_beyond_x && d > static_cast<float>(u))) ? inf : d;
    }
  }
  return disparity;
}

/// Birchfield-Tomasi dissimilarity (grey levels) of left(v, u) against the
/// right image around the real column x (linear interpolation, half-pixel
/// neighbourhood), +inf when x is outside the image.
double bt_dissimilarity(const cv::Mat& left, const cv::Mat& right, int v, int u, double x) {
  const int cols = right.cols;
  if (x < 0.0 || x > cols - 1) return std::numeric_limits<double>::infinity();
  const uchar* r = right.ptr<uchar>(v);
  const int x0 = static_cast<int>(std::floor(x));
  const int x1 = std::min(x0 + 1, cols - 1);
  const double t = x - x0;
  const double centre = (1.0 - t) * r[x0] + t * r[x1];
  const double minus = 0.5 * (centre + ((1.0 - t) * r[std::max(x0 - 1, 0)] + t * r[x0]));
  const double plus = 0.5 * (centre + ((1.0 - t) * r[x1] + t * r[std::min(x1 + 1, cols - 1)]));
  const double lo = std::min({centre, minus, plus});
  const double hi = std::max({centre, minus, plus});
  const double l = left.ptr<uchar>(v)[u];
  return std::max({0.0, l - hi, lo - l});
}

/// Mean BT dissimilarity over a (2 * radius + 1)^2 window of pixel (v, u)
/// matched at disparity d (px), skipping window pixels outside the left
/// image or whose match falls outside the right image; 0 if none is left.
double window_cost(const cv::Mat& left, const cv::Mat& right, int v, int u, double d, int radius) {
  double sum = 0.0;
  int count = 0;
  for (int dv = -radius; dv <= radius; ++dv) {
    const int vv = v + dv;
    if (vv < 0 || vv >= left.rows) continue;
    for (int du = -radius; du <= radius; ++du) {
      const int uu = u + du;
      if (uu < 0 || uu >= left.cols) continue;
      const double cost = bt_dissimilarity(left, right, vv, uu, uu - d);
      if (!std::isfinite(cost)) continue;
      sum += cost;
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}

cv::Mat grey_of(const cv::Mat& image) {
  if (image.channels() == 1) return image;
  cv::Mat grey;
  cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  return grey;
}

}  // namespace

DisparityScores score_disparity(const cv::Mat& disparity, const cv::Mat& ground_truth) {
  require(disparity.type() == CV_32FC1 && ground_truth.type() == CV_32FC1 &&
              disparity.size() == ground_truth.size(),
          "score_disparity: disparity and ground truth must be CV_32FC1 of the same size");
  DisparityScores s;
  long long bad1 = 0;
  long long bad2 = 0;
  long long bad2_matched = 0;
  for (int v = 0; v < disparity.rows; ++v) {
    const float* d = disparity.ptr<float>(v);
    const float* g = ground_truth.ptr<float>(v);
    for (int u = 0; u < disparity.cols; ++u) {
      if (!std::isfinite(g[u])) continue;
      ++s.known;
      if (!std::isfinite(d[u])) {
        ++bad1;
        ++bad2;
        continue;
      }
      ++s.matched;
      const float error = std::fabs(d[u] - g[u]);
      if (error > 1.0f) ++bad1;
      if (error > 2.0f) {
        ++bad2;
        ++bad2_matched;
      }
    }
  }
  if (s.known > 0) {
    const double known = static_cast<double>(s.known);
    s.bad1_all = static_cast<double>(bad1) / known;
    s.bad2_all = static_cast<double>(bad2) / known;
    s.density = static_cast<double>(s.matched) / known;
  }
  if (s.matched > 0) {
    s.bad2_matched = static_cast<double>(bad2_matched) / static_cast<double>(s.matched);
  }
  return s;
}

cv::Mat default_sgbm_disparity(const cv::Mat& left, const cv::Mat& right, int min_disparity,
                               int num_disparities) {
  require_pair(left, right, "default_sgbm_disparity");
  require(left.type() == CV_8UC1, "default_sgbm_disparity: images must be grey (CV_8UC1)");
  require_range(min_disparity, num_disparities, "default_sgbm_disparity");
  cv::Ptr<cv::StereoSGBM> sgbm =
      cv::StereoSGBM::create(min_disparity, num_disparities, 5, 8 * 25, 32 * 25, 1, 0, 10, 100,
                             2, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat fixed;
  sgbm->compute(left, right, fixed);
  return to_float(fixed, 0, fixed.cols, min_disparity, false);
}

cv::Mat match_padded_disparity(const cv::Mat& left, const cv::Mat& right, int min_disparity,
                               int num_disparities, const StereoRefineParams& params) {
  require_pair(left, right, "match_padded_disparity");
  require_range(min_disparity, num_disparities, "match_padded_disparity");
  require(params.block_size >= 1 && params.block_size <= 11 && params.block_size % 2 == 1 &&
              params.p1_per_channel >= 0 && params.p2_per_channel > params.p1_per_channel &&
              params.uniqueness >= 0 && params.speckle_window >= 0 &&
              params.speckle_range >= 0 && params.pre_filter_cap >= 1 &&
              params.pre_filter_cap <= 63,
          "match_padded_disparity: bad StereoRefineParams matcher settings");
  const int area = params.block_size * params.block_size * left.channels();
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(
      min_disparity, num_disparities, params.block_size, params.p1_per_channel * area,
      params.p2_per_channel * area, params.disp12_max_diff, params.pre_filter_cap,
      params.uniqueness, params.speckle_window, params.speckle_range,
      cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat fixed;
  if (!params.pad_left_border) {
    sgbm->compute(left, right, fixed);
    return to_float(fixed, 0, fixed.cols, min_disparity, true);
  }
  const int pad = min_disparity + num_disparities;
  cv::Mat left_padded;
  cv::Mat right_padded;
  cv::copyMakeBorder(left, left_padded, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  cv::copyMakeBorder(right, right_padded, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  sgbm->compute(left_padded, right_padded, fixed);
  return to_float(fixed, pad, left.cols, min_disparity, true);
}

cv::Mat refine_disparity(const cv::Mat& left, const cv::Mat& right, const cv::Mat& raw_disparity,
                         const StereoRefineParams& params) {
  require_pair(left, right, "refine_disparity");
  require(raw_disparity.type() == CV_32FC1 && raw_disparity.size() == left.size(),
          "refine_disparity: disparity must be CV_32FC1 of the images' size");
  require(params.occlusion_narrower >= 0.0 && params.occlusion_wider >= 0.0 &&
              params.trim_max >= 0 && params.trim_cost >= 0.0,
          "refine_disparity: bad occlusion settings");
  cv::Mat out = raw_disparity.clone();
  if (!params.fill_occlusions) return out;
  const cv::Mat grey_left = grey_of(left);
  const cv::Mat grey_right = grey_of(right);
  const int cols = out.cols;
  const int radius = params.block_size / 2;
  for (int v = 0; v < out.rows; ++v) {
    float* row = out.ptr<float>(v);
    int u = 0;
    while (u < cols) {
      if (std::isfinite(row[u])) {
        ++u;
        continue;
      }
      const int start = u;
      while (u < cols && !std::isfinite(row[u])) ++u;
      // Run [start, end): needs valid neighbours on both sides.
      if (start == 0 || u == cols) continue;
      const double background = row[start - 1];
      // Foreground fattening: SGBM often extends the foreground a few pixels
      // over the occlusion, and those pixels match badly. Candidate edges e
      // in [u, u + trim_max]: every pixel of [u, e) has a disparity above L
      // and a window cost above trim_cost. Keep the e whose hole width best
      // fits the occlusion width row[e] - L (the smallest e on ties), if it
      // fits within the tolerances at all.
      int end = -1;
      double best_misfit = std::numeric_limits<double>::infinity();
      for (int e = u; e < cols && e - u <= params.trim_max; ++e) {
        if (!std::isfinite(row[e]) || row[e] <= background) break;
        if (e > u && !(window_cost(grey_left, grey_right, v, e - 1, row[e - 1], radius) >
                       params.trim_cost)) {
          break;
        }
        const double jump = row[e] - background;
        const double width = e - start;
        if (width < jump - params.occlusion_narrower || width > jump + params.occlusion_wider) {
          continue;
        }
        const double misfit = std::fabs(width - jump);
        if (misfit < best_misfit) {
          best_misfit = misfit;
          end = e;
        }
      }
      if (end < 0) continue;
      for (int k = start; k < end; ++k) row[k] = static_cast<float>(background);
      u = end;
    }
  }
  return out;
}

cv::Mat compute_refined_disparity(const cv::Mat& left, const cv::Mat& right,
                                  const SensorParams& sensor, const StereoRefineParams& params) {
  return refine_disparity(
      left, right,
      match_padded_disparity(left, right, sensor.min_disparity, sensor.num_disparities, params),
      params);
}

}  // namespace graspcell
