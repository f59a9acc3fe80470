#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "plan/criteria.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

std::array<Vector3d, 8> box_corners(const OrientedBox& box) {
  std::array<Vector3d, 8> corners;
  for (int i = 0; i < 8; ++i) {
    const Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    corners[i] = box.X_WB * Vector3d(s.cwiseProduct(box.half_extents));
  }
  return corners;
}

/// The vertices of a swept box's hull, a superset of them in fact: the box's
/// 8 corners, then (if `sweep` is non-zero) the same translated by `sweep`.
struct SweptCorners {
  std::array<Vector3d, 16> points;
  int count = 8;
};

SweptCorners swept_corners(const OrientedBox& box, const Vector3d& sweep) {
  SweptCorners hull;
  const auto corners = box_corners(box);
  std::copy(corners.begin(), corners.end(), hull.points.begin());
  if (sweep.isZero()) return hull;
  for (int i = 0; i < 8; ++i) hull.points[static_cast<size_t>(i + 8)] = corners[static_cast<size_t>(i)] + sweep;
  hull.count = 16;
  return hull;
}

/// The cross-section of the convex hull of `box` and `box` translated by
/// `sweep` over world z in [z_lo, z_hi] (clipped to the hull's z-range),
/// projected to xy: a CCW convex polygon. Empty if the z-ranges overlap by no
/// more than kTouchTolerance. The section's vertices are the hull's vertices
/// in the slab and its edges' crossings with the slab's planes; every hull
/// edge is a box edge at either end or a corner's sweep segment, and any other
/// of these segments lies in the hull, so their crossings add no point outside.
Polygon2 swept_section(const OrientedBox& box, const Vector3d& sweep, double z_lo, double z_hi) {
  const SweptCorners hull = swept_corners(box, sweep);
  const auto begin = hull.points.begin();
  const auto end = begin + hull.count;
  double box_lo = std::numeric_limits<double>::infinity();
  double box_hi = -box_lo;
  for (auto c = begin; c != end; ++c) {
    box_lo = std::min(box_lo, c->z());
    box_hi = std::max(box_hi, c->z());
  }
  const double lo = std::max(z_lo, box_lo);
  const double hi = std::min(z_hi, box_hi);
  if (hi - lo <= kTouchTolerance) return {};
  std::vector<Vector2d> points;
  for (auto c = begin; c != end; ++c)
    if (c->z() >= lo && c->z() <= hi) points.push_back(c->head<2>());
  auto cut = [&](const Vector3d& a, const Vector3d& b) {
    const double dz = b.z() - a.z();
    if (std::abs(dz) < 1e-15) return;
    for (double plane : {lo, hi}) {
      const double t = (plane - a.z()) / dz;
      if (t > 0.0 && t < 1.0) points.push_back((a + t * (b - a)).head<2>());
    }
  };
  // The 12 edges of a box join corners whose indices differ in one bit.
  for (int end_offset = 0; end_offset < hull.count; end_offset += 8)
    for (int i = 0; i < 8; ++i)
      for (int bit = 1; bit < 8; bit <<= 1)
        if ((i | bit) != i) cut(hull.points[static_cast<size_t>(end_offset + i)],
                                hull.points[static_cast<size_t>(end_offset + (i | bit))]);
  if (hull.count == 16)
    for (size_t i = 0; i < 8; ++i) cut(hull.points[i], hull.points[i + 8]);
  return convex_hull(std::move(points));
}

/// Signed distance of p from the line through a, b (positive on the left).
double line_distance(const Vector2d& a, const Vector2d& b, const Vector2d& p) {
  const Vector2d ab = b - a;
  const double len = ab.norm();
  return len > 0.0 ? cross2(ab, p - a) / len : 0.0;
}

/// True if segments [a, b] and [c, d] cross at a single interior point.
bool segments_cross(const Vector2d& a, const Vector2d& b, const Vector2d& c, const Vector2d& d) {
  const double d1 = line_distance(a, b, c);
  const double d2 = line_distance(a, b, d);
  const double d3 = line_distance(c, d, a);
  const double d4 = line_distance(c, d, b);
  const double e = kTouchTolerance;
  return ((d1 > e && d2 < -e) || (d1 < -e && d2 > e)) && ((d3 > e && d4 < -e) || (d3 < -e && d4 > e));
}

bool strictly_inside_convex(const Polygon2& convex_ccw, const Vector2d& p) {
  const size_t n = convex_ccw.size();
  for (size_t i = 0; i < n; ++i)
    if (line_distance(convex_ccw[i], convex_ccw[(i + 1) % n], p) <= kTouchTolerance) return false;
  return true;
}

double boundary_distance(const Polygon2& polygon, const Vector2d& p) {
  double best = std::numeric_limits<double>::infinity();
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i)
    best = std::min(best, point_segment_distance(p, polygon[i], polygon[(i + 1) % n]));
  return best;
}

bool strictly_inside_polygon(const Polygon2& polygon, const Vector2d& p) {
  return point_in_polygon(polygon, p) && boundary_distance(polygon, p) > kTouchTolerance;
}

/// Interiors of a CCW convex polygon and a simple polygon intersect.
bool convex_polygon_overlap(const Polygon2& convex, const Polygon2& polygon) {
  if (convex.size() < 3 || polygon.size() < 3) return false;
  const size_t nc = convex.size();
  const size_t np = polygon.size();
  for (size_t i = 0; i < nc; ++i)
    for (size_t j = 0; j < np; ++j)
      if (segments_cross(convex[i], convex[(i + 1) % nc], polygon[j], polygon[(j + 1) % np])) return true;
  for (const auto& v : polygon)
    if (strictly_inside_convex(convex, v)) return true;
  for (const auto& v : convex)
    if (strictly_inside_polygon(polygon, v)) return true;
  // Coincident outlines cross nowhere and have no strictly inner vertex.
  return strictly_inside_polygon(polygon, polygon_centroid(convex));
}

}  // namespace

Polygon2 convex_hull(std::vector<Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return Polygon2(points.begin(), points.end());
  Polygon2 hull(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

bool box_extrusion_overlap(const OrientedBox& box, const Extrusion& extrusion) {
  return swept_box_extrusion_overlap(box, Vector3d::Zero(), extrusion);
}

bool swept_box_extrusion_overlap(const OrientedBox& box, const Vector3d& sweep, const Extrusion& extrusion) {
  const Polygon2 section = swept_section(box, sweep, extrusion.z_bottom, extrusion.z_top);
  return convex_polygon_overlap(section, extrusion.polygon);
}

bool box_box_overlap(const OrientedBox& a, const OrientedBox& b) {
  const Eigen::Matrix3d A = a.X_WB.linear();
  const Eigen::Matrix3d B = b.X_WB.linear();
  const Eigen::Matrix3d R = A.transpose() * B;  // B's axes in A
  const Vector3d t = A.transpose() * (b.X_WB.translation() - a.X_WB.translation());
  const Eigen::Matrix3d AbsR = R.cwiseAbs();
  const Vector3d& ea = a.half_extents;
  const Vector3d& eb = b.half_extents;
  const double e = kTouchTolerance;
  for (int i = 0; i < 3; ++i)
    if (std::abs(t(i)) >= ea(i) + eb.dot(AbsR.row(i)) - e) return false;
  for (int j = 0; j < 3; ++j)
    if (std::abs(t.dot(R.col(j))) >= ea.dot(AbsR.col(j)) + eb(j) - e) return false;
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      const double ra = ea(i1) * AbsR(i2, j) + ea(i2) * AbsR(i1, j);
      const double rb = eb(j1) * AbsR(i, j2) + eb(j2) * AbsR(i, j1);
      // The axis a_i x b_j has length sin(angle); parallel edges add no axis.
      const double axis_length = std::sqrt(std::max(0.0, 1.0 - R(i, j) * R(i, j)));
      if (axis_length < 1e-6) continue;
      const double d = std::abs(t(i2) * R(i1, j) - t(i1) * R(i2, j));
      if (d >= ra + rb - e * axis_length) return false;
    }
  }
  return true;
}

bool swept_box_box_overlap(const OrientedBox& a, const Vector3d& sweep, const OrientedBox& b) {
  if (sweep.isZero()) return box_box_overlap(a, b);
  const Eigen::Matrix3d A = a.X_WB.linear();
  const Eigen::Matrix3d B = b.X_WB.linear();
  const Vector3d s = sweep.normalized();
  // Face normals and edge directions of the hull: A's axes and the sweep;
  // of the box: B's axes. Separating-axis candidates: the normals of either,
  // the cross products of an edge direction of each.
  std::array<Vector3d, 22> axes;
  size_t n = 0;
  for (int i = 0; i < 3; ++i) {
    axes[n++] = A.col(i);
    axes[n++] = B.col(i);
    axes[n++] = A.col(i).cross(s);
    axes[n++] = s.cross(B.col(i));
    for (int j = 0; j < 3; ++j) axes[n++] = A.col(i).cross(B.col(j));
  }
  const Vector3d ca = a.X_WB.translation();
  const Vector3d cb = b.X_WB.translation();
  for (size_t k = 0; k < n; ++k) {
    const double length = axes[k].norm();
    if (length < 1e-6) continue;  // parallel edges add no axis
    const Vector3d axis = axes[k] / length;
    const double ra = a.half_extents.dot((A.transpose() * axis).cwiseAbs());
    const double rb = b.half_extents.dot((B.transpose() * axis).cwiseAbs());
    const double pa = axis.dot(ca);
    const double pa_end = pa + axis.dot(sweep);
    const double a_lo = std::min(pa, pa_end) - ra;
    const double a_hi = std::max(pa, pa_end) + ra;
    const double pb = axis.dot(cb);
    if (a_hi <= pb - rb + kTouchTolerance || pb + rb <= a_lo + kTouchTolerance) return false;
  }
  return true;
}

bool box_obstacle_overlap(const OrientedBox& box, const ObstacleSpec& obstacle) {
  return swept_box_obstacle_overlap(box, Vector3d::Zero(), obstacle);
}

bool swept_box_obstacle_overlap(const OrientedBox& box, const Vector3d& sweep, const ObstacleSpec& obstacle) {
  const ShapeSpec& shape = obstacle.shape;
  if (shape.kind == ShapeKind::Box) {
    return swept_box_box_overlap(box, sweep, OrientedBox{obstacle.X_WO, shape.size / 2});
  }
  if (shape.kind == ShapeKind::Cylinder) {
    const Vector3d axis = obstacle.X_WO.linear().col(2);
    if (std::abs(axis.z()) >= 1.0 - 1e-9) {
      const Vector3d c = obstacle.X_WO.translation();
      const Polygon2 section = swept_section(box, sweep, c.z() - shape.height / 2, c.z() + shape.height / 2);
      if (section.size() < 3) return false;
      const Vector2d centre = c.head<2>();
      return strictly_inside_convex(section, centre) ||
             boundary_distance(section, centre) < shape.radius - kTouchTolerance;
    }
    return swept_box_box_overlap(box, sweep,
                                 OrientedBox{obstacle.X_WO, Vector3d(shape.radius, shape.radius, shape.height / 2)});
  }
  if (shape.mesh.vertices.empty()) return false;
  Vector3d lo = shape.mesh.vertices.front();
  Vector3d hi = lo;
  for (const auto& v : shape.mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  OrientedBox bound;
  bound.X_WB = obstacle.X_WO * Eigen::Translation3d((lo + hi) / 2);
  bound.half_extents = (hi - lo) / 2;
  return swept_box_box_overlap(box, sweep, bound);
}

bool box_below_platform(const OrientedBox& box) {
  for (const auto& c : box_corners(box))
    if (c.z() < -kTouchTolerance) return true;
  return false;
}

std::vector<GripperBox> gripper_boxes_W(const GripperSpec& gripper, const Eigen::Isometry3d& X_WG,
                                        double opening) {
  std::vector<GripperBox> boxes = gripper_boxes(gripper, opening);
  for (auto& b : boxes) b.box.X_WB = X_WG * b.box.X_WB;
  return boxes;
}

int reachable_extrusions(const ModelObject& object, const GripperSpec& gripper, const Eigen::Isometry3d& X_WG,
                         double opening) {
  OrientedBox volume;
  volume.X_WB = X_WG;
  volume.half_extents = Eigen::Vector3d(gripper.finger_spacing / 2 + gripper.finger_width / 2, opening / 2,
                                        gripper.finger_length / 2) +
                        Eigen::Vector3d::Constant(kReachMargin);
  int n = 0;
  for (const auto& e : object.extrusions) n += box_extrusion_overlap(volume, e);
  return n;
}

bool below_platform(const GripperSpec& gripper, const Eigen::Isometry3d& X_WG, double opening) {
  for (const auto& part : gripper_boxes_W(gripper, X_WG, opening))
    if (box_below_platform(part.box)) return true;
  return false;
}

ModelBounds model_bounds(const SurfaceModel& model) {
  ModelBounds bounds;
  for (const auto& object : model.objects) {
    Eigen::AlignedBox3d all;
    std::vector<Eigen::AlignedBox3d> per_extrusion;
    for (const auto& e : object.extrusions) {
      Eigen::AlignedBox3d b;
      for (const auto& v : e.polygon) {
        b.extend(Vector3d(v.x(), v.y(), e.z_bottom));
        b.extend(Vector3d(v.x(), v.y(), e.z_top));
      }
      all.extend(b);
      per_extrusion.push_back(b);
    }
    bounds.objects.push_back(all);
    bounds.extrusions.push_back(std::move(per_extrusion));
  }
  return bounds;
}

bool collision(const SurfaceModel& model, const std::vector<ObstacleSpec>& obstacles,
               const GripperSpec& gripper, const Eigen::Isometry3d& X_WG, double opening) {
  return collision(model, model_bounds(model), obstacles, gripper, X_WG, opening);
}

bool collision(const SurfaceModel& model, const ModelBounds& bounds, const std::vector<ObstacleSpec>& obstacles,
               const GripperSpec& gripper, const Eigen::Isometry3d& X_WG, double opening) {
  return swept_gripper_collision(model, bounds, obstacles, gripper_boxes_W(gripper, X_WG, opening), Vector3d::Zero(),
                                 {});
}

bool swept_gripper_collision(const SurfaceModel& model, const ModelBounds& bounds,
                             const std::vector<ObstacleSpec>& obstacles, const std::vector<GripperBox>& boxes_W,
                             const Vector3d& sweep, const std::vector<char>& skip) {
  for (const auto& part : boxes_W) {
    const OrientedBox& box = part.box;
    const SweptCorners hull = swept_corners(box, sweep);
    Eigen::AlignedBox3d box_bounds;
    for (int i = 0; i < hull.count; ++i) {
      const Vector3d& c = hull.points[static_cast<size_t>(i)];
      if (c.z() < -kTouchTolerance) return true;  // below the platform
      box_bounds.extend(c);
    }
    for (const auto& obstacle : obstacles)
      if (swept_box_obstacle_overlap(box, sweep, obstacle)) return true;
    // A hull overlaps an extrusion only if their world bounds meet (closed test: touching bounds go on).
    for (size_t o = 0; o < model.objects.size(); ++o) {
      if ((o < skip.size() && skip[o]) || !bounds.objects[o].intersects(box_bounds)) continue;
      const auto& extrusions = model.objects[o].extrusions;
      for (size_t k = 0; k < extrusions.size(); ++k)
        if (bounds.extrusions[o][k].intersects(box_bounds) && swept_box_extrusion_overlap(box, sweep, extrusions[k]))
          return true;
    }
  }
  return false;
}

}  // namespace graspcell::plan_detail
