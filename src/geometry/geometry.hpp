#pragma once
/// Shared geometry types of graspcell.
///
/// Frame notation (Drake's monogram): X_AB is the pose of frame B in frame A
/// (so p_A = X_AB * p_B); p_AoQ_A is point Q measured from A's origin,
/// expressed in A. Frames used everywhere: W world (z up, origin at the centre
/// of the platform's top surface), O object, C camera (OpenCV: x right, y down,
/// z forward), G gripper (see docs/grippers.md). Units are SI (m, rad).
#include <Eigen/Geometry>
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
