#include "geometry/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspcell {

double signed_area(const Polygon2& polygon) {
  double twice_area = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * twice_area;
}

Eigen::Vector2d polygon_centroid(const Polygon2& polygon) {
  if (polygon.empty()) return Eigen::Vector2d::Zero();
  const double area = signed_area(polygon);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : polygon) mean += v;
  mean /= static_cast<double>(polygon.size());
  if (std::abs(area) < 1e-15) return mean;
  // Shoelace centroid relative to the mean, for precision far from the origin.
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = polygon[i] - mean;
    const Eigen::Vector2d b = polygon[(i + 1) % n] - mean;
    const double cross = a.x() * b.y() - b.x() * a.y();
    c += (a + b) * cross;
  }
  return mean + c / (6.0 * area);
}

bool point_in_polygon(const Polygon2& polygon, const Eigen::Vector2d& p) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if (point_segment_distance(p, a, b) <= 1e-12) return true;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x_cross = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x_cross) inside = !inside;
    }
  }
  return inside;
}

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

int nearest_origin(const std::vector<Eigen::Isometry3d>& X_WO, const Eigen::Vector3d& p_W) {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < X_WO.size(); ++i) {
    const double d = (X_WO[i].translation() - p_W).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

Eigen::Isometry3d make_pose(const Eigen::Vector3d& position, const Eigen::Vector4d& q) {
  Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  quat.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = quat.toRotationMatrix();
  X.translation() = position;
  return X;
}

Eigen::Vector4d quaternion_xyzw(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.rotation());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  return {q.x(), q.y(), q.z(), q.w()};
}

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace graspcell
