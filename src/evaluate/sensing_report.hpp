#pragma once
/// Reports that compare a stage's output with ground truth or show it to a
/// person: depth error of stereo against the renderer, and the plan overlay.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "geometry/geometry.hpp"
#include "model/model.hpp"
#include "plan/plan.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Object pixels by surface, in depth_error_report's `by_surface`: the true
/// disparity's change per pixel (px/px, the larger of the two image axes,
/// central difference where both neighbours are the same object, else one
/// side) is flat below kFlatSlope, steep above kSteepSlope and sloped
/// between; a pixel is an edge within kEdgeDistance px (Chebyshev, inclusive)
/// of a pixel of anything else.
inline constexpr double kFlatSlope = 0.05;
inline constexpr double kSteepSlope = 0.3;
inline constexpr int kEdgeDistance = 3;

/// Stereo depth (CV_32F m, inf = none) against ground truth depth and mask of
/// the same left camera: density, median and 95th percentile absolute error
/// (m) and the share within 5 mm, over object pixels and platform pixels.
/// Each region also has `valid_fraction` (= density), `median_abs_mm` and
/// `percentiles_abs_mm` {p50, p75, p90, p95, p99} (null when nothing matched).
/// `objects.by_surface` splits the object pixels into flat / sloped / steep
/// x interior / edge (keys `flat_interior` ... `steep_edge`), each with
/// `share` (of the object pixels), `truth_pixels`, `valid_fraction`,
/// `median_abs_mm`, `p75_abs_mm` and `median_signed_mm` (measured - true
/// depth: positive is too far; null when nothing matched). `fx_baseline`:
/// the rig's focal length x baseline (px m), which turns depth into
/// disparity for the slope. Throws std::invalid_argument on images of
/// different sizes or types other than CV_32F, CV_32F and CV_16U.
nlohmann::json depth_error_report(const cv::Mat& stereo_depth, const cv::Mat& gt_depth, const cv::Mat& gt_mask,
                                  double fx_baseline);

/// Ground-truth objects with fewer visible pixels than this are listed in
/// segmentation.json but left out of its mean IoU (an item almost hidden
/// under others cannot be segmented from one view).
inline constexpr int kMinSegmentationPixels = 200;

/// The segmentation against the ground-truth instance mask (CV_16U,
/// InstanceId values, the rig's image size) of the left camera, by two
/// measures (docs/sensing.md, "Segmentation against ground truth"):
/// - `iou` / `mean_iou`, the segmentation's own pixels: a model object holds
///   the left-image pixels whose triangulated points the model assigned to it
///   (`model.point_object`, mapped to pixels by `cloud.pixel`; `cloud` must be
///   the cloud the model was built from).
/// - `model_iou` / `mean_model_iou`, the model's: where the left camera sees
///   its extrusions (project_model_labels: tops, bottoms and sides).
/// For each measure, model and ground-truth objects are matched one to one,
/// greedily by that IoU (highest first, IoU > 0); the mean averages over
/// ground-truth objects with at least kMinSegmentationPixels visible pixels,
/// unmatched ones counting 0. `covers` lists, per model object, the
/// ground-truth objects of which its segmented pixels hold more than half
/// (two or more: a merge). `object_names`: the scene's objects, index i =
/// instance id first_object + i. Throws std::invalid_argument if the mask is
/// not the rig's size, the cloud has no pixel per point, or
/// `model.point_object` is not one per cloud point.
nlohmann::json segmentation_report(const SurfaceModel& model, const PointCloudView& cloud, const CameraRig& rig,
                                   const cv::Mat& gt_mask, const std::vector<std::string>& object_names);

/// The segmentation as a left-image instance mask in mask_gt.png's
/// convention (CV_16U): 0 where no point was triangulated, 1 where the point
/// belongs to no object (platform, dropped), 2 + k for model object k
/// (SurfaceModel::point_object). Throws std::invalid_argument if the cloud
/// has no pixel per point, a pixel lies outside `size`, or
/// `model.point_object` is not one per cloud point.
cv::Mat segmentation_mask(const SurfaceModel& model, const PointCloudView& cloud, cv::Size size);

/// The left image with the model's extrusion outlines (at their tops), the
/// best `top_k` accepted candidates' finger footprints (yellow) and the chosen
/// grasp (green), projected through the rig; beside it a top view (world xy,
/// orthographic) of the same with a scale bar.
cv::Mat draw_overlay(const cv::Mat& left, const CameraRig& rig, const SurfaceModel& model, const PlanResult& plan,
                     const std::vector<GripperSpec>& grippers, int top_k);

}  // namespace graspcell
