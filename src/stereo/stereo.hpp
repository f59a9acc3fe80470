#pragma once
/// Stereo matching (OpenCV StereoSGBM, MODE_SGBM_3WAY) and triangulation into
/// a world-frame point cloud.
#include <opencv2/core.hpp>

#include "scene/scene.hpp"

namespace graspcell {

/// Disparity of a rectified pair, left reference. CV_32F pixels;
/// +inf where there is no valid match. x_right = x_left - d.
/// `left`, `right`: same size, CV_8UC1 or CV_8UC3 (BGR), same type.
/// Runs cv::StereoSGBM in MODE_SGBM_3WAY with OpenCV's penalty convention
/// P1 = p1_per_channel * channels * block_size^2 and likewise P2, where
/// channels is the images' channel count (1 or 3). OpenCV's fixed-point
/// (x16) result is divided by 16; values below min_disparity become +inf.
/// OpenCV splits the image into a fixed number of stripes, so the result is
/// bit-identical whatever cv::getNumThreads() is.
/// Throws std::invalid_argument on mismatched or unsupported images or params.
cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const SensorParams& params);

/// Where, in the left image, and at which disparities the workcell's
/// workspace can appear: the box over the platform footprint (+ `margin`,
/// m, on each side) from `sensor.workspace_below` under the platform top to
/// `sensor.workspace_height` above it, projected by the rig (docs/sensing.md,
/// "Workspace"). Nothing the cell admits lies outside it.
struct WorkspaceWindow {
  cv::Rect roi;             ///< left-image pixels the box covers (+ a block's half width), clipped to the image
  int min_disparity = 0;    ///< px, smallest disparity searched (the sensor's, or larger)
  int num_disparities = 0;  ///< px, multiple of 16; min + num never exceeds the sensor's min + num by more than 15
};

/// The window of the box above. Disabled (`sensor.workspace_height == 0`),
/// or when a box corner is not in front of the camera, it is the whole
/// image and the sensor's own disparity range.
WorkspaceWindow workspace_window(const CameraRig& rig, const Platform& platform, const SensorParams& sensor,
                                 double margin = 0.0);

/// compute_disparity restricted to `window`: SGBM searches only the window's
/// disparities, and only over its rows and columns (the right image shifted
/// by the window's min_disparity, so OpenCV's unmatched left band is only
/// num_disparities wide, and outside the left image it is padded by
/// replication, matches into the padding dropped). Pixels outside the ROI
/// are +inf. Post-processing as compute_disparity. Same errors, plus
/// std::invalid_argument if the window is empty or not inside the image.
cv::Mat compute_disparity(const cv::Mat& left, const cv::Mat& right, const SensorParams& params,
                          const WorkspaceWindow& window);

/// The disparity graspcell senses a scene with, in the workspace window of
/// the scene's rig, platform and sensor (margin `scene.model.workspace_margin`):
/// with `sensor.detail_height` > 0, coarse to fine (the window at half
/// resolution, then compute_disparity at full resolution in rectangles
/// around what rises more than detail_height above the platform, each over
/// the disparities the coarse match saw in it, the coarse disparities
/// doubled elsewhere; docs/sensing.md, "Coarse to fine"); with 0,
/// compute_disparity over the whole window. What sense, plan and experiment
/// run. The result does not depend on the thread count.
cv::Mat compute_scene_disparity(const cv::Mat& left, const cv::Mat& right, const Scene& scene);

/// Triangulates a disparity map of the rig's left camera into world points,
/// colours taken from `left` (CV_8UC3 BGR, may be empty). Pixels with no
/// disparity, or depth outside [rig.near, rig.far], give no point.
/// `disparity`: CV_32F (px). Per pixel (u, v): z = fx b / d, p_L = ((u - cx) z / fx,
/// (v - cy) z / fy, z) in the left camera frame L, p_W = X_WL p_L. Points
/// come in row-major pixel order; `rgb` holds (R, G, B) and `pixel` the
/// index v * cols + u. Throws std::invalid_argument on a wrong type or a
/// `left` of another size.
PointCloud triangulate(const cv::Mat& disparity, const cv::Mat& left, const CameraRig& rig);

/// Depth (m, along the optical axis) from a disparity map: z = fx * baseline / d;
/// +inf where d is not finite or <= 0. CV_32F in, CV_32F out.
cv::Mat depth_from_disparity(const cv::Mat& disparity, const CameraRig& rig);

}  // namespace graspcell
