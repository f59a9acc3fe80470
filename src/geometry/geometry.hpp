#pragma once
/// Shared geometry types of graspcell.
///
/// Frame notation (Drake's monogram): X_AB is the pose of frame B in frame A
/// (so p_A = X_AB * p_B); p_AoQ_A is point Q measured from A's origin,
/// expressed in A. Frames used everywhere: W world (z up, origin at the centre
/// of the platform's top surface), O object, C camera (OpenCV: x right, y down,
/// z forward), G gripper (see docs/grippers.md). Units are SI (m, rad).
#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace graspcell {

/// A closed 2D polygon, vertices in order (counter-clockwise for outer
/// boundaries), the closing edge implicit. Units: m.
using Polygon2 = std::vector<Eigen::Vector2d>;

/// Signed area of a polygon (m^2); positive when counter-clockwise.
double signed_area(const Polygon2& polygon);

/// Area centroid of a simple polygon (m). Falls back to the vertex mean for a
/// degenerate (zero-area) polygon.
Eigen::Vector2d polygon_centroid(const Polygon2& polygon);

/// True if p lies inside the polygon (even-odd rule; boundary counts as inside
/// within 1e-12 m).
bool point_in_polygon(const Polygon2& polygon, const Eigen::Vector2d& p);

/// Distance from point p to the segment [a, b] (m).
double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b);

/// An axis-aligned box in its own frame B, placed in world: centre at X_WB's
/// origin, half extents along B's axes (m).
struct OrientedBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
};

/// A triangle mesh in its own frame (m); triangles index vertices CCW seen
/// from outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

/// A point cloud in the world frame W.
struct PointCloud {
  std::vector<Eigen::Vector3f> points_W;            ///< m
  std::vector<Eigen::Matrix<std::uint8_t, 3, 1>> rgb; ///< per point, or empty
  std::vector<std::int32_t> pixel;                  ///< left-image index (row * width + col) per point, or empty
};

/// `size` values that someone else owns, read-only (C++17's stand-in for
/// std::span<const T>): valid while the owner keeps them unchanged.
template <typename T>
class ConstSpan {
 public:
  ConstSpan() = default;
  ConstSpan(const T* data, std::size_t size) : data_(data), size_(size) {}
  ConstSpan(const std::vector<T>& values) : data_(values.data()), size_(values.size()) {}
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }

 private:
  const T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// A world-frame point cloud read in place: PointCloud's fields, same
/// meaning and units, borrowed from a PointCloud or from a caller's buffers
/// (e.g. a numpy array) that outlive it.
struct PointCloudView {
  ConstSpan<Eigen::Vector3f> points_W;             ///< m
  ConstSpan<Eigen::Matrix<std::uint8_t, 3, 1>> rgb; ///< per point, or empty
  ConstSpan<std::int32_t> pixel;                   ///< left-image index per point, or empty
  PointCloudView() = default;
  PointCloudView(const PointCloud& cloud) : points_W(cloud.points_W), rgb(cloud.rgb), pixel(cloud.pixel) {}
};

/// Index of the pose whose origin is nearest the point p_W (both in the same
/// frame, m; the first on ties), -1 if there is none.
int nearest_origin(const std::vector<Eigen::Isometry3d>& X_WO, const Eigen::Vector3d& p_W);

/// Pose from a position (m) and a unit quaternion given as [x, y, z, w].
Eigen::Isometry3d make_pose(const Eigen::Vector3d& position, const Eigen::Vector4d& quaternion_xyzw);

/// Quaternion [x, y, z, w] of a pose's rotation, with w >= 0 (canonical sign).
Eigen::Vector4d quaternion_xyzw(const Eigen::Isometry3d& X);

/// Rotation from roll, pitch, yaw (rad), applied as R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);

}  // namespace graspcell
