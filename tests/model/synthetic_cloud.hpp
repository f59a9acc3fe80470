#pragma once
/// Synthetic top-down clouds for the model tests and benchmark: rays of the
/// demo rig's left camera (0, 0, 0.75) looking down, cast against a platform
/// plane z = offset + slope_x x (footprint 0.6 x 0.6 m), upright boxes (yaw
/// about z) and vertical cylinders or tubes; Gaussian noise along the ray's
/// depth.
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "stereo/stereo.hpp"

namespace graspcell::synthetic {

struct Box {
  Eigen::Vector2d centre_xy{0.0, 0.0};  ///< m
  Eigen::Vector3d size{0.06, 0.04, 0.05};  ///< full extents (m)
  double yaw = 0.0;                      ///< rad about z
  double z_base = 0.0;                   ///< bottom face height (m)
};

struct Cylinder {
  Eigen::Vector2d centre_xy{0.0, 0.0};
  double radius = 0.03;
  double height = 0.08;
  double z_base = 0.0;
  double inner_radius = 0.0;  ///< > 0: a tube with a through bore of this radius (m)
};

struct SceneSpec {
  double platform_offset = 0.0;  ///< m
  double platform_slope_x = 0.0; ///< dz/dx
  std::vector<Box> boxes;
  std::vector<Cylinder> cylinders;
  double noise = 0.0005;         ///< depth noise stddev (m)
  std::uint64_t seed = 1;
  int width = 640, height = 480;
  double fx = 600.0, cx = 319.5, cy = 239.5, camera_z = 0.75;
};

inline double inf() { return std::numeric_limits<double>::infinity(); }

/// Ray o + t d against an upright box; returns t or inf.
inline double hit_box(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw);
  // Into the box frame (origin at the box centre).
  const Eigen::Vector3d rel(o.x() - b.centre_xy.x(), o.y() - b.centre_xy.y(),
                            o.z() - (b.z_base + 0.5 * b.size.z()));
  const Eigen::Vector3d ob(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y(), rel.z());
  const Eigen::Vector3d db(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  double t0 = -inf(), t1 = inf();
  for (int i = 0; i < 3; ++i) {
    const double h = 0.5 * b.size[i];
    if (std::abs(db[i]) < 1e-15) {
      if (std::abs(ob[i]) > h) return inf();
      continue;
    }
    double a = (-h - ob[i]) / db[i], e = (h - ob[i]) / db[i];
    if (a > e) std::swap(a, e);
    t0 = std::max(t0, a);
    t1 = std::min(t1, e);
  }
  return (t0 <= t1 && t0 > 0.0) ? t0 : inf();
}

inline double hit_cylinder(const Cylinder& cy, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = inf();
  const double z_top = cy.z_base + cy.height;
  // Top disk.
  const double tt = (z_top - o.z()) / d.z();
  if (tt > 0.0) {
    const Eigen::Vector2d p = o.head<2>() + tt * d.head<2>() - cy.centre_xy;
    if (p.norm() <= cy.radius && p.norm() >= cy.inner_radius) best = tt;
  }
  // Side: |o_xy + t d_xy - c|^2 = r^2.
  const Eigen::Vector2d q = o.head<2>() - cy.centre_xy;
  const Eigen::Vector2d dd = d.head<2>();
  const double A = dd.squaredNorm(), B = 2.0 * q.dot(dd), C = q.squaredNorm() - cy.radius * cy.radius;
  const double disc = B * B - 4.0 * A * C;
  if (A > 1e-15 && disc >= 0.0) {
    const double t = (-B - std::sqrt(disc)) / (2.0 * A);
    const double z = o.z() + t * d.z();
    if (t > 0.0 && z >= cy.z_base && z <= z_top) best = std::min(best, t);
  }
  // A tube's bore: a ray that enters it from above leaves through the far inner wall.
  const double Ci = q.squaredNorm() - cy.inner_radius * cy.inner_radius;
  const double disc_in = B * B - 4.0 * A * Ci;
  if (cy.inner_radius > 0.0 && A > 1e-15 && disc_in >= 0.0) {
    const double t = (-B + std::sqrt(disc_in)) / (2.0 * A);
    const double z = o.z() + t * d.z();
    if (t > 0.0 && z >= cy.z_base && z <= z_top) best = std::min(best, t);
  }
  return best;
}

/// The cloud the camera sees (no colour, pixel indices set).
inline PointCloud make_cloud(const SceneSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise);
  PointCloud cloud;
  const Eigen::Vector3d o(0.0, 0.0, spec.camera_z);
  for (int v = 0; v < spec.height; ++v)
    for (int u = 0; u < spec.width; ++u) {
      // Camera x = world x, camera y = -world y, optical axis = -z (unit depth).
      const Eigen::Vector3d d((u - spec.cx) / spec.fx, -(v - spec.cy) / spec.fx, -1.0);
      double t = (o.z() - spec.platform_offset - spec.platform_slope_x * o.x()) /
                 (1.0 + spec.platform_slope_x * d.x());
      const Eigen::Vector3d pp = o + t * d;
      if (std::abs(pp.x()) > 0.3 || std::abs(pp.y()) > 0.3) t = inf();
      for (const auto& b : spec.boxes) t = std::min(t, hit_box(b, o, d));
      for (const auto& c : spec.cylinders) t = std::min(t, hit_cylinder(c, o, d));
      if (!std::isfinite(t)) continue;
      cloud.points_W.push_back((o + (t + noise(rng)) * d).cast<float>());
      cloud.pixel.push_back(v * spec.width + u);
    }
  return cloud;
}

}  // namespace graspcell::synthetic
