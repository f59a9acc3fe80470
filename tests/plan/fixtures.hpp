#pragma once
/// Hand-built surface models and poses shared by the plan tests.
#include <cmath>
#include <vector>

#include "plan/criteria.hpp"

namespace graspcell::test {

/// Axis-aligned rectangle (CCW) of extents sx, sy centred at (cx, cy).
inline Polygon2 rectangle(double cx, double cy, double sx, double sy) {
  return {{cx - sx / 2, cy - sy / 2}, {cx + sx / 2, cy - sy / 2}, {cx + sx / 2, cy + sy / 2}, {cx - sx / 2, cy + sy / 2}};
}

/// Regular n-gon (CCW) of circumradius r centred at (cx, cy), vertex 0 at angle 0.
inline Polygon2 regular_polygon(double cx, double cy, double r, int n) {
  Polygon2 p;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n;
    p.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a));
  }
  return p;
}

/// An object from extrusions, with its volume centroid and top computed.
inline ModelObject make_object(int id, std::vector<Extrusion> extrusions) {
  ModelObject o;
  o.id = id;
  o.extrusions = std::move(extrusions);
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  o.z_top = -1e9;
  for (const auto& e : o.extrusions) {
    const double v = std::abs(signed_area(e.polygon)) * (e.z_top - e.z_bottom);
    const Eigen::Vector2d c = polygon_centroid(e.polygon);
    moment += v * Eigen::Vector3d(c.x(), c.y(), 0.5 * (e.z_bottom + e.z_top));
    volume += v;
    o.z_top = std::max(o.z_top, e.z_top);
  }
  o.centroid_W = moment / volume;
  return o;
}

/// A single-extrusion box object standing on the platform.
inline ModelObject box_object(int id, double cx, double cy, double sx, double sy, double height) {
  return make_object(id, {Extrusion{rectangle(cx, cy, sx, sy), 0.0, height}});
}

/// The default gripper of the demo (scene/gripper.hpp defaults).
inline GripperSpec default_gripper(const char* name = "default") {
  GripperSpec g;
  g.name = name;
  return g;
}

/// Top-grasp pose: origin p_W, z_G = -z_W, y_G = (closing_xy, 0) (unit), x_G = y_G x z_G.
inline Eigen::Isometry3d top_pose(const Eigen::Vector3d& p_W, const Eigen::Vector2d& closing_xy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d y(closing_xy.x(), closing_xy.y(), 0.0);
  const Eigen::Vector3d z = -Eigen::Vector3d::UnitZ();
  X.linear().col(0) = y.cross(z);
  X.linear().col(1) = y;
  X.linear().col(2) = z;
  X.translation() = p_W;
  return X;
}

/// The demo model: box 0.06 x 0.04 x 0.05 at (-0.1, 0.05), cylinder r 0.03
/// h 0.08 at (0.1, -0.05) as a 24-gon.
inline SurfaceModel demo_model() {
  SurfaceModel m;
  m.objects.push_back(box_object(0, -0.1, 0.05, 0.06, 0.04, 0.05));
  m.objects.push_back(make_object(1, {Extrusion{regular_polygon(0.1, -0.05, 0.03, 24), 0.0, 0.08}}));
  return m;
}

}  // namespace graspcell::test
