#pragma once
/// Reports that compare a stage's output with ground truth or show it to a
/// person: depth error of stereo against the renderer, and the plan overlay.
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "model/model.hpp"
#include "plan/plan.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Stereo depth (CV_32F m, inf = none) against ground truth depth and mask of
/// the same left camera: density, median and 95th percentile absolute error
/// (m) and the share within 5 mm, over object pixels and platform pixels.
nlohmann::json depth_error_report(const cv::Mat& stereo_depth, const cv::Mat& gt_depth, const cv::Mat& gt_mask);

/// The left image with the model's extrusion outlines (at their tops), the
/// best `top_k` accepted candidates' finger footprints (yellow) and the chosen
/// grasp (green), projected through the rig; beside it a top view (world xy,
/// orthographic) of the same with a scale bar.
cv::Mat draw_overlay(const cv::Mat& left, const CameraRig& rig, const SurfaceModel& model, const PlanResult& plan,
                     const std::vector<GripperSpec>& grippers, int top_k);

}  // namespace graspcell
