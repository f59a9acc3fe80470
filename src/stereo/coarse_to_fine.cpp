/// compute_scene_disparity: coarse to fine over the workspace window
/// (docs/sensing.md, "Coarse to fine").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <tuple>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/stereo.hpp"
#include "stereo/stripes.hpp"

namespace graspcell {

using stereo_detail::check_inputs;
using stereo_detail::for_stripes;

namespace {

/// compute_scene_disparity matches the whole window at full resolution when
/// its detail regions would cost more than this share of it.
constexpr double kMaxDetailShare = 0.6;

/// A plane in disparity space, d(u, v) = a u + b v + c (px, pixel
/// coordinates of the image it was fitted in): what a world plane is to a
/// rectified pinhole pair.
struct DisparityPlane {
  double a = 0.0, b = 0.0, c = 0.0;
  double at(double u, double v) const { return a * u + b * v + c; }
};

/// The platform top (world z = 0) in the disparity space of the rig's left
/// image scaled by `scale` (0.5: half resolution, pixel centres at
/// (u + 0.5) / scale - 0.5 of the full image). Disparity d = f b (n . r) / h
/// for the ray r = ((u - cx) / fx, (v - cy) / fy, 1), with n . p = h the
/// plane in the left camera frame.
DisparityPlane platform_plane(const CameraRig& rig, double scale) {
  const Eigen::Isometry3d X_LW = rig.X_WL.inverse();
  const Eigen::Vector3d n = X_LW.linear() * Eigen::Vector3d::UnitZ();
  const double h = n.dot(X_LW.translation());
  const double k = rig.fx * rig.baseline / h * scale;  // scaled disparity per unit of n . r
  // Full-image u = (u_s + 0.5) / scale - 0.5.
  const double ax = n.x() / rig.fx, by = n.y() / rig.fy;
  DisparityPlane p;
  p.a = k * ax / scale;
  p.b = k * by / scale;
  p.c = k * (ax * (0.5 / scale - 0.5 - rig.cx) + by * (0.5 / scale - 0.5 - rig.cy) + n.z());
  return p;
}

/// Least-squares re-fit of `plane` to the finite disparities of `d` within
/// each of `bands` (px, narrowing) of the current plane, inside `roi`:
/// the platform as matched, not as the scene file places it. A pass with
/// fewer than kMinPoints inliers keeps the plane it started from.
DisparityPlane refit_plane(const cv::Mat& d, const cv::Rect& roi, DisparityPlane plane,
                           std::initializer_list<double> bands) {
  constexpr int kMinPoints = 100;
  for (const double band : bands) {
    // Sums of 1, u, v, uu, uv, vv, d, du, dv over the inliers.
    double s1 = 0, su = 0, sv = 0, suu = 0, suv = 0, svv = 0, sd = 0, sdu = 0, sdv = 0;
    for (int v = roi.y; v < roi.y + roi.height; ++v) {
      const float* row = d.ptr<float>(v);
      const double base = plane.b * v + plane.c;
      for (int u = roi.x; u < roi.x + roi.width; ++u) {
        const double z = row[u];
        if (!(std::abs(z - (plane.a * u + base)) <= band)) continue;  // also drops +inf
        s1 += 1;
        su += u;
        sv += v;
        suu += double(u) * u;
        suv += double(u) * v;
        svv += double(v) * v;
        sd += z;
        sdu += z * u;
        sdv += z * v;
      }
    }
    if (s1 < kMinPoints) break;
    Eigen::Matrix3d A;
    A << suu, suv, su, suv, svv, sv, su, sv, s1;
    const Eigen::Vector3d rhs(sdu, sdv, sd);
    const Eigen::Vector3d x = A.ldlt().solve(rhs);
    if (!x.allFinite()) break;
    plane = {x[0], x[1], x[2]};
  }
  return plane;
}

/// SGBM's work on `r` searching `band` disparities (px^2): its pixels and the
/// `band` unmatched columns compute_disparity pads it with on the left.
double match_cost(const cv::Rect& r, int band) {
  return static_cast<double>(r.width + band) * r.height;
}

/// Merges, greedily, the two rectangles whose bounding box saves most
/// match_cost over matching them apart, until no merge saves any; rectangles
/// that stay apart may overlap (compute_scene_disparity takes each pixel from
/// the one it lies deepest in).
void merge_regions(std::vector<cv::Rect>& boxes, int band) {
  for (;;) {
    double best_saving = -1.0;  // merging at no cost is one SGBM call fewer
    std::size_t best_i = 0, best_j = 0;
    for (std::size_t i = 0; i < boxes.size(); ++i)
      for (std::size_t j = i + 1; j < boxes.size(); ++j) {
        const double saving =
            match_cost(boxes[i], band) + match_cost(boxes[j], band) - match_cost(boxes[i] | boxes[j], band);
        if (saving > best_saving) {
          best_saving = saving;
          best_i = i;
          best_j = j;
        }
      }
    if (best_saving < 0.0) return;
    boxes[best_i] |= boxes[best_j];
    boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(best_j));
  }
}

/// The full-resolution rectangles (inside `roi`) around what rises above the
/// platform by more than `height` (m) in the half-resolution disparity
/// `coarse`, each grown by `margin` (px): the parts of the view matched at
/// full resolution. `coarse_left`: the half-size left image; `coarse_fb`:
/// f b at half size (px m); `band`: the window's disparity band (px), which
/// the merge costs rectangles by.
/// Rectangles are merged where one costs SGBM less than two (merge_regions),
/// and sorted by row, then column.
std::vector<cv::Rect> detail_regions(const cv::Mat& coarse, const cv::Mat& coarse_left, const cv::Rect& coarse_roi,
                                     const DisparityPlane& plane, double coarse_fb, double height, int margin,
                                     const cv::Rect& roi, int band) {
  // (grey levels / px)^2, 5x5 mean: below, the left image holds only sensor
  // noise (the dark background beyond the platform), and SGBM's matches
  // there are noise too.
  constexpr double kMinTexture = 1.0;
  cv::Mat grey, gradient;
  if (coarse_left.channels() == 3) cv::cvtColor(coarse_left(coarse_roi), grey, cv::COLOR_BGR2GRAY);
  else grey = coarse_left(coarse_roi);
  cv::Sobel(grey, gradient, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::boxFilter(gradient.mul(gradient), gradient, -1, cv::Size(5, 5));
  cv::Mat filled = coarse(coarse_roi).clone();
  // A pixel without a disparity reads as lying below the platform: no texture
  // (the background beyond the platform) is no object.
  filled.setTo(0.0f, filled == std::numeric_limits<float>::infinity());
  cv::medianBlur(filled, filled, 5);
  cv::Mat raised(filled.size(), CV_8U);
  for (int v = 0; v < filled.rows; ++v) {
    const float* f = filled.ptr<float>(v);
    const float* g = gradient.ptr<float>(v);
    std::uint8_t* r = raised.ptr<std::uint8_t>(v);
    for (int u = 0; u < filled.cols; ++u) {
      const double base = plane.at(u + coarse_roi.x, v + coarse_roi.y);
      // d = f b / z, so a rise dz raises d by d^2 dz / (f b).
      r[u] = g[u] >= kMinTexture && f[u] - base > base * base * height / coarse_fb ? 255 : 0;
    }
  }
  const cv::Mat cross = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::morphologyEx(raised, raised, cv::MORPH_OPEN, cross);
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(raised, labels, stats, centroids, 8, CV_32S);
  std::vector<cv::Rect> boxes;
  for (int i = 1; i < count; ++i) {
    const cv::Rect c(stats.at<int>(i, cv::CC_STAT_LEFT) + coarse_roi.x, stats.at<int>(i, cv::CC_STAT_TOP) + coarse_roi.y,
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const cv::Rect full(cv::Point(2 * c.x - margin, 2 * c.y - margin),
                        cv::Point(2 * (c.x + c.width) + margin, 2 * (c.y + c.height) + margin));
    const cv::Rect clipped = full & roi;
    if (clipped.area() > 0) boxes.push_back(clipped);
  }
  merge_regions(boxes, band);
  std::sort(boxes.begin(), boxes.end(),
            [](const cv::Rect& p, const cv::Rect& q) { return std::tie(p.y, p.x) < std::tie(q.y, q.x); });
  return boxes;
}

/// The window compute_scene_disparity matches the full-resolution region
/// `r` in: its disparities those the half-resolution `coarse` holds under it
/// (doubled), kDetailSlack px more at each end, widened to a multiple of 16
/// inside `window`'s band.
WorkspaceWindow detail_window(const cv::Mat& coarse, const cv::Rect& r, const WorkspaceWindow& window) {
  // px: a full-resolution disparity may lie this far beyond the doubled
  // coarse ones (half-resolution matches blur small steps and thin tops).
  constexpr int kDetailSlack = 4;
  const cv::Rect under = cv::Rect(cv::Point(r.x / 2, r.y / 2), cv::Point((r.x + r.width + 1) / 2, (r.y + r.height + 1) / 2)) &
                         cv::Rect(0, 0, coarse.cols, coarse.rows);
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (int v = under.y; v < under.y + under.height; ++v) {
    const float* c = coarse.ptr<float>(v);
    for (int u = under.x; u < under.x + under.width; ++u) {
      if (!std::isfinite(c[u])) continue;
      lo = std::min(lo, c[u]);
      hi = std::max(hi, c[u]);
    }
  }
  WorkspaceWindow detail = window;
  detail.roi = r;
  if (!(hi >= lo)) return detail;
  const int window_end = window.min_disparity + window.num_disparities;
  const int first = std::max(window.min_disparity, static_cast<int>(std::floor(2.0f * lo)) - kDetailSlack);
  const int end = std::min(window_end, static_cast<int>(std::ceil(2.0f * hi)) + kDetailSlack + 1);
  detail.num_disparities = std::min(window.num_disparities, (std::max(end - first, 1) + 15) / 16 * 16);
  // The rounding's spare disparities split between both ends, inside the window.
  const int spare = detail.num_disparities - (end - first);
  detail.min_disparity = std::clamp(first - spare / 2, window.min_disparity, window_end - detail.num_disparities);
  return detail;
}

/// The regions of `detail` (each its ROI and band) dealt to `threads` threads
/// by match_cost, largest first, each to the least loaded: the shares to
/// match side by side, each region on one thread. Empty (match them one
/// after another, each on all threads) for one thread or one region, or when
/// the most loaded thread would carry more than kMaxShare of the work:
/// OpenCV's own split of one region over 2 threads runs it about 1.5 times
/// as fast as one thread does, so side by side pays only below 1 / 1.5.
std::vector<std::vector<std::size_t>> side_by_side(const std::vector<WorkspaceWindow>& detail, int threads) {
  constexpr double kMaxShare = 0.6;
  if (threads < 2 || detail.size() < 2) return {};
  std::vector<std::size_t> order(detail.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto cost = [&](std::size_t i) { return match_cost(detail[i].roi, detail[i].num_disparities); };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
  const std::size_t n = std::min(static_cast<std::size_t>(threads), detail.size());
  std::vector<std::vector<std::size_t>> shares(n);
  std::vector<double> load(n, 0.0);
  double total = 0.0;
  for (const std::size_t i : order) {
    const std::size_t t = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shares[t].push_back(i);
    load[t] += cost(i);
    total += cost(i);
  }
  if (*std::max_element(load.begin(), load.end()) > kMaxShare * total) return {};
  return shares;
}

/// Step 1 of the coarse-to-fine match: the whole window at half resolution.
struct CoarseMatch {
  cv::Mat left;            ///< the left image at half resolution (grey)
  WorkspaceWindow window;  ///< the window at half resolution
  cv::Mat disparity;       ///< CV_32F half-resolution disparities (px of the half image)
};

/// Matches the whole window at half resolution (a quarter of the pixels,
/// half the disparities), with a half-size sub-pixel window and no trim.
CoarseMatch coarse_match(const cv::Mat& left, const cv::Mat& right, const SensorParams& sensor,
                         const WorkspaceWindow& window) {
  CoarseMatch m;
  cv::Mat small_right;
  cv::resize(left, m.left, cv::Size(left.cols / 2, left.rows / 2), 0, 0, cv::INTER_AREA);
  cv::resize(right, small_right, m.left.size(), 0, 0, cv::INTER_AREA);
  // On grey levels: a third less SGBM work per pixel, and over 100 scenes
  // per set the same object and platform figures (docs/sensing.md).
  if (m.left.channels() == 3) {
    cv::cvtColor(m.left, m.left, cv::COLOR_BGR2GRAY);
    cv::cvtColor(small_right, small_right, cv::COLOR_BGR2GRAY);
  }
  SensorParams coarse = sensor;
  coarse.subpixel_window = sensor.subpixel_window > 0 ? (sensor.subpixel_window / 2) | 1 : 0;
  coarse.edge_trim = 0;
  coarse.max_hole_fill = sensor.max_hole_fill / 2;
  coarse.speckle_window = sensor.speckle_window / 4;
  m.window.roi = cv::Rect(cv::Point(window.roi.x / 2, window.roi.y / 2),
                          cv::Point((window.roi.x + window.roi.width + 1) / 2,
                                    (window.roi.y + window.roi.height + 1) / 2)) &
                 cv::Rect(0, 0, m.left.cols, m.left.rows);
  // The window's band, halved (its pixel of slack at each end is not needed
  // to tell what rises).
  m.window.min_disparity = window.min_disparity / 2;
  m.window.num_disparities = (window.num_disparities / 2 + 15) / 16 * 16;
  m.disparity = compute_disparity(m.left, small_right, coarse, m.window);
  return m;
}

/// A full-resolution disparity image of `size`: the coarse disparities,
/// doubled, inside the window's roi; +inf elsewhere.
cv::Mat upsampled(const cv::Mat& coarse_disparity, const WorkspaceWindow& window, cv::Size size) {
  cv::Mat disparity(size, CV_32F, cv::Scalar(std::numeric_limits<float>::infinity()));
  for_stripes(window.roi.height, [&](int begin, int end) {
    for (int v = window.roi.y + begin; v < window.roi.y + end; ++v) {
      const float* c = coarse_disparity.ptr<float>(std::min(v / 2, coarse_disparity.rows - 1));
      float* d = disparity.ptr<float>(v);
      for (int u = window.roi.x; u < window.roi.x + window.roi.width; ++u)
        d[u] = 2.0f * c[std::min(u / 2, coarse_disparity.cols - 1)];
    }
  });
  return disparity;
}

/// Each region's full-resolution match in its window `detail[i]`, its own
/// pixels only; regions share the threads side by side when they balance.
std::vector<cv::Mat> match_regions(const cv::Mat& left, const cv::Mat& right, const SensorParams& sensor,
                                   const std::vector<cv::Rect>& regions, const std::vector<WorkspaceWindow>& detail) {
  std::vector<cv::Mat> fine(regions.size());
  const auto match_region = [&](std::size_t i) {
    fine[i] = compute_disparity(left, right, sensor, detail[i])(regions[i]).clone();
  };
  const std::vector<std::vector<std::size_t>> shares = side_by_side(detail, cv::getNumThreads());
  if (shares.empty()) {
    for (std::size_t i = 0; i < regions.size(); ++i) match_region(i);
  } else {
    // Each thread matches its share one region after another (OpenCV runs
    // the parallel loops inside a parallel loop in turn: the same results).
    cv::parallel_for_(cv::Range(0, static_cast<int>(shares.size())), [&](const cv::Range& range) {
      for (int t = range.start; t < range.end; ++t)
        for (const std::size_t i : shares[static_cast<std::size_t>(t)]) match_region(i);
    }, static_cast<double>(shares.size()));
  }
  return fine;
}

/// Writes each region's match into `disparity`; where regions overlap, a
/// pixel takes the match of the one it lies deepest in (farthest from its
/// sides, where SGBM's paths start).
void paste_regions(const std::vector<cv::Rect>& regions, const std::vector<cv::Mat>& fine, cv::Mat& disparity) {
  cv::Mat depth_in(disparity.size(), CV_32S, cv::Scalar(-1));  // px, inside the region a pixel's match came from
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const cv::Rect& r = regions[i];
    for_stripes(r.height, [&](int begin, int end) {
      for (int v = r.y + begin; v < r.y + end; ++v) {
        const float* f = fine[i].ptr<float>(v - r.y);
        float* d = disparity.ptr<float>(v);
        std::int32_t* deepest = depth_in.ptr<std::int32_t>(v);
        const int from_rows = std::min(v - r.y, r.y + r.height - 1 - v);
        for (int u = r.x; u < r.x + r.width; ++u) {
          const int depth = std::min({from_rows, u - r.x, r.x + r.width - 1 - u});
          if (depth > deepest[u]) {
            deepest[u] = depth;
            d[u] = f[u - r.x];
          }
        }
      }
    });
  }
}

}  // namespace

cv::Mat compute_scene_disparity(const cv::Mat& left, const cv::Mat& right, const Scene& scene) {
  const SensorParams& sensor = scene.sensor;
  const WorkspaceWindow window = workspace_window(scene.rig, scene.platform, sensor, scene.model.workspace_margin);
  if (!(sensor.detail_height > 0.0)) return compute_disparity(left, right, sensor, window);
  check_inputs(left, right, sensor);
  // 1. The whole window at half resolution.
  const CoarseMatch coarse = coarse_match(left, right, sensor, window);
  // 2. The platform as matched, and the rectangles around what rises above it.
  const DisparityPlane plane = refit_plane(coarse.disparity, coarse.window.roi, platform_plane(scene.rig, 0.5),
                                           {1.0, 0.5, 0.25});
  const std::vector<cv::Rect> regions =
      detail_regions(coarse.disparity, coarse.left, coarse.window.roi, plane, 0.5 * scene.rig.fx * scene.rig.baseline,
                     sensor.detail_height, sensor.detail_margin, window.roi, window.num_disparities);
  double detail_cost = 0.0;
  for (const cv::Rect& r : regions) detail_cost += match_cost(r, window.num_disparities);
  if (detail_cost > kMaxDetailShare * match_cost(window.roi, window.num_disparities))
    return compute_disparity(left, right, sensor, window);
  // 3. Full resolution inside the regions, the coarse disparities (doubled)
  //    elsewhere in the window.
  cv::Mat disparity = upsampled(coarse.disparity, window, left.size());
  std::vector<WorkspaceWindow> detail(regions.size());
  for (std::size_t i = 0; i < regions.size(); ++i) detail[i] = detail_window(coarse.disparity, regions[i], window);
  paste_regions(regions, match_regions(left, right, sensor, regions, detail), disparity);
  return disparity;
}

}  // namespace graspcell
