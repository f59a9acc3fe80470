// Wrench-space grasp quality (Ferrari and Canny 1992, as GraspIt! computes
// it): friction cones linearised into edges, the convex hull of the contact
// wrenches by Qhull, epsilon the smallest facet distance from the origin.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include <Eigen/SVD>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include "plan/criteria.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector3d;

/// Relative singular-value threshold under which a wrench set does not span 6-D.
constexpr double kRankTolerance = 1e-9;

/// True if the wrenches span all six dimensions.
bool full_rank(const std::vector<Wrench>& wrenches) {
  Eigen::Matrix<double, 6, Eigen::Dynamic> m(6, static_cast<Eigen::Index>(wrenches.size()));
  for (size_t i = 0; i < wrenches.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = wrenches[i];
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(m).singularValues();
  return s(5) > kRankTolerance * s(0);
}

/// Hull facets' smallest distance from the origin (negative if the origin is
/// outside one), or nullopt if Qhull fails (a flat input it cannot hull).
std::optional<double> min_facet_distance(const std::vector<Wrench>& wrenches) {
  std::vector<coordT> points;
  points.reserve(6 * wrenches.size());
  for (const Wrench& w : wrenches) points.insert(points.end(), w.data(), w.data() + 6);
  static FILE* const sink = std::fopen("/dev/null", "w");  // Qhull's messages on a flat input
  qhT context;
  qhT* qh = &context;
  qh_zero(qh, sink);
  // Joggled input (QJ, as GraspIt! calls Qhull): simplicial facets without
  // merging, several times faster than Qt on the 30-100 wrenches of a grasp;
  // the joggle (about 1e-11 relative) is far below the criterion's meaning.
  char options[] = "qhull QJ";
  const int status = qh_new_qhull(qh, 6, static_cast<int>(wrenches.size()), points.data(), False, options, nullptr,
                                  sink);
  std::optional<double> distance;
  if (status == 0) {
    double d = std::numeric_limits<double>::infinity();
    facetT* facet;
    FORALLfacets { d = std::min(d, -facet->offset); }  // unit outward normal: n . x + offset = 0
    distance = d;
  }
  qh_freeqhull(qh, !qh_ALL);
  int long_left = 0;
  int long_total = 0;
  qh_memfreeshort(qh, &long_left, &long_total);
  return distance;
}

}  // namespace

double torque_scale(const ModelObject& object) {
  double rho = 0.0;
  for (const Extrusion& e : object.extrusions)
    for (const Eigen::Vector2d& v : e.polygon)
      for (double z : {e.z_bottom, e.z_top}) rho = std::max(rho, (Vector3d(v.x(), v.y(), z) - object.centroid_W).norm());
  return rho > 0.0 ? rho : 1.0;
}

std::vector<Wrench> contact_wrenches(const std::vector<PadContact>& contacts, const Vector3d& centre_W,
                                     double friction, double rho, int edges) {
  const double mu = std::max(friction, 0.0);
  const int per_contact = mu > 0.0 ? std::max(edges, 1) : 1;
  std::vector<Wrench> wrenches;
  wrenches.reserve(contacts.size() * static_cast<size_t>(per_contact));
  for (const PadContact& c : contacts) {
    const Vector3d& n = c.normal_W;
    Vector3d t1 = n.cross(Vector3d::UnitZ());
    if (t1.norm() < 1e-9) t1 = n.cross(Vector3d::UnitX());
    t1.normalize();
    const Vector3d t2 = n.cross(t1);
    const Vector3d arm = c.point_W - centre_W;
    for (int k = 0; k < per_contact; ++k) {
      const double theta = 2.0 * M_PI * k / per_contact;
      const Vector3d f = n + mu * (std::cos(theta) * t1 + std::sin(theta) * t2);
      Wrench w;
      w << f, arm.cross(f) / rho;
      wrenches.push_back(w);
    }
  }
  return wrenches;
}

double wrench_hull_radius(const std::vector<Wrench>& wrenches) {
  if (wrenches.size() < 7 || !full_rank(wrenches)) return 0.0;
  const std::optional<double> d = min_facet_distance(wrenches);
  return d && *d > 0.0 ? *d : 0.0;
}

double wrench_quality(const ModelObject& object, const std::vector<FaceProbe>& faces, double friction,
                      double tolerance, int edges) {
  return wrench_hull_radius(contact_wrenches(pad_contacts(faces, tolerance), object.centroid_W, friction,
                                             torque_scale(object), edges));
}

}  // namespace graspcell::plan_detail
