#include "evaluate/sensing_report.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "render/render.hpp"

namespace graspcell {
using nlohmann::json;

namespace {

/// The q-quantile (q in [0, 1]) of sorted, non-empty values: the element at
/// q (n - 1), rounded down.
double quantile(const std::vector<float>& sorted, double q) {
  return sorted[static_cast<size_t>(q * static_cast<double>(sorted.size() - 1))];
}

/// part / whole, 0 when whole is 0.
double share(double part, double whole) { return whole > 0.0 ? part / whole : 0.0; }

json error_stats(std::vector<float>& errors, long truth_pixels) {
  json j;
  j["truth_pixels"] = truth_pixels;
  j["matched_pixels"] = errors.size();
  j["density"] = share(static_cast<double>(errors.size()), static_cast<double>(truth_pixels));
  if (errors.empty()) {
    j["valid_fraction"] = j["density"];
    j["median_abs_mm"] = nullptr;
    j["percentiles_abs_mm"] = nullptr;
    j["median_abs_error_m"] = nullptr;
    j["p95_abs_error_m"] = nullptr;
    j["within_5mm"] = 0.0;
    return j;
  }
  std::sort(errors.begin(), errors.end());
  const auto at = [&](double q) { return quantile(errors, q); };
  j["valid_fraction"] = j["density"];
  j["median_abs_mm"] = 1000.0 * at(0.5);
  j["percentiles_abs_mm"] = {{"p50", 1000.0 * at(0.5)}, {"p75", 1000.0 * at(0.75)}, {"p90", 1000.0 * at(0.9)},
                             {"p95", 1000.0 * at(0.95)}, {"p99", 1000.0 * at(0.99)}};
  j["median_abs_error_m"] = at(0.5);
  j["p95_abs_error_m"] = at(0.95);
  const auto within = std::upper_bound(errors.begin(), errors.end(), 0.005f) - errors.begin();
  j["within_5mm"] = static_cast<double>(within) / static_cast<double>(errors.size());
  return j;
}

cv::Point project(const CameraRig& rig, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = rig.X_WL.inverse() * p_W;
  const double z = std::max(p_C.z(), 1e-6);
  return {static_cast<int>(std::lround(rig.fx * p_C.x() / z + rig.cx)),
          static_cast<int>(std::lround(rig.fy * p_C.y() / z + rig.cy))};
}

void draw_box_outline(cv::Mat& image, const CameraRig& rig, const Eigen::Isometry3d& X_WB,
                      const Eigen::Vector3d& half, const cv::Scalar& colour, int thickness) {
  static const int edges[12][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}, {4, 5}, {5, 7},
                                   {7, 6}, {6, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  cv::Point corners[8];
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(), (i & 4 ? 1 : -1) * half.z());
    corners[i] = project(rig, X_WB * c);
  }
  for (const auto& e : edges) cv::line(image, corners[e[0]], corners[e[1]], colour, thickness, cv::LINE_AA);
}

/// World-xy footprint (convex hull of the corners) of a box placed at X_WB.
std::vector<cv::Point2d> footprint_xy(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& half) {
  std::vector<cv::Point2f> corners;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d c = X_WB * Eigen::Vector3d((i & 1 ? 1 : -1) * half.x(), (i & 2 ? 1 : -1) * half.y(),
                                                     (i & 4 ? 1 : -1) * half.z());
    corners.emplace_back(static_cast<float>(c.x()), static_cast<float>(c.y()));
  }
  std::vector<cv::Point2f> hull;
  cv::convexHull(corners, hull);
  return {hull.begin(), hull.end()};
}

/// A square panel `size` px wide: the model's extrusion polygons seen from
/// above (orthographic, world x right, y up), the listed candidates' finger
/// footprints (yellow, the chosen one green and thicker) and a scale bar.
cv::Mat draw_top_view(int size, int type, const SurfaceModel& model, const std::vector<const Candidate*>& shown,
                      const Candidate* chosen, const std::vector<GripperSpec>& grippers) {
  cv::Mat panel(size, size, type, cv::Scalar(40, 40, 40));
  struct Finger {
    std::vector<cv::Point2d> outline;
    cv::Scalar colour;
    int thickness;
  };
  std::vector<Finger> fingers;
  auto add_fingers = [&](const Candidate& c, const cv::Scalar& colour, int thickness) {
    for (const GripperBox& b : gripper_boxes(grippers.at(static_cast<size_t>(c.gripper)), c.grasp.opening))
      if (b.part != GripperPart::Palm)
        fingers.push_back({footprint_xy(c.grasp.X_WG * b.box.X_WB, b.box.half_extents), colour, thickness});
  };
  for (const Candidate* c : shown) add_fingers(*c, cv::Scalar(0, 220, 255), 1);
  if (chosen) add_fingers(*chosen, cv::Scalar(0, 255, 0), 2);
  // Bounds of everything drawn, 2 cm margin, at least 10 cm across.
  double lo_x = 1e9, lo_y = 1e9, hi_x = -1e9, hi_y = -1e9;
  auto grow = [&](double x, double y) {
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x), lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
  };
  for (const ModelObject& o : model.objects)
    for (const Extrusion& e : o.extrusions)
      for (const Eigen::Vector2d& v : e.polygon) grow(v.x(), v.y());
  for (const Finger& f : fingers)
    for (const cv::Point2d& p : f.outline) grow(p.x, p.y);
  if (lo_x > hi_x) grow(0.0, 0.0);
  const double span = std::max({hi_x - lo_x, hi_y - lo_y, 0.1}) + 0.04;
  const double px_per_m = size / span;
  const double mid_x = 0.5 * (lo_x + hi_x), mid_y = 0.5 * (lo_y + hi_y);
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(size / 2.0 + (x - mid_x) * px_per_m)),
                     static_cast<int>(std::lround(size / 2.0 - (y - mid_y) * px_per_m)));
  };
  for (const ModelObject& o : model.objects) {
    for (const Extrusion& e : o.extrusions) {
      std::vector<cv::Point> outline;
      for (const Eigen::Vector2d& v : e.polygon) outline.push_back(to_px(v.x(), v.y()));
      cv::polylines(panel, outline, true, cv::Scalar(255, 160, 0), 1, cv::LINE_AA);
    }
    cv::putText(panel, std::to_string(o.id), to_px(o.centroid_W.x(), o.centroid_W.y()), cv::FONT_HERSHEY_SIMPLEX,
                0.4, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  for (const Finger& f : fingers) {
    std::vector<cv::Point> outline;
    for (const cv::Point2d& p : f.outline) outline.push_back(to_px(p.x, p.y));
    cv::polylines(panel, outline, true, f.colour, f.thickness, cv::LINE_AA);
  }
  // Scale bar: the largest of 1, 2, 5 x 10^k m that fits in a quarter of the panel.
  double bar = 0.001;
  for (double b = 0.001; b < 10.0; b *= 10.0)
    for (double m : {1.0, 2.0, 5.0})
      if (m * b * px_per_m <= size / 4.0) bar = m * b;
  const int bar_px = static_cast<int>(std::lround(bar * px_per_m));
  const cv::Point a(10, size - 12), b(10 + bar_px, size - 12);
  cv::line(panel, a, b, cv::Scalar(255, 255, 255), 2);
  const std::string label = bar >= 1.0 ? std::to_string(static_cast<int>(bar)) + " m"
                            : bar >= 0.01 ? std::to_string(static_cast<int>(std::lround(bar * 100))) + " cm"
                                          : std::to_string(static_cast<int>(std::lround(bar * 1000))) + " mm";
  cv::putText(panel, label, cv::Point(14 + bar_px, size - 8), cv::FONT_HERSHEY_SIMPLEX, 0.4,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  cv::putText(panel, "top view (world xy)", cv::Point(8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return panel;
}

}  // namespace

namespace {

/// Surface class of an object pixel (by_surface's order).
constexpr const char* kSurfaceNames[6] = {"flat_interior", "flat_edge",  "sloped_interior",
                                          "sloped_edge",   "steep_interior", "steep_edge"};

/// The true disparity's change per pixel (px/px) at (r, c) of object `id`:
/// the larger of the two axes, central where both neighbours are `id`, else
/// one-sided, 0 where neither is.
double disparity_slope(const cv::Mat& disparity, const cv::Mat& mask, int r, int c, int id) {
  const auto same = [&](int rr, int cc) {
    return rr >= 0 && cc >= 0 && rr < mask.rows && cc < mask.cols && mask.at<std::uint16_t>(rr, cc) == id &&
           std::isfinite(disparity.at<float>(rr, cc));
  };
  const double d = disparity.at<float>(r, c);
  double slope = 0.0;
  for (const auto& [dr, dc] : {std::pair{0, 1}, std::pair{1, 0}}) {
    const bool before = same(r - dr, c - dc), after = same(r + dr, c + dc);
    double s = 0.0;
    if (before && after)
      s = 0.5 * (disparity.at<float>(r + dr, c + dc) - disparity.at<float>(r - dr, c - dc));
    else if (after)
      s = disparity.at<float>(r + dr, c + dc) - d;
    else if (before)
      s = d - disparity.at<float>(r - dr, c - dc);
    slope = std::max(slope, std::abs(s));
  }
  return slope;
}

/// Whether a pixel other than object `id` lies within kEdgeDistance of (r, c).
bool near_edge(const cv::Mat& mask, int r, int c, int id) {
  for (int rr = r - kEdgeDistance; rr <= r + kEdgeDistance; ++rr)
    for (int cc = c - kEdgeDistance; cc <= c + kEdgeDistance; ++cc)
      if (rr < 0 || cc < 0 || rr >= mask.rows || cc >= mask.cols || mask.at<std::uint16_t>(rr, cc) != id) return true;
  return false;
}

/// One surface class: counts, |error| median and p75, signed median (mm).
json surface_stats(std::vector<float>& signed_errors, long truth_pixels, long object_pixels) {
  json j;
  j["share"] = share(static_cast<double>(truth_pixels), static_cast<double>(object_pixels));
  j["truth_pixels"] = truth_pixels;
  j["valid_fraction"] = share(static_cast<double>(signed_errors.size()), static_cast<double>(truth_pixels));
  if (signed_errors.empty()) {
    j["median_abs_mm"] = nullptr;
    j["p75_abs_mm"] = nullptr;
    j["median_signed_mm"] = nullptr;
    return j;
  }
  std::vector<float> abs_errors(signed_errors.size());
  std::transform(signed_errors.begin(), signed_errors.end(), abs_errors.begin(), [](float e) { return std::abs(e); });
  std::sort(abs_errors.begin(), abs_errors.end());
  std::sort(signed_errors.begin(), signed_errors.end());
  j["median_abs_mm"] = 1000.0 * quantile(abs_errors, 0.5);
  j["p75_abs_mm"] = 1000.0 * quantile(abs_errors, 0.75);
  j["median_signed_mm"] = 1000.0 * quantile(signed_errors, 0.5);
  return j;
}

}  // namespace

json depth_error_report(const cv::Mat& stereo_depth, const cv::Mat& gt_depth, const cv::Mat& gt_mask,
                        double fx_baseline) {
  if (stereo_depth.type() != CV_32F || gt_depth.type() != CV_32F || gt_mask.type() != CV_16U ||
      stereo_depth.size() != gt_depth.size() || gt_mask.size() != gt_depth.size())
    throw std::invalid_argument(
        "depth_error_report: stereo and true depth must be CV_32F and the mask CV_16U, all of one size");
  cv::Mat true_disparity(gt_depth.size(), CV_32F);
  for (int r = 0; r < gt_depth.rows; ++r)
    for (int c = 0; c < gt_depth.cols; ++c) {
      const float z = gt_depth.at<float>(r, c);
      true_disparity.at<float>(r, c) = std::isfinite(z) && z > 0.0f ? static_cast<float>(fx_baseline / z)
                                                                      : std::numeric_limits<float>::infinity();
    }
  std::vector<float> object_errors, platform_errors;
  std::array<std::vector<float>, 6> surface_errors;
  std::array<long, 6> surface_truth{};
  long object_truth = 0, platform_truth = 0;
  for (int r = 0; r < gt_depth.rows; ++r) {
    for (int c = 0; c < gt_depth.cols; ++c) {
      const float truth = gt_depth.at<float>(r, c);
      if (!std::isfinite(truth)) continue;
      const int id = gt_mask.at<std::uint16_t>(r, c);
      const bool object = id >= InstanceId::first_object && id < InstanceId::first_obstacle;
      const bool platform = id == InstanceId::platform;
      if (!object && !platform) continue;
      (object ? object_truth : platform_truth)++;
      int surface = 0;
      if (object) {
        const double slope = disparity_slope(true_disparity, gt_mask, r, c, id);
        surface = 2 * (slope < kFlatSlope ? 0 : slope <= kSteepSlope ? 1 : 2) + (near_edge(gt_mask, r, c, id) ? 1 : 0);
        ++surface_truth[static_cast<size_t>(surface)];
      }
      const float measured = stereo_depth.at<float>(r, c);
      if (!std::isfinite(measured)) continue;
      (object ? object_errors : platform_errors).push_back(std::abs(measured - truth));
      if (object) surface_errors[static_cast<size_t>(surface)].push_back(measured - truth);
    }
  }
  json objects = error_stats(object_errors, object_truth);
  json by_surface;
  for (size_t k = 0; k < 6; ++k)
    by_surface[kSurfaceNames[k]] = surface_stats(surface_errors[k], surface_truth[k], object_truth);
  objects["by_surface"] = by_surface;
  return {{"objects", objects}, {"platform", error_stats(platform_errors, platform_truth)}};
}

namespace {

/// One label image (CV_32S, model object id or -1 per pixel) against the
/// ground-truth mask: pixel counts, overlaps and the greedy one-to-one match.
struct LabelMatch {
  size_t n_truth = 0;
  std::vector<long> model_pixels, truth_pixels;
  std::vector<long> overlap;  ///< [m * n_truth + g]
  std::vector<int> model_match, truth_match;

  long inter(size_t m, size_t g) const { return overlap[m * n_truth + g]; }
  double iou(size_t m, size_t g) const {
    const long uni = model_pixels[m] + truth_pixels[g] - inter(m, g);
    return uni > 0 ? static_cast<double>(inter(m, g)) / static_cast<double>(uni) : 0.0;
  }
  double truth_iou(size_t g) const {
    return truth_match[g] >= 0 ? iou(static_cast<size_t>(truth_match[g]), g) : 0.0;
  }
};

LabelMatch match_labels(const cv::Mat& labels, const cv::Mat& gt_mask, size_t n_model, size_t n_truth) {
  LabelMatch r;
  r.n_truth = n_truth;
  r.model_pixels.assign(n_model, 0);
  r.truth_pixels.assign(n_truth, 0);
  r.overlap.assign(n_model * n_truth, 0);
  for (int v = 0; v < gt_mask.rows; ++v)
    for (int u = 0; u < gt_mask.cols; ++u) {
      const int m = labels.at<int>(v, u);
      const int g = static_cast<int>(gt_mask.at<std::uint16_t>(v, u)) - InstanceId::first_object;
      const bool model = m >= 0 && static_cast<size_t>(m) < n_model;
      const bool truth = g >= 0 && static_cast<size_t>(g) < n_truth;
      if (model) ++r.model_pixels[static_cast<size_t>(m)];
      if (truth) ++r.truth_pixels[static_cast<size_t>(g)];
      if (model && truth) ++r.overlap[static_cast<size_t>(m) * n_truth + static_cast<size_t>(g)];
    }
  struct Pair {
    double iou;
    size_t m, g;
  };
  std::vector<Pair> pairs;
  for (size_t m = 0; m < n_model; ++m)
    for (size_t g = 0; g < n_truth; ++g)
      if (r.inter(m, g) > 0) pairs.push_back({r.iou(m, g), m, g});
  std::stable_sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.iou > b.iou; });
  r.model_match.assign(n_model, -1);
  r.truth_match.assign(n_truth, -1);
  for (const Pair& p : pairs)
    if (r.model_match[p.m] < 0 && r.truth_match[p.g] < 0) {
      r.model_match[p.m] = static_cast<int>(p.g);
      r.truth_match[p.g] = static_cast<int>(p.m);
    }
  return r;
}


}  // namespace

json segmentation_report(const SurfaceModel& model, const PointCloudView& cloud, const CameraRig& rig,
                         const cv::Mat& gt_mask, const std::vector<std::string>& object_names) {
  const cv::Mat projected = project_model_labels(model, rig);
  if (projected.size() != gt_mask.size()) throw std::invalid_argument("segmentation_report: mask and rig sizes differ");
  const cv::Mat segmented = point_label_image(model.point_object, cloud, gt_mask.size(), -1);
  const size_t n_model = model.objects.size(), n_truth = object_names.size();
  const LabelMatch by_model = match_labels(projected, gt_mask, n_model, n_truth);
  const LabelMatch by_points = match_labels(segmented, gt_mask, n_model, n_truth);
  const auto name_of = [&](int g) { return g >= 0 ? json(object_names[static_cast<size_t>(g)]) : json(nullptr); };
  const auto id_of = [](int m) { return m >= 0 ? json(m) : json(nullptr); };

  json objects = json::array();
  int merged = 0;
  for (size_t m = 0; m < n_model; ++m) {
    json covers = json::array();
    for (size_t g = 0; g < n_truth; ++g)
      if (by_points.truth_pixels[g] > 0 && 2 * by_points.inter(m, g) > by_points.truth_pixels[g])
        covers.push_back(object_names[g]);
    if (covers.size() > 1) ++merged;
    const int g = by_points.model_match[m];
    const int gm = by_model.model_match[m];
    objects.push_back({{"model_object", m},
                       {"pixels", by_points.model_pixels[m]},
                       {"ground_truth", name_of(g)},
                       {"iou", g >= 0 ? by_points.iou(m, static_cast<size_t>(g)) : 0.0},
                       {"model_pixels", by_model.model_pixels[m]},
                       {"model_ground_truth", name_of(gm)},
                       {"model_iou", gm >= 0 ? by_model.iou(m, static_cast<size_t>(gm)) : 0.0},
                       {"covers", covers}});
  }
  json truth = json::array();
  double iou_sum = 0.0, model_iou_sum = 0.0;
  int counted = 0, matched = 0, model_matched = 0;
  for (size_t g = 0; g < n_truth; ++g) {
    if (by_model.truth_pixels[g] == 0) continue;
    const bool in_mean = by_model.truth_pixels[g] >= kMinSegmentationPixels;
    truth.push_back({{"name", object_names[g]},
                     {"instance_id", InstanceId::first_object + static_cast<int>(g)},
                     {"pixels", by_model.truth_pixels[g]},
                     {"model_object", id_of(by_points.truth_match[g])},
                     {"iou", by_points.truth_iou(g)},
                     {"model_match", id_of(by_model.truth_match[g])},
                     {"model_iou", by_model.truth_iou(g)},
                     {"in_mean", in_mean}});
    if (!in_mean) continue;
    ++counted;
    model_iou_sum += by_model.truth_iou(g);
    model_matched += by_model.truth_match[g] >= 0 ? 1 : 0;
    iou_sum += by_points.truth_iou(g);
    matched += by_points.truth_match[g] >= 0 ? 1 : 0;
  }
  const auto mean = [&](double sum) { return counted > 0 ? json(sum / counted) : json(nullptr); };
  return {{"mean_iou", mean(iou_sum)},
          {"mean_model_iou", mean(model_iou_sum)},
          {"ground_truth_objects", counted},
          {"matched", matched},
          {"model_matched", model_matched},
          {"model_objects", n_model},
          {"merged_model_objects", merged},
          {"min_pixels", kMinSegmentationPixels},
          {"objects", objects},
          {"ground_truth", truth}};
}


cv::Mat segmentation_mask(const SurfaceModel& model, const PointCloudView& cloud, cv::Size size) {
  constexpr int kNoPoint = -2;
  const cv::Mat labels = point_label_image(model.point_object, cloud, size, kNoPoint);
  cv::Mat mask(size, CV_16U);
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) {
      const int label = labels.at<int>(v, u);
      mask.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(label == kNoPoint ? 0 : label < 0 ? 1 : 2 + label);
    }
  return mask;
}

cv::Mat draw_overlay(const cv::Mat& left, const CameraRig& rig, const SurfaceModel& model, const PlanResult& plan,
                     const std::vector<GripperSpec>& grippers, int top_k) {
  cv::Mat image = left.clone();
  for (const ModelObject& o : model.objects) {
    for (const Extrusion& e : o.extrusions) {
      std::vector<cv::Point> outline;
      for (const Eigen::Vector2d& v : e.polygon) outline.push_back(project(rig, {v.x(), v.y(), e.z_top}));
      cv::polylines(image, outline, true, cv::Scalar(255, 160, 0), 1, cv::LINE_AA);
    }
    cv::putText(image, std::to_string(o.id), project(rig, o.centroid_W), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  }
  std::vector<const Candidate*> accepted;
  for (const Candidate& c : plan.candidates)
    if (!c.eliminated) accepted.push_back(&c);
  std::stable_sort(accepted.begin(), accepted.end(),
                   [](const Candidate* a, const Candidate* b) { return a->score > b->score; });
  auto draw_candidate = [&](const Candidate& c, const cv::Scalar& colour, int thickness) {
    const GripperSpec& g = grippers.at(static_cast<size_t>(c.gripper));
    for (const GripperBox& b : gripper_boxes(g, c.grasp.opening)) {
      if (b.part == GripperPart::Palm) continue;
      draw_box_outline(image, rig, c.grasp.X_WG * b.box.X_WB, b.box.half_extents, colour, thickness);
    }
  };
  std::vector<const Candidate*> shown;
  for (size_t i = 0; i < accepted.size() && static_cast<int>(i) < top_k; ++i) {
    draw_candidate(*accepted[i], cv::Scalar(0, 220, 255), 1);
    shown.push_back(accepted[i]);
  }
  const Candidate* chosen = plan.best ? &plan.candidates.at(static_cast<size_t>(*plan.best)) : nullptr;
  if (chosen) draw_candidate(*chosen, cv::Scalar(0, 255, 0), 2);
  // Beside the camera view: the same model and grasps from above.
  cv::Mat both;
  cv::hconcat(image, draw_top_view(image.rows, image.type(), model, shown, chosen, grippers), both);
  return both;
}

}  // namespace graspcell
