#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "plan/criteria.hpp"

namespace graspcell {
namespace plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// First hit of the ray with one extrusion, or nullopt.
std::optional<RayHit> cast_ray_extrusion(const Extrusion& e, const Vector3d& p, const Vector3d& d,
                                         double t_max) {
  const Polygon2& poly = e.polygon;
  const size_t n = poly.size();
  if (n < 3 || e.z_top < e.z_bottom) return std::nullopt;
  const Vector2d p2 = p.head<2>();
  const Vector2d d2 = d.head<2>();
  const bool start_in_band = p.z() >= e.z_bottom && p.z() <= e.z_top;
  const double orientation = signed_area(poly) >= 0.0 ? 1.0 : -1.0;
  std::optional<RayHit> best;
  auto offer = [&](double t, const Vector3d& normal, bool wall) {
    if (t < 0.0 || t > t_max) return;
    if (!best || t < best->gap) best = RayHit{t, -1, normal, wall};
  };
  // Nearest wall crossing at any t >= 0 in the band, entering or leaving: a
  // start inside the band whose nearest crossing leaves is inside the prism.
  double nearest = std::numeric_limits<double>::infinity();
  bool nearest_leaves = false;
  if (d2.squaredNorm() > 1e-24) {
    for (size_t i = 0; i < n; ++i) {
      const Vector2d& a = poly[i];
      const Vector2d edge = poly[(i + 1) % n] - a;
      const double denom = cross2(d2, edge);
      if (std::abs(denom) < 1e-18) continue;  // parallel or degenerate edge
      const double t = cross2(a - p2, edge) / denom;
      const double s = cross2(a - p2, d2) / denom;
      if (t < 0.0 || s < 0.0 || s > 1.0) continue;
      const double z = p.z() + t * d.z();
      if (z < e.z_bottom || z > e.z_top) continue;
      const Vector2d outward = orientation * Vector2d(edge.y(), -edge.x()) / edge.norm();
      const bool leaves = d2.dot(outward) > 0.0;
      if (t < nearest) {
        nearest = t;
        nearest_leaves = leaves;
      }
      if (!leaves) offer(t, Vector3d(outward.x(), outward.y(), 0.0), true);
    }
  }
  if (start_in_band && (nearest_leaves || (d2.squaredNorm() <= 1e-24 && point_in_polygon(poly, p2)))) {
    return RayHit{0.0, -1, -d, true};
  }
  if (d.z() < -1e-12 && p.z() >= e.z_top) {
    const double t = (e.z_top - p.z()) / d.z();
    if (point_in_polygon(poly, p2 + t * d2)) offer(t, Vector3d::UnitZ(), false);
  }
  if (d.z() > 1e-12 && p.z() <= e.z_bottom) {
    const double t = (e.z_bottom - p.z()) / d.z();
    if (point_in_polygon(poly, p2 + t * d2)) offer(t, -Vector3d::UnitZ(), false);
  }
  return best;
}

/// Evenly spaced samples over [-half, half] including both ends (0 for n = 1).
double sample(double half, int i, int n) { return n > 1 ? -half + 2.0 * half * i / (n - 1) : 0.0; }

template <typename F>
void for_each_hit(const std::vector<FaceProbe>& faces, F&& f) {
  for (const auto& face : faces)
    for (const auto& ray : face.rays)
      if (ray) f(face, *ray);
}

}  // namespace

std::optional<RayHit> cast_ray(const ModelObject& object, const Vector3d& p_W, const Vector3d& d_W,
                               double t_max) {
  std::optional<RayHit> best;
  for (size_t k = 0; k < object.extrusions.size(); ++k) {
    auto hit = cast_ray_extrusion(object.extrusions[k], p_W, d_W, t_max);
    if (hit && (!best || hit->gap < best->gap)) {
      hit->extrusion = static_cast<int>(k);
      best = hit;
    }
  }
  if (best) best->point_W = p_W + best->gap * d_W;
  return best;
}

namespace {

/// The pad probe over the grid (or its coarse subset); rays of `reuse` (a
/// coarse probe) are copied instead of cast.
std::vector<FaceProbe> probe(const ModelObject& object, const GripperSpec& gripper, const Eigen::Isometry3d& X_WG,
                             double opening, const PlanParams& params, PadSamples samples,
                             const std::vector<FaceProbe>* reuse) {
  struct Face {
    int side;
    double x_centre;
    double y_face;
    double y_direction;
  };
  const double s = gripper.finger_spacing / 2;
  const Face layout[3] = {{0, 0.0, -opening / 2, 1.0}, {1, -s, opening / 2, -1.0}, {1, s, opening / 2, -1.0}};
  const int nx = params.pad_rays_across;
  const int nz = params.pad_rays_along;
  std::vector<FaceProbe> faces;
  faces.reserve(3);
  for (size_t f = 0; f < 3; ++f) {
    const Face& face = layout[f];
    FaceProbe probe;
    probe.side = face.side;
    probe.direction_W = X_WG.linear() * Vector3d(0.0, face.y_direction, 0.0);
    probe.rays.reserve(static_cast<size_t>(nx * nz));
    size_t reused = 0;
    for (int i = 0; i < nx; ++i) {
      for (int j = 0; j < nz; ++j) {
        const bool coarse = coarse_sample(i, nx) && coarse_sample(j, nz);
        if (samples == PadSamples::Coarse && !coarse) continue;
        if (reuse && coarse) {
          probe.rays.push_back((*reuse)[f].rays.at(reused++));
          continue;
        }
        const Vector3d p_G(face.x_centre + sample(gripper.finger_width / 2, i, nx), face.y_face,
                           sample(gripper.finger_length / 2, j, nz));
        probe.rays.push_back(cast_ray(object, X_WG * p_G, probe.direction_W, opening));
      }
    }
    faces.push_back(std::move(probe));
  }
  return faces;
}

}  // namespace

std::vector<FaceProbe> probe_pads(const ModelObject& object, const GripperSpec& gripper,
                                  const Eigen::Isometry3d& X_WG, double opening,
                                  const PlanParams& params, PadSamples samples) {
  return probe(object, gripper, X_WG, opening, params, samples, nullptr);
}

std::vector<FaceProbe> complete_probe(const ModelObject& object, const GripperSpec& gripper,
                                      const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                                      const std::vector<FaceProbe>& coarse) {
  return probe(object, gripper, X_WG, opening, params, PadSamples::All, &coarse);
}

bool has_contact(const std::vector<FaceProbe>& faces) {
  bool side_hit[2] = {false, false};
  for_each_hit(faces, [&](const FaceProbe& face, const RayHit&) { side_hit[face.side] = true; });
  return side_hit[0] && side_hit[1];
}

double clearance(const std::vector<FaceProbe>& faces) {
  double c = std::numeric_limits<double>::infinity();
  for_each_hit(faces, [&](const FaceProbe&, const RayHit& hit) { c = std::min(c, hit.gap); });
  return c;
}

double centroid_distance(const ModelObject& object, const Eigen::Isometry3d& X_WG) {
  return (X_WG.translation() - object.centroid_W).norm();
}

double grasp_height(const Eigen::Isometry3d& X_WG) { return X_WG.translation().z(); }

double contact_angle(const RayHit& hit, const Vector3d& direction_W) {
  const Vector3d inward = -hit.normal_W;
  const Vector3d c = direction_W.cross(inward);
  const double cosine = direction_W.dot(inward);
  return hit.wall ? std::atan2(c.z(), cosine) : std::atan2(c.norm(), cosine);
}

double angle_stddev(const std::vector<FaceProbe>& faces) {
  std::vector<double> angles;
  for_each_hit(faces, [&](const FaceProbe& face, const RayHit& hit) {
    angles.push_back(contact_angle(hit, face.direction_W));
  });
  if (angles.size() < 2) return 0.0;
  double mean = 0.0;
  for (double a : angles) mean += a;
  mean /= static_cast<double>(angles.size());
  double var = 0.0;
  for (double a : angles) var += (a - mean) * (a - mean);
  return std::sqrt(var / static_cast<double>(angles.size()));
}

double clearance_deviation(const std::vector<FaceProbe>& faces) {
  double deviation = 0.0;
  for (const auto& face : faces) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const auto& ray : face.rays) {
      if (!ray) continue;
      lo = std::min(lo, ray->gap);
      hi = std::max(hi, ray->gap);
    }
    if (hi >= lo) deviation = std::max(deviation, hi - lo);
  }
  return deviation;
}

int surface_contact(const std::vector<FaceProbe>& faces, double tolerance) {
  double side_min[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for_each_hit(faces, [&](const FaceProbe& face, const RayHit& hit) {
    side_min[face.side] = std::min(side_min[face.side], hit.gap);
  });
  std::set<int> touched;
  for_each_hit(faces, [&](const FaceProbe& face, const RayHit& hit) {
    if (hit.gap <= side_min[face.side] + tolerance) touched.insert(hit.extrusion);
  });
  return static_cast<int>(touched.size());
}

namespace {

/// Smallest gap of each side (single, pair); +inf for a side without hits.
std::array<double, 2> side_min_gaps(const std::vector<FaceProbe>& faces) {
  std::array<double, 2> side_min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  for_each_hit(faces, [&](const FaceProbe& face, const RayHit& hit) {
    side_min[face.side] = std::min(side_min[face.side], hit.gap);
  });
  return side_min;
}

}  // namespace

double friction_alignment(const std::vector<FaceProbe>& faces, double friction, double tolerance) {
  const std::array<double, 2> side_min = side_min_gaps(faces);
  double worst = 0.0;
  for_each_hit(faces, [&](const FaceProbe& face, const RayHit& hit) {
    if (hit.gap <= side_min[face.side] + tolerance)
      worst = std::max(worst, std::abs(contact_angle(hit, face.direction_W)));
  });
  if (worst == 0.0) return 0.0;
  const double cone = std::atan(std::max(friction, 0.0));
  return cone > 0.0 ? worst / cone : std::numeric_limits<double>::infinity();
}

namespace {

/// Calls f(face index, ray index, hit) for every touched hit: gap within
/// `tolerance` of the smallest gap of its side.
template <typename F>
void for_each_touched(const std::vector<FaceProbe>& faces, double tolerance, F&& f) {
  const std::array<double, 2> side_min = side_min_gaps(faces);
  for (size_t i = 0; i < faces.size(); ++i)
    for (size_t k = 0; k < faces[i].rays.size(); ++k) {
      const auto& ray = faces[i].rays[k];
      if (ray && ray->gap <= side_min[faces[i].side] + tolerance) f(i, k, *ray);
    }
}

/// Touched hits of one side on one plane of one extrusion, with their
/// coordinates in that plane.
struct ContactGroup {
  int side = 0;
  int extrusion = -1;
  Vector3d normal_W = Vector3d::Zero();  ///< outward
  Vector3d origin_W = Vector3d::Zero();  ///< the first hit point, on the plane
  Vector3d u_W = Vector3d::Zero(), v_W = Vector3d::Zero();  ///< orthonormal basis of the plane
  std::vector<Vector2d> in_plane;
  std::vector<Vector3d> points_W;
};

/// A new group for `hit` of `side`.
ContactGroup contact_group(int side, const RayHit& hit) {
  ContactGroup g{side, hit.extrusion, hit.normal_W, hit.point_W, Vector3d::Zero(), Vector3d::Zero(), {}, {}};
  g.u_W = hit.normal_W.unitOrthogonal();
  g.v_W = hit.normal_W.cross(g.u_W);
  return g;
}

}  // namespace

std::vector<PadContact> pad_contacts(const std::vector<FaceProbe>& faces, double tolerance) {
  std::vector<ContactGroup> groups;
  for_each_touched(faces, tolerance, [&](size_t face, size_t, const RayHit& hit) {
    const int side = faces[face].side;
    auto g = std::find_if(groups.begin(), groups.end(), [&](const ContactGroup& c) {
      return c.side == side && c.extrusion == hit.extrusion && c.normal_W == hit.normal_W &&
             std::abs(c.normal_W.dot(hit.point_W - c.origin_W)) <= 1e-9;
    });
    if (g == groups.end()) g = groups.insert(groups.end(), contact_group(side, hit));
    const Vector3d d = hit.point_W - g->origin_W;
    g->in_plane.emplace_back(d.dot(g->u_W), d.dot(g->v_W));
    g->points_W.push_back(hit.point_W);
  });
  std::vector<PadContact> contacts;
  for (const ContactGroup& g : groups)
    for (const Vector2d& corner : convex_hull(g.in_plane)) {
      const size_t i = static_cast<size_t>(std::find(g.in_plane.begin(), g.in_plane.end(), corner) - g.in_plane.begin());
      contacts.push_back({g.points_W[i], -g.normal_W});
    }
  return contacts;
}

double contact_area(const std::vector<FaceProbe>& faces, const GripperSpec& gripper, const PlanParams& params,
                    double tolerance) {
  int touched[2] = {0, 0};
  for_each_touched(faces, tolerance, [&](size_t face, size_t, const RayHit&) { ++touched[faces[face].side]; });
  const double cell = gripper.finger_width * gripper.finger_length / (params.pad_rays_across * params.pad_rays_along);
  return std::min(touched[0], touched[1]) * cell;
}

double grasp_depth(const std::vector<FaceProbe>& faces, const GripperSpec& gripper, const PlanParams& params) {
  const size_t nz = static_cast<size_t>(params.pad_rays_along);
  size_t first = nz;
  size_t last = 0;
  for (const auto& face : faces)
    for (size_t k = 0; k < face.rays.size(); ++k) {
      if (!face.rays[k]) continue;
      first = std::min(first, k % nz);
      last = std::max(last, k % nz);
    }
  return first < nz ? static_cast<double>(last - first + 1) * gripper.finger_length / static_cast<double>(nz) : 0.0;
}

double gravity_torque(const ModelObject& object, const Eigen::Isometry3d& X_WG) {
  const Vector3d arm = object.centroid_W - X_WG.translation();
  return std::abs(arm.cross(-Vector3d::UnitZ()).dot(X_WG.linear().col(1)));
}

CriteriaValues pose_criteria(const ModelObject& object, const Eigen::Isometry3d& X_WG) {
  CriteriaValues v;
  v.centroid_distance = centroid_distance(object, X_WG);
  v.height = grasp_height(X_WG);
  v.gravity_torque = gravity_torque(object, X_WG);
  return v;
}

double bound_score(const CriteriaValues& optimistic, const CriteriaWeights& weights, FingerInterface interface) {
  return weighted_score(normalise(optimistic, weights, interface), weights.weights);
}

CriteriaValues cheap_optimistic(const CriteriaValues& pose_values, int extrusion_count,
                                const CriteriaWeights& weights) {
  CriteriaValues v;  // angle_stddev, clearance_deviation, friction_alignment 0: their best scores
  v.height = pose_values.height;
  v.centroid_distance = pose_values.centroid_distance;
  v.gravity_torque = pose_values.gravity_torque;
  v.clearance = weights.clearance_max;  // the peak of the clearance score (exactly 1)
  v.surface_contact = extrusion_count;
  v.wrench_quality = std::numeric_limits<double>::infinity();  // the three scores' best (1)
  v.contact_area = std::numeric_limits<double>::infinity();
  v.grasp_depth = std::numeric_limits<double>::infinity();
  return v;
}

double score_upper_bound(const CriteriaValues& pose_values, int extrusion_count, const CriteriaWeights& weights,
                         FingerInterface interface) {
  return bound_score(cheap_optimistic(pose_values, extrusion_count, weights), weights, interface);
}

double angle_stddev_lower_bound(const std::vector<FaceProbe>& coarse, int max_hits) {
  std::vector<double> angles;
  for_each_hit(coarse, [&](const FaceProbe& face, const RayHit& hit) {
    angles.push_back(contact_angle(hit, face.direction_W));
  });
  const double k = static_cast<double>(angles.size());
  if (angles.size() < 2 || max_hits < 2) return 0.0;
  double mean = 0.0;
  for (double a : angles) mean += a;
  mean /= k;
  double squares = 0.0;  // k times the coarse variance
  for (double a : angles) squares += (a - mean) * (a - mean);
  // Rounding: the full stddev may come out exactly 0 where the subset's leaves a residue.
  return std::max(0.0, (1.0 - 1e-9) * std::sqrt(squares / std::max(k, static_cast<double>(max_hits))) - 1e-12);
}

int surface_contact_upper_bound(const ModelObject& object, const GripperSpec& gripper,
                                const Eigen::Isometry3d& X_WG, double opening,
                                const std::vector<FaceProbe>& coarse, double tolerance) {
  const std::array<double, 2> side_min = side_min_gaps(coarse);
  // Depth (along the closing direction, from the face) within which a touched hit lies.
  auto depth = [&](int side) { return std::min(side_min[side] + tolerance, opening); };
  const double half_x[2] = {gripper.finger_width / 2, gripper.finger_spacing / 2 + gripper.finger_width / 2};
  OrientedBox swept[2];
  for (int side = 0; side < 2; ++side) {
    const double d = depth(side);
    const double y_centre = side == 0 ? -opening / 2 + d / 2 : opening / 2 - d / 2;
    swept[side].X_WB = X_WG * Eigen::Translation3d(0.0, y_centre, 0.0);
    swept[side].half_extents =
        Vector3d(half_x[side], d / 2, gripper.finger_length / 2) + Vector3d::Constant(kReachMargin);
  }
  int n = 0;
  for (const auto& e : object.extrusions) n += box_extrusion_overlap(swept[0], e) || box_extrusion_overlap(swept[1], e);
  return n;
}

CoarseStage coarse_stage(const SurfaceModel& model, const ModelBounds& bounds, const ModelObject& object,
                         const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                         const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                         double contact_tolerance, const CriteriaValues& cheap, const ApproachPath& path) {
  CoarseStage stage;
  stage.collision = approach_phase(model, bounds, obstacles, gripper, X_WG, opening, path);
  stage.faces = probe_pads(object, gripper, X_WG, opening, params, PadSamples::Coarse);
  stage.contact = has_contact(stage.faces);
  stage.clearance_upper = clearance(stage.faces);
  CriteriaValues& v = stage.optimistic;
  v = cheap;
  v.clearance = std::min(cheap.clearance, stage.clearance_upper);
  v.clearance_deviation = std::max(cheap.clearance_deviation, clearance_deviation(stage.faces));
  int coarse_rays = 0;
  int coarse_hits = 0;
  for (const auto& face : stage.faces)
    for (const auto& ray : face.rays) {
      ++coarse_rays;
      coarse_hits += ray.has_value();
    }
  // The full probe's hits: the coarse hits and at most every ray not yet cast.
  const int max_hits = coarse_hits + 3 * params.pad_rays_across * params.pad_rays_along - coarse_rays;
  v.angle_stddev = std::max(cheap.angle_stddev, angle_stddev_lower_bound(stage.faces, max_hits));
  v.surface_contact = std::min(
      cheap.surface_contact,
      surface_contact_upper_bound(object, gripper, X_WG, opening, stage.faces, contact_tolerance));
  return stage;
}

Evaluation evaluate_criteria(const SurfaceModel& model, const ModelObject& object,
                             const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                             const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                             double contact_tolerance, const ApproachPath& path) {
  return evaluate_criteria(model, model_bounds(model), object, obstacles, gripper, X_WG, opening, params,
                           contact_tolerance, nullptr, path);
}

Evaluation evaluate_criteria(const SurfaceModel& model, const ModelBounds& bounds, const ModelObject& object,
                             const std::vector<ObstacleSpec>& obstacles, const GripperSpec& gripper,
                             const Eigen::Isometry3d& X_WG, double opening, const PlanParams& params,
                             double contact_tolerance, const CoarseStage* coarse, const ApproachPath& path) {
  Evaluation result;
  CriteriaValues& v = result.values;
  v = pose_criteria(object, X_WG);
  std::vector<FaceProbe> faces = coarse ? complete_probe(object, gripper, X_WG, opening, params, coarse->faces)
                                        : probe_pads(object, gripper, X_WG, opening, params);
  result.collision = coarse ? coarse->collision : approach_phase(model, bounds, obstacles, gripper, X_WG, opening, path);
  if (result.collision == CollisionPhase::None &&
      lift_collision(model, bounds, object, obstacles, gripper, X_WG, opening, closed_opening(faces, gripper, opening),
                     path))
    result.collision = CollisionPhase::Lift;
  v.collision = result.collision != CollisionPhase::None;
  v.clearance = clearance(faces);
  v.angle_stddev = angle_stddev(faces);
  v.clearance_deviation = clearance_deviation(faces);
  v.surface_contact = surface_contact(faces, contact_tolerance);
  v.friction_alignment = friction_alignment(faces, gripper.friction, contact_tolerance);
  v.contact_area = contact_area(faces, gripper, params, contact_tolerance);
  v.grasp_depth = grasp_depth(faces, gripper, params);
  result.contact = has_contact(faces);
  result.faces = std::move(faces);
  return result;
}

}  // namespace plan_detail

CriteriaScores normalise(const CriteriaValues& v, const CriteriaWeights& w) {
  return normalise(v, w, FingerInterface::Flat);
}

CriteriaScores normalise(const CriteriaValues& v, const CriteriaWeights& w, FingerInterface interface) {
  auto unit = [](double x) { return std::clamp(x, 0.0, 1.0); };
  const double angle_scale =
      w.angle_stddev_scale * (interface == FingerInterface::Grooved ? w.grooved_angle_stddev_factor : 1.0);
  const double deviation_scale =
      w.clearance_deviation_scale * (interface == FingerInterface::Padded ? w.padded_clearance_deviation_factor : 1.0);
  CriteriaScores s;
  const double c = v.clearance / w.clearance_max;
  s.clearance = std::isfinite(c) ? unit(c <= 1.0 ? c : 2.0 - c) : 0.0;
  s.centroid_distance = 1.0 - unit(v.centroid_distance / w.centroid_distance_scale);
  s.height = unit(v.height / w.height_scale);
  s.angle_stddev = 1.0 - unit(v.angle_stddev / angle_scale);
  s.clearance_deviation = 1.0 - unit(v.clearance_deviation / deviation_scale);
  s.surface_contact = unit(v.surface_contact / w.surface_contact_scale);
  const double f = v.friction_alignment / w.friction_alignment_scale;
  s.friction_alignment = std::isnan(f) ? 0.0 : 1.0 - unit(f);
  s.gravity_torque = 1.0 - unit(v.gravity_torque / w.gravity_torque_scale);
  const double q = v.wrench_quality / w.wrench_quality_scale;
  s.wrench_quality = std::isnan(q) ? 0.0 : unit(q);  // NaN: not computed
  s.contact_area = unit(v.contact_area / w.contact_area_scale);
  s.grasp_depth = unit(v.grasp_depth / w.grasp_depth_scale);
  return s;
}

double weighted_score(const CriteriaScores& s, const CriterionWeights& w) {
  const double sum = w.clearance + w.centroid_distance + w.height + w.angle_stddev +
                     w.clearance_deviation + w.surface_contact + w.friction_alignment + w.gravity_torque +
                     w.wrench_quality + w.contact_area + w.grasp_depth;
  if (!(sum > 0.0)) throw std::invalid_argument("criterion weights must sum to > 0, got " + std::to_string(sum));
  return (w.clearance * s.clearance + w.centroid_distance * s.centroid_distance + w.height * s.height +
          w.angle_stddev * s.angle_stddev + w.clearance_deviation * s.clearance_deviation +
          w.surface_contact * s.surface_contact + w.friction_alignment * s.friction_alignment +
          w.gravity_torque * s.gravity_torque + w.wrench_quality * s.wrench_quality +
          w.contact_area * s.contact_area + w.grasp_depth * s.grasp_depth) /
         sum;
}

}  // namespace graspcell
