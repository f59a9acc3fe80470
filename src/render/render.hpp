#pragma once
/// Off-screen rendering of the workcell with OSMesa (llvmpipe): a rectified
/// stereo pair plus ground-truth depth and instance mask from the same render.
#include <cstdint>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "scene/scene.hpp"

namespace graspcell {

/// Instance ids in StereoFrame::mask.
struct InstanceId {
  static constexpr int background = 0;
  static constexpr int platform = 1;
  static constexpr int first_object = 2;      ///< object i has id first_object + i
  static constexpr int first_obstacle = 1000; ///< obstacle j has id first_obstacle + j
};

/// One rendered stereo frame. Images are row 0 at the top (OpenCV order).
struct StereoFrame {
  cv::Mat left;      ///< CV_8UC3 BGR, the left camera, with sensor noise
  cv::Mat right;     ///< CV_8UC3 BGR, the right camera, with sensor noise
  cv::Mat depth;     ///< CV_32F, left camera, z along the optical axis (m); +inf where nothing was drawn
  cv::Mat mask;      ///< CV_16U, left camera, InstanceId of the surface seen at each pixel
};

/// Sides of the polygonal prism that stands for a cylinder (projected area
/// 0.16 % below the true circle's).
inline constexpr int kCylinderSegments = 64;

/// OpenGL projection matrix of the rig's pinhole camera. It maps a point
/// p_C = (x, y, z, 1) in the OpenCV camera frame C (x right, y down, z
/// forward, m) to clip coordinates with w = z, such that GL window coordinates
/// are (u + 0.5, v + 0.5) for the OpenCV pixel (u, v) = (fx x/z + cx,
/// fy y/z + cy) (pixel centres at integers), and NDC depth -1 at rig.near,
/// +1 at rig.far. Window row v therefore holds OpenCV image row v, so the
/// bottom-up read-back of GL comes out top-down.
Eigen::Matrix4d gl_projection(const CameraRig& rig);

/// Adds zero-mean Gaussian noise of `stddev` grey levels to a CV_8UC3 image,
/// in place, rounding and saturating to [0, 255]. One noise value per pixel
/// is added to all three channels (luminance noise: its grey-level stddev is
/// `stddev`). Deterministic in `seed` (cv::RNG). Throws std::invalid_argument
/// on a wrong type or stddev < 0.
void add_sensor_noise(cv::Mat& image, double stddev, std::uint64_t seed);

/// An OSMesa context and its GL resources, reused across frames (creating one
/// costs tens of ms). Not thread-safe: one per thread.
class Renderer {
 public:
  /// Creates a context for images up to width x height pixels.
  /// Throws std::runtime_error if OSMesa cannot create a core 3.3 context.
  Renderer(int width, int height);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Renders the scene with objects at X_WO_objects (settled poses, one per
  /// scene object) from the scene's rig. Noise is seeded from scene.seed
  /// (independent streams for left and right). Throws std::invalid_argument
  /// if the pose count differs from scene.objects, the rig's image is larger
  /// than the renderer's, or near/far are invalid.
  /// With `ground_truth` false, `depth` and `mask` are left empty (a
  /// cheaper left view: one colour attachment, one read-back).
  StereoFrame render(const Scene& scene, const std::vector<Eigen::Isometry3d>& X_WO_objects,
                     bool ground_truth = true);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspcell
