#include <algorithm>
#include <cmath>
#include <limits>

#include "plan/criteria.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool in_footprint(const ModelObject& object, const Vector2d& p) {
  for (const auto& e : object.extrusions)
    if (point_in_polygon(e.polygon, p)) return true;
  return false;
}

}  // namespace

Vector2d chord_midpoint(const ModelObject& object, const Vector2d& start, const Vector2d& inward) {
  std::vector<double> ts{0.0};
  for (const auto& e : object.extrusions) {
    const size_t n = e.polygon.size();
    for (size_t i = 0; i < n; ++i) {
      const Vector2d& a = e.polygon[i];
      const Vector2d edge = e.polygon[(i + 1) % n] - a;
      const double denom = cross2(inward, edge);
      if (std::abs(denom) < 1e-18) continue;
      const double t = cross2(a - start, edge) / denom;
      const double s = cross2(a - start, inward) / denom;
      if (t > 1e-12 && s >= 0.0 && s <= 1.0) ts.push_back(t);
    }
  }
  std::sort(ts.begin(), ts.end());
  ts.erase(std::unique(ts.begin(), ts.end(), [](double a, double b) { return b - a < 1e-12; }), ts.end());
  // Exit: the first crossing after which the ray runs outside the footprint.
  double exit = 0.0;
  for (size_t k = 0; k + 1 < ts.size(); ++k) {
    if (!in_footprint(object, start + 0.5 * (ts[k] + ts[k + 1]) * inward)) break;
    exit = ts[k + 1];
  }
  return start + 0.5 * exit * inward;
}

std::optional<Eigen::Isometry3d> candidate_pose(const ModelObject& object, int extrusion, int segment,
                                                GraspKind kind, const GripperSpec& gripper,
                                                const PlanParams& params) {
  const Extrusion& e = object.extrusions.at(extrusion);
  const Polygon2& poly = e.polygon;
  const size_t n = poly.size();
  const Vector2d a = poly.at(segment);
  const Vector2d b = poly[(segment + 1) % n];
  const double len = (b - a).norm();
  if (!(len > 1e-12)) return std::nullopt;
  // Tangent in the polygon's counter-clockwise sense; the inward normal is its left.
  const Vector2d tangent = (signed_area(poly) >= 0.0 ? 1.0 : -1.0) * (b - a) / len;
  const Vector2d inward(-tangent.y(), tangent.x());
  const Vector2d centre = chord_midpoint(object, 0.5 * (a + b), inward);

  double z_support = std::numeric_limits<double>::infinity();
  double z_top = object.z_peak;  // the palm stays above the highest surface seen (and every extrusion top)
  for (const auto& x : object.extrusions) {
    z_support = std::min(z_support, x.z_bottom);
    z_top = std::max(z_top, x.z_top);
  }

  const Vector3d y_G(inward.x(), inward.y(), 0.0);
  Vector3d z_G;
  double z;
  if (kind == GraspKind::Top) {
    z_G = -Vector3d::UnitZ();
    const double z_tip =
        std::max(z_support + params.tip_clearance, z_top + params.palm_clearance - gripper.finger_length);
    z = z_tip + gripper.finger_length / 2;
  } else {
    z_G = Vector3d(tangent.x(), tangent.y(), 0.0);
    z = std::max(0.5 * (e.z_bottom + e.z_top), z_support + gripper.finger_width / 2 + params.tip_clearance);
  }
  Eigen::Isometry3d X_WG = Eigen::Isometry3d::Identity();
  X_WG.linear().col(0) = y_G.cross(z_G);
  X_WG.linear().col(1) = y_G;
  X_WG.linear().col(2) = z_G;
  X_WG.translation() = Vector3d(centre.x(), centre.y(), z);
  return X_WG;
}

std::vector<Candidate> generate_candidates(const SurfaceModel& model,
                                           const std::vector<GripperSpec>& grippers,
                                           const PlanParams& params) {
  std::vector<Candidate> candidates;
  for (size_t o = 0; o < model.objects.size(); ++o) {
    const ModelObject& object = model.objects[o];
    for (size_t e = 0; e < object.extrusions.size(); ++e) {
      for (size_t s = 0; s < object.extrusions[e].polygon.size(); ++s) {
        for (size_t g = 0; g < grippers.size(); ++g) {
          for (GraspKind kind : {GraspKind::Top, GraspKind::Side}) {
            Candidate c;
            c.id = static_cast<int>(candidates.size());
            c.gripper = static_cast<int>(g);
            c.kind = kind;
            c.object = static_cast<int>(o);
            c.extrusion = static_cast<int>(e);
            c.segment = static_cast<int>(s);
            c.grasp.gripper = grippers[g].name;
            c.grasp.opening = grippers[g].opening_max;
            const auto X_WG = candidate_pose(object, c.extrusion, c.segment, kind, grippers[g], params);
            if (X_WG) {
              c.grasp.X_WG = *X_WG;
            } else {
              c.eliminated = Elimination::DegenerateSegment;
            }
            candidates.push_back(std::move(c));
          }
        }
      }
    }
  }
  return candidates;
}

}  // namespace graspcell::plan_detail
