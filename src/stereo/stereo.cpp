#include "stereo/stereo.hpp"

#include "stereo/fattening.hpp"
#include "stereo/stripes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace graspcell {

using stereo_detail::check_inputs;
using stereo_detail::for_stripes;
using stereo_detail::kStripe;

namespace {

void require(bool condition, const std::string& message) {
  if (!condition) throw std::invalid_argument(message);
}


/// The images refine_subpixel matches: the left grey levels in the ROI and
/// the right ones in the ROI's rows (and one row each side, which
/// trim_fattening's window reaches) at full width (the warp reaches left of
/// the ROI). They do not depend on the disparity, so they are made beside
/// SGBM's speckle filter.
struct RefineImages {
  cv::Mat grey_left;   ///< CV_32F, ROI-sized
  cv::Mat grey_right;  ///< CV_32F, rows right_row0.. of the right image, full width
  int right_row0 = 0;  ///< right-image row of grey_right's first row
};

RefineImages refine_images(const cv::Mat& left, const cv::Mat& right, const cv::Rect& roi) {
  RefineImages out;
  out.right_row0 = std::max(0, roi.y - 1);
  const cv::Mat right_rows = right.rowRange(out.right_row0, std::min(right.rows, roi.y + roi.height + 1));
  cv::Mat grey_right;
  if (left.channels() == 3) {
    cv::cvtColor(left(roi), out.grey_left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(right_rows, grey_right, cv::COLOR_BGR2GRAY);
  } else {
    out.grey_left = left(roi);
    grey_right = right_rows;
  }
  out.grey_left.convertTo(out.grey_left, CV_32F);
  grey_right.convertTo(out.grey_right, CV_32F);
  return out;
}

/// Lanczos-3 interpolation weights along a row: for a sample at x = i + t
/// (t in [0, 1)), tap k (i - 2 + k, k = 0..5) has weight value[k] and
/// derivative weight slope[k] (d/dx of the interpolant), normalised so that
/// a constant row interpolates to itself with zero slope. Tabulated at
/// 1/kSteps px (0.0005 px at most from the exact position).
class LanczosTable {
 public:
  static constexpr int kTaps = 6;
  static constexpr int kSteps = 1024;
  struct Weights {
    std::array<float, kTaps> value;
    std::array<float, kTaps> slope;
  };

  LanczosTable() : rows_(kSteps + 1) {
    constexpr double a = 3.0, pi = 3.14159265358979323846;
    for (int j = 0; j <= kSteps; ++j) {
      const double t = static_cast<double>(j) / kSteps;
      std::array<double, kTaps> w{}, dw{};
      double sum = 0.0, dsum = 0.0;
      for (int k = 0; k < kTaps; ++k) {
        const double s = t - (k - 2);  // distance from tap to sample, |s| < 3
        if (std::abs(s) < 1e-9) {
          w[k] = 1.0;
          dw[k] = 0.0;
        } else {
          const double x = pi * s, y = x / a;
          w[k] = a * std::sin(x) * std::sin(y) / (x * x);
          dw[k] = pi * (a * std::cos(x) * std::sin(y) + std::sin(x) * std::cos(y)) / (x * x) -
                  2.0 * pi * a * std::sin(x) * std::sin(y) / (x * x * x);
        }
        sum += w[k];
        dsum += dw[k];
      }
      for (int k = 0; k < kTaps; ++k) {
        rows_[j].value[k] = static_cast<float>(w[k] / sum);
        rows_[j].slope[k] = static_cast<float>((dw[k] - w[k] * dsum / sum) / sum);
      }
    }
  }
  const Weights& at(float t) const { return rows_[static_cast<int>(t * kSteps + 0.5f)]; }

 private:
  std::vector<Weights> rows_;
};

/// Grey level and x gradient (grey levels / px) of row `row` (`width`
/// values) at x, Lanczos-3 interpolated, the row's ends replicated.
cv::Vec2f sample_row(const float* row, int width, float x, const LanczosTable& table) {
  const float fi = std::floor(x);
  const int i = static_cast<int>(fi) - 2;
  const LanczosTable::Weights& w = table.at(x - fi);
  float value = 0.0f, slope = 0.0f;
  if (i >= 0 && i + LanczosTable::kTaps <= width) {
    for (int k = 0; k < LanczosTable::kTaps; ++k) {
      value += w.value[k] * row[i + k];
      slope += w.slope[k] * row[i + k];
    }
  } else {
    for (int k = 0; k < LanczosTable::kTaps; ++k) {
      const float r = row[std::clamp(i + k, 0, width - 1)];
      value += w.value[k] * r;
      slope += w.slope[k] * r;
    }
  }
  return {value, slope};
}

// Limits of the sub-pixel re-fit (refine_subpixel).
// px: where SGBM matched, its sub-pixel error is under ~0.25 px (pixel
// locking); larger steps come from windows whose residuals disagree.
constexpr float kMaxStep = 0.3f;
constexpr float kMaxSpread = 2.0f;  // px, standard deviation of SGBM's disparities around a pixel
constexpr int kSpreadWindow = 5;    // px, the neighbourhood of that deviation
constexpr float kMaxBaseOffset = 0.1f;  // px, |d - m| up to which the box's mean is the base
// (grey levels / px)^2 summed over the small box: from here on its own
// texture is enough (1000 / 2500 / 5000 / 20000 measured, docs/sensing.md).
constexpr float kSmallWindowEnergy = 2500.0f;
// (grey levels / px)^2 per pixel of the large box, where the small one is
// short of kSmallWindowEnergy: below, the window has no texture.
constexpr float kMinMeanSquaredGradient = 1.0f;
// (grey levels / px)^2: a pixel's weight G^2 in the box's sums stops
// growing here. A silhouette's intensity step (G^2 up to 1e4-1e5) would
// otherwise outweigh the texture of the whole box (about 150 per pixel),
// and its mismatched pixels set the step of every box that reaches it
// (300 / 400 / 600 measured, docs/sensing.md, "Gradient cap").
constexpr float kMaxSquaredGradient = 300.0f;

/// Per-pixel terms of the re-fit over `roi`, zero where the disparity is not
/// finite or warps off the right image: `sums` (CV_32FC4) G e, G^2, G^2 d,
/// 0, each scaled down past kMaxSquaredGradient; `spread` (CV_32FC3) d, d^2, 1.
void refit_terms(const RefineImages& images, const cv::Rect& roi, const cv::Mat& disparity, cv::Mat& sums,
                 cv::Mat& spread) {
  static const LanczosTable table;
  const cv::Mat d_roi = disparity(roi);
  sums.create(roi.size(), CV_32FC4);
  spread.create(roi.size(), CV_32FC3);
  for_stripes(roi.height, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const float* d = d_roi.ptr<float>(v);
      const float* l = images.grey_left.ptr<float>(v);
      const float* right_row = images.grey_right.ptr<float>(roi.y + v - images.right_row0);
      cv::Vec4f* out = sums.ptr<cv::Vec4f>(v);
      cv::Vec3f* moments = spread.ptr<cv::Vec3f>(v);
      for (int u = 0; u < roi.width; ++u) {
        const float x = static_cast<float>(roi.x + u) - d[u];
        if (!(std::isfinite(d[u]) && x >= 1.0f)) {
          out[u] = cv::Vec4f(0.0f, 0.0f, 0.0f, 0.0f);
          moments[u] = cv::Vec3f(0.0f, 0.0f, 0.0f);
          continue;
        }
        const cv::Vec2f w = sample_row(right_row, images.grey_right.cols, x, table);
        const float g = w[1];
        const float weight = g * g > kMaxSquaredGradient ? kMaxSquaredGradient / (g * g) : 1.0f;
        out[u] = cv::Vec4f(weight * g * (l[u] - w[0]), weight * g * g, weight * g * g * d[u], 0.0f);
        moments[u] = cv::Vec3f(d[u], d[u] * d[u], 1.0f);
      }
    }
  });
}

/// Applies the Gauss-Newton step of each ROI pixel from its box sums: the
/// small box's where it has the texture, else the large one's; `moments`
/// are the spread window's sums of d, d^2 and 1.
void apply_steps(const cv::Mat& small_sums, const cv::Mat& large_sums, const cv::Mat& moment_sums,
                 float min_large_energy, const cv::Rect& roi, cv::Mat& disparity) {
  for_stripes(roi.height, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      float* d = disparity.ptr<float>(roi.y + v) + roi.x;
      const cv::Vec4f* large_sum = large_sums.ptr<cv::Vec4f>(v);
      const cv::Vec4f* small_sum = small_sums.ptr<cv::Vec4f>(v);
      const cv::Vec3f* moments = moment_sums.ptr<cv::Vec3f>(v);
      for (int u = 0; u < roi.width; ++u) {
        const bool small = small_sum[u][1] >= kSmallWindowEnergy;
        const cv::Vec4f& sum = small ? small_sum[u] : large_sum[u];
        if (!std::isfinite(d[u]) || (!small && sum[1] < min_large_energy) || moments[u][2] < 1.0f) continue;
        // Broken neighbourhoods (an occlusion edge): the window's residuals
        // disagree there, so the SGBM value is kept.
        const float mean = moments[u][0] / moments[u][2];
        if (moments[u][1] / moments[u][2] - mean * mean > kMaxSpread * kMaxSpread) continue;
        // L - R(u - d) = e and R(u - d - delta) ~ R(u - d) - G delta.
        const float step = -sum[0] / sum[1];
        if (std::abs(step) > kMaxStep) continue;
        const float base = sum[2] / sum[1];
        d[u] = (std::abs(d[u] - base) <= kMaxBaseOffset ? base : d[u]) + step;
      }
    }
  });
}

/// One Gauss-Newton step of the grey-level match L(u, v) = R(u - d - delta, v)
/// per pixel, summed over a box: the (window / 2) | 1 box where its texture
/// (sum of G^2) reaches kSmallWindowEnergy, else the window x window one
/// (fine detail where the texture allows, steadiness where it is faint).
/// Each box pixel is warped by its own disparity (Lanczos-3 along the row,
/// which, unlike bicubic, has next to no phase error at fractional shifts),
/// so box filters give every pixel's sums. delta = -sum(G e) / sum(G^2) with
/// e = L - R_warped and G the interpolant's x gradient, each pixel's terms
/// scaled down where G^2 exceeds kMaxSquaredGradient (an intensity edge).
/// SGBM's parabola over its aggregated cost pulls sub-pixel values towards
/// whole pixels (pixel locking); this re-fit on the images does not. The
/// step corrects the box's G^2-weighted mean disparity m, so a pixel within
/// kMaxBaseOffset of m takes m + delta (what the box says, without SGBM's
/// per-pixel scatter) and any other (an edge, a crease) its own d + delta.
/// Pixels whose 5x5 SGBM disparities spread by more than kMaxSpread (a
/// broken neighbourhood) and updates over kMaxStep are left alone. Only
/// `roi` (left-image px) may hold finite disparities: the sums are zero
/// outside it, so zero-padded box filters over the ROI alone give the same
/// sums as over the whole image.
void refine_subpixel(const RefineImages& images, int window, const cv::Rect& roi, cv::Mat& disparity) {
  const float min_large_energy = kMinMeanSquaredGradient * static_cast<float>(window * window);
  cv::Mat sums, spread;
  refit_terms(images, roi, disparity, sums, spread);
  // The three box filters side by side (each one a single call: their
  // running sums are as over the whole image).
  const int small_window = (window / 2) | 1;
  cv::Mat small_sums, large_sums;
  cv::parallel_for_(cv::Range(0, 3), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      const cv::Mat& in = i == 2 ? spread : sums;
      cv::Mat& out = i == 0 ? small_sums : i == 1 ? large_sums : spread;
      const int size = i == 0 ? small_window : i == 1 ? window : kSpreadWindow;
      cv::boxFilter(in, out, -1, cv::Size(size, size), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
    }
  });
  apply_steps(small_sums, large_sums, spread, min_large_energy, roi, disparity);
}

/// 5x5 median of the valid disparities, kept where it is within half a pixel
/// of the pixel's own value (edges stay where they are). Averages the
/// per-pixel noise of the re-fit. Only `roi` may hold finite values: the
/// median runs over the ROI and its 2 px border (clipped to the image, where
/// it replicates as over the whole image), in stripes of rows with their
/// 2 px halo (a median is exact, so the cut changes nothing).
void median_smooth(const cv::Rect& roi, cv::Mat& disparity) {
  constexpr float kMaxChange = 0.5f;  // px
  constexpr int kRadius = 2;          // px, of the 5x5 median
  const float inf = std::numeric_limits<float>::infinity();
  const cv::Rect area = (roi + cv::Size(2 * kRadius, 2 * kRadius) - cv::Point(kRadius, kRadius)) &
                        cv::Rect(0, 0, disparity.cols, disparity.rows);
  cv::Mat zeroed(area.size(), CV_32F);
  for_stripes(area.height, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const float* d = disparity.ptr<float>(area.y + v) + area.x;
      float* z = zeroed.ptr<float>(v);
      for (int u = 0; u < area.width; ++u) z[u] = d[u] == inf ? 0.0f : d[u];
    }
  });
  // ROI pixel (u, v) is area pixel (left + u, top + v).
  const int top = roi.y - area.y, left = roi.x - area.x;
  for_stripes(roi.height, [&](int begin, int end) {
    const int first = std::max(0, top + begin - kRadius), last = std::min(area.height, top + end + kRadius);
    cv::Mat median;
    cv::medianBlur(zeroed.rowRange(first, last), median, 2 * kRadius + 1);
    for (int v = begin; v < end; ++v) {
      float* d = disparity.ptr<float>(roi.y + v) + roi.x;
      const float* m = median.ptr<float>(top + v - first) + left;
      for (int u = 0; u < roi.width; ++u)
        if (std::isfinite(d[u]) && std::abs(m[u] - d[u]) < kMaxChange) d[u] = m[u];
    }
  });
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

/// Rows, then columns. Only `roi` may hold finite values: a run that reaches
/// its edge reaches the image's (all +inf beyond) and is left, as over the
/// whole image.
void fill_holes(const cv::Rect& roi, int max_run, cv::Mat& disparity) {
  const std::ptrdiff_t step = static_cast<std::ptrdiff_t>(disparity.step1());
  float* data = disparity.ptr<float>(roi.y) + roi.x;
  for_stripes(roi.height, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) fill_line(data + v * step, roi.width, 1, max_run, true);
  });
  for_stripes(roi.width, [&](int begin, int end) {
    for (int u = begin; u < end; ++u) fill_line(data + u, roi.height, step, max_run, false);
  });
}


/// OpenCV's x16 fixed point at `fixed`'s columns [x0, x0 + out.cols) into
/// `out` (px, + `offset`); its invalid marker, and any match at u - d < 0
/// (into the padding; u = `u0` + column of out), become +inf.
void to_pixels(const cv::Mat& fixed, int x0, int min_fixed, float offset, int u0, cv::Mat out) {
  const float inf = std::numeric_limits<float>::infinity();
  for_stripes(out.rows, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const std::int16_t* in = fixed.ptr<std::int16_t>(v) + x0;
      float* o = out.ptr<float>(v);
      for (int u = 0; u < out.cols; ++u) {
        const float d = static_cast<float>(in[u]) / cv::StereoMatcher::DISP_SCALE + offset;
        o[u] = (in[u] < min_fixed || d > static_cast<float>(u0 + u)) ? inf : d;
      }
    }
  });
}

/// The sensor's StereoSGBM with no speckle filter (window 0): match() runs it.
cv::Ptr<cv::StereoSGBM> make_sgbm(const SensorParams& params, int channels, int min_disparity, int num_disparities) {
  const int block_area = params.block_size * params.block_size;
  return cv::StereoSGBM::create(min_disparity, num_disparities, params.block_size,
                                params.p1_per_channel * channels * block_area,
                                params.p2_per_channel * channels * block_area, params.disp12_max_diff,
                                params.pre_filter_cap, params.uniqueness, 0, 0, cv::StereoSGBM::MODE_SGBM_3WAY);
}

/// The sensor's SGBM on (left_in, right_in) into `fixed` (OpenCV's x16 fixed
/// point, invalid (min_disparity - 1) * 16). make_sgbm leaves out the last
/// step of StereoSGBM::compute, its speckle filter; it runs here beside
/// refine_images of (left, right, roi) when the sensor re-fits sub-pixel
/// values or trims fattening (their result is returned, else empty images).
RefineImages match(const cv::Mat& left_in, const cv::Mat& right_in, int min_disparity, int num_disparities,
                   const cv::Mat& left, const cv::Mat& right, const cv::Rect& roi, const SensorParams& params,
                   cv::Mat& fixed) {
  make_sgbm(params, left.channels(), min_disparity, num_disparities)->compute(left_in, right_in, fixed);
  RefineImages images;
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      if (i == 0 && params.speckle_window > 0) {
        cv::filterSpeckles(fixed, (min_disparity - 1) * cv::StereoMatcher::DISP_SCALE, params.speckle_window,
                           cv::StereoMatcher::DISP_SCALE * params.speckle_range);
      } else if (i == 1 && (params.subpixel_window > 0 || params.edge_trim > 0)) {
        images = refine_images(left, right, roi);
      }
    }
  });
  return images;
}

/// `roi`: the left-image pixels that may hold finite disparities (+inf elsewhere).
void post_process(const RefineImages& images, const SensorParams& params, const cv::Rect& roi,
                  cv::Mat& disparity) {
  if (params.subpixel_window > 0) {
    refine_subpixel(images, params.subpixel_window, roi, disparity);
    median_smooth(roi, disparity);
  }
  if (params.max_hole_fill > 0) fill_holes(roi, params.max_hole_fill, disparity);
  if (params.edge_trim > 0) {
    cv::Mat in_roi = disparity(roi);
    stereo_detail::trim_fattening(images.grey_left, images.grey_right, cv::Point(roi.x, roi.y - images.right_row0),
                                  params.edge_trim, in_roi);
  }
}

}  // namespace

namespace stereo_detail {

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

}  // namespace stereo_detail

cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const SensorParams& params) {
  check_inputs(left, right, params);
  cv::Mat fixed_point;
  const cv::Rect all(0, 0, left.cols, left.rows);
  const RefineImages images =
      match(left, right, params.min_disparity, params.num_disparities, left, right, all, params, fixed_point);
  // OpenCV marks invalid pixels with (min_disparity - 1) * 16 and matches
  // only columns u >= min_disparity + num_disparities, so no d exceeds u.
  cv::Mat disparity(fixed_point.size(), CV_32F);
  to_pixels(fixed_point, 0, params.min_disparity * cv::StereoMatcher::DISP_SCALE, 0.0f, 0, disparity);
  post_process(images, params, all, disparity);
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
  const RefineImages images = match(left_in, right_in, 0, n, left, right, roi, params, fixed_point);
  cv::Mat disparity(left.size(), CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  to_pixels(fixed_point, n, 0, static_cast<float>(m), roi.x, disparity(roi));
  post_process(images, params, roi, disparity);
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

  // One partial cloud per stripe of rows, joined in row order.
  std::vector<PointCloud> parts(static_cast<std::size_t>((disparity.rows + kStripe - 1) / kStripe));
  for_stripes(disparity.rows, [&](int begin, int end) {
    PointCloud& part = parts[static_cast<std::size_t>(begin / kStripe)];
    const std::size_t most = static_cast<std::size_t>(end - begin) * static_cast<std::size_t>(disparity.cols);
    part.points_W.reserve(most);
    part.pixel.reserve(most);
    if (with_colour) part.rgb.reserve(most);
    for (int v = begin; v < end; ++v) {
      const float* d_row = disparity.ptr<float>(v);
      for (int u = 0; u < disparity.cols; ++u) {
        const double d = d_row[u];
        if (!std::isfinite(d) || d <= 0.0) continue;
        const double z = fb / d;
        if (z < rig.near || z > rig.far) continue;
        const Eigen::Vector3d p_L((u - rig.cx) * z / rig.fx, (v - rig.cy) * z / rig.fy, z);
        part.points_W.push_back((R_WL * p_L + p_WLo).cast<float>());
        part.pixel.push_back(v * disparity.cols + u);
        if (with_colour) {
          const cv::Vec3b bgr = left.at<cv::Vec3b>(v, u);
          part.rgb.emplace_back(bgr[2], bgr[1], bgr[0]);
        }
      }
    }
  });
  std::vector<std::size_t> first(parts.size() + 1, 0);  // the cloud index of each part's first point
  for (std::size_t i = 0; i < parts.size(); ++i) first[i + 1] = first[i] + parts[i].points_W.size();
  PointCloud cloud;
  cloud.points_W.resize(first.back());
  cloud.pixel.resize(first.back());
  if (with_colour) cloud.rgb.resize(first.back());
  cv::parallel_for_(cv::Range(0, static_cast<int>(parts.size())), [&](const cv::Range& r) {
    for (int i = r.start; i < r.end; ++i) {
      const PointCloud& part = parts[static_cast<std::size_t>(i)];
      const std::size_t at = first[static_cast<std::size_t>(i)];
      std::copy(part.points_W.begin(), part.points_W.end(), cloud.points_W.begin() + static_cast<std::ptrdiff_t>(at));
      std::copy(part.pixel.begin(), part.pixel.end(), cloud.pixel.begin() + static_cast<std::ptrdiff_t>(at));
      if (with_colour) std::copy(part.rgb.begin(), part.rgb.end(), cloud.rgb.begin() + static_cast<std::ptrdiff_t>(at));
    }
  });
  return cloud;
}

cv::Mat depth_from_disparity(const cv::Mat& disparity, const CameraRig& rig) {
  require(disparity.type() == CV_32F, "depth_from_disparity: disparity must be CV_32F");
  const double fb = rig.fx * rig.baseline;
  const float inf = std::numeric_limits<float>::infinity();
  cv::Mat depth(disparity.size(), CV_32F);
  for_stripes(disparity.rows, [&](int begin, int end) {
    for (int v = begin; v < end; ++v) {
      const float* in = disparity.ptr<float>(v);
      float* out = depth.ptr<float>(v);
      for (int u = 0; u < disparity.cols; ++u) {
        const double d = in[u];
        out[u] = (std::isfinite(d) && d > 0.0) ? static_cast<float>(fb / d) : inf;
      }
    }
  });
  return depth;
}

}  // namespace graspcell
