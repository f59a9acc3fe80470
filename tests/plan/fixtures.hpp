#pragma once
/// Hand-built surface models and poses shared by the plan tests.
#include <cmath>
#include <random>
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

/// Default gripper, top grasp at (0, 0, 0.04) closing along +y_W: y_G = +y_W,
/// x_G = -x_W, z_G = -z_W. At opening 0.10 the single pad face is the plane
/// y = -0.05 (rays along +y), the pair faces y = +0.05 (rays along -y) with
/// the pair fingers at |x| in [0.015, 0.035], the single at |x| <= 0.01.
/// Pads span z in [0.005, 0.075]; with 5 x 7 rays per pad, rows lie at
/// z = 0.075 - 0.07 j / 6, so an object of height 0.05 is met by rows j = 3..6.
struct PadRig {
  GripperSpec gripper = default_gripper();
  Eigen::Isometry3d X_WG = top_pose({0, 0, 0.04}, {0, 1});
  PlanParams params;
  std::vector<plan_detail::FaceProbe> probe(const ModelObject& o) const {
    return plan_detail::probe_pads(o, gripper, X_WG, gripper.opening_max, params);
  }
};

/// The demo model: box 0.06 x 0.04 x 0.05 at (-0.1, 0.05), cylinder r 0.03
/// h 0.08 at (0.1, -0.05) as a 24-gon.
inline SurfaceModel demo_model() {
  SurfaceModel m;
  m.objects.push_back(box_object(0, -0.1, 0.05, 0.06, 0.04, 0.05));
  m.objects.push_back(make_object(1, {Extrusion{regular_polygon(0.1, -0.05, 0.03, 24), 0.0, 0.08}}));
  return m;
}

/// Polygon p turned by `angle` (rad) about (cx, cy).
inline Polygon2 turned(Polygon2 p, double cx, double cy, double angle) {
  const Eigen::Rotation2Dd R(angle);
  const Eigen::Vector2d c(cx, cy);
  for (auto& v : p) v = c + R * (v - c);
  return p;
}

/// An object as the model stage makes it from a range image: `layers`
/// extrusions of height `layer` (m) stacked from z = 0, each a rectangle
/// sx x sy centred at (cx, cy) turned by `angle`, every vertex jittered by up
/// to `jitter` (m) in x and y, as contour tracing on a noisy height map does.
inline ModelObject layered_object(int id, double cx, double cy, double sx, double sy, double angle, int layers,
                                  double layer, double jitter, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> j(-jitter, jitter);
  std::vector<Extrusion> extrusions;
  for (int k = 0; k < layers; ++k) {
    Polygon2 p = turned(rectangle(cx, cy, sx, sy), cx, cy, angle);
    for (auto& v : p) v += Eigen::Vector2d(j(rng), j(rng));
    extrusions.push_back(Extrusion{p, k * layer, (k + 1) * layer});
  }
  return make_object(id, std::move(extrusions));
}

/// A seeded random model of 1 to 5 objects on a 3 x 2 grid of cells 0.22 m
/// apart (so no two overlap): turned boxes, regular prisms (3 to 10 sides),
/// two-extrusion stacks and layered, jittered boxes, 0.02 to 0.15 m tall.
inline SurfaceModel random_model(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  SurfaceModel m;
  const int n = pick(1, 5);
  for (int k = 0; k < n; ++k) {
    const double cx = -0.22 + 0.22 * (k % 3) + u(-0.01, 0.01);
    const double cy = -0.11 + 0.22 * (k / 3) + u(-0.01, 0.01);
    const double h = u(0.02, 0.15);
    const double angle = u(0.0, M_PI);
    switch (pick(0, 3)) {
      case 0:
        m.objects.push_back(make_object(
            k, {Extrusion{turned(rectangle(cx, cy, u(0.02, 0.12), u(0.02, 0.12)), cx, cy, angle), 0.0, h}}));
        break;
      case 1:
        m.objects.push_back(
            make_object(k, {Extrusion{turned(regular_polygon(cx, cy, u(0.015, 0.06), pick(3, 10)), cx, cy, angle),
                                      0.0, h}}));
        break;
      case 2: {
        const double sx = u(0.03, 0.1);
        const double sy = u(0.03, 0.1);
        m.objects.push_back(make_object(
            k, {Extrusion{turned(rectangle(cx, cy, sx, sy), cx, cy, angle), 0.0, h / 2},
                Extrusion{turned(rectangle(cx + u(-0.01, 0.01), cy, sx / 2, sy / 2), cx, cy, angle), h / 2, h}}));
        break;
      }
      default:
        m.objects.push_back(layered_object(k, cx, cy, u(0.03, 0.1), u(0.03, 0.1), angle,
                                           std::max(2, static_cast<int>(h / 0.01)), 0.01, 0.002, rng));
    }
  }
  return m;
}

/// Five objects as the model stage makes them (layered_object, 1 cm layers,
/// 2 mm jitter): boxes of 4 to 12 cm, 3 to 12 cm tall, in a 3 x 2 grid.
inline SurfaceModel five_object_model() {
  std::mt19937_64 rng(5);
  SurfaceModel m;
  const double size[5][3] = {{0.06, 0.04, 0.05}, {0.05, 0.05, 0.08}, {0.09, 0.04, 0.03},
                             {0.04, 0.04, 0.12}, {0.07, 0.06, 0.06}};
  for (int k = 0; k < 5; ++k)
    m.objects.push_back(layered_object(k, -0.22 + 0.22 * (k % 3), -0.11 + 0.22 * (k / 3), size[k][0], size[k][1],
                                       0.3 * k, static_cast<int>(std::lround(size[k][2] / 0.01)), 0.01, 0.002, rng));
  return m;
}

}  // namespace graspcell::test
