/// Criteria 10-12: wrench-space quality (Ferrari-Canny epsilon), pad contact
/// area and grasp depth, against hand-worked cases and, for epsilon, an
/// independent brute-force hull.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "fixtures.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector3d;
using test::box_object;

constexpr double kTol = 1e-12;

using test::PadRig;


/// Epsilon by enumerating every 6-subset's hyperplane: those with all
/// wrenches on one side support the hull, and the facets are among them;
/// the smallest signed offset (origin side positive), clamped at 0.
double brute_force_radius(const std::vector<Wrench>& w) {
  const size_t n = w.size();
  double best = std::numeric_limits<double>::infinity();
  std::vector<size_t> idx = {0, 1, 2, 3, 4, 5};
  for (;;) {
    Eigen::Matrix<double, 6, 7> a;  // rows [w_i, -1]: a . w_i - b = 0
    for (int r = 0; r < 6; ++r) a.row(r) << w[idx[static_cast<size_t>(r)]].transpose(), -1.0;
    const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 7>> svd(a, Eigen::ComputeFullV);
    if (svd.singularValues()(5) > 1e-9 * svd.singularValues()(0)) {
      Eigen::Matrix<double, 7, 1> h = svd.matrixV().col(6);
      const double norm = h.head<6>().norm();
      if (norm > 1e-12) {
        h /= norm;
        double lo = 0, hi = 0;
        for (const Wrench& x : w) {
          const double s = h.head<6>().dot(x) - h(6);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
        if (hi <= 1e-9) best = std::min(best, h(6));     // all below: offset b
        if (lo >= -1e-9) best = std::min(best, -h(6));  // all above: flip
      }
    }
    int k = 5;  // next combination
    while (k >= 0 && idx[static_cast<size_t>(k)] == n - 6 + static_cast<size_t>(k)) --k;
    if (k < 0) break;
    ++idx[static_cast<size_t>(k)];
    for (int j = k + 1; j < 6; ++j) idx[static_cast<size_t>(j)] = idx[static_cast<size_t>(j - 1)] + 1;
  }
  return std::isfinite(best) ? std::max(best, 0.0) : 0.0;
}

/// Contacts of two opposed pads on the faces y = -a and y = +a of a body
/// centred at the origin, at the given (x, z) spots of each pad.
std::vector<PadContact> opposed(double a, const std::vector<Eigen::Vector2d>& spots) {
  std::vector<PadContact> c;
  for (const auto& s : spots) {
    c.push_back({Vector3d(s.x(), -a, s.y()), Vector3d::UnitY()});
    c.push_back({Vector3d(s.x(), a, s.y()), -Vector3d::UnitY()});
  }
  return c;
}

TEST(WrenchQuality, SingleContactIsZero) {
  // One contact's wrenches are a linear image of its forces: rank 3.
  const auto w = contact_wrenches({{Vector3d(0, -0.02, 0), Vector3d::UnitY()}}, Vector3d::Zero(), 0.8, 0.05);
  EXPECT_EQ(w.size(), static_cast<size_t>(kFrictionConeEdges));
  EXPECT_EQ(wrench_hull_radius(w), 0.0);
}

TEST(WrenchQuality, TwoOpposedPointContactsAreZero) {
  // Two frictional point contacts on opposite faces of a box cannot resist a
  // torque about the line through them (tau . y = ((0, +-a, 0) x f) . y = 0
  // for every force): the wrenches span five dimensions only, epsilon 0 for
  // any friction, edges and torque scale.
  for (double mu : {0.3, 0.8, 2.0})
    for (int edges : {4, 8, 16})
      EXPECT_EQ(wrench_hull_radius(contact_wrenches(opposed(0.02, {{0, 0}}), Vector3d::Zero(), mu, 0.05, edges)), 0.0)
          << mu << " " << edges;
}

TEST(WrenchQuality, FrictionlessOpposedContactsAreZero) {
  // Without friction each contact pushes along +-y only: no force along x or
  // z resists, epsilon 0 however spread the contacts are.
  const auto c = opposed(0.02, {{-0.01, -0.02}, {0.01, -0.02}, {-0.01, 0.02}, {0.01, 0.02}});
  const auto w = contact_wrenches(c, Vector3d::Zero(), 0.0, 0.05);
  EXPECT_EQ(w.size(), c.size());  // one wrench (the normal) per contact
  EXPECT_EQ(wrench_hull_radius(w), 0.0);
}

TEST(WrenchQuality, SpreadContactsResistEveryWrench) {
  // Two opposed pads, each touching at two points spread along z: the
  // spread resists the torque about the closing axis (tau_y = z f_x), so the
  // wrenches span 6-D and the origin is inside. Qhull's facet distance
  // equals an independent brute-force hull's.
  const double rho = 0.05;
  const auto w = contact_wrenches(opposed(0.02, {{0, -0.02}, {0, 0.02}}), Vector3d::Zero(), 0.8, rho, 4);
  ASSERT_EQ(w.size(), 16u);
  const double eps = wrench_hull_radius(w);
  EXPECT_GT(eps, 0.0);
  EXPECT_NEAR(eps, brute_force_radius(w), 1e-7);
  // Upper bound by hand: along u = torque about y, the support is the largest
  // tau_y / rho = z mu / rho over the edges (f_x = +-mu with edges along x
  // and z), 0.02 x 0.8 / 0.05 = 0.32.
  EXPECT_LE(eps, 0.02 * 0.8 / rho + 1e-12);
  // More friction, a wider spread: a larger ball fits.
  EXPECT_GT(wrench_hull_radius(contact_wrenches(opposed(0.02, {{0, -0.02}, {0, 0.02}}), Vector3d::Zero(), 1.2, rho, 4)),
            eps);
  EXPECT_GT(wrench_hull_radius(contact_wrenches(opposed(0.02, {{0, -0.04}, {0, 0.04}}), Vector3d::Zero(), 0.8, rho, 4)),
            eps);
  // Diagonal spots, three edges: still the brute-force value.
  const auto square = contact_wrenches(opposed(0.02, {{-0.01, -0.02}, {0.01, 0.02}}), Vector3d::Zero(), 0.8, rho, 3);
  EXPECT_NEAR(wrench_hull_radius(square), brute_force_radius(square), 1e-7);
}

TEST(WrenchQuality, OffCentreGraspHasSmallerEpsilon) {
  // The same contacts about a centre 3 cm away along z: gravity's torque
  // about the contacts is harder to resist one way, epsilon drops.
  const auto c = opposed(0.02, {{0, -0.02}, {0, 0.02}});
  const double centred = wrench_hull_radius(contact_wrenches(c, Vector3d::Zero(), 0.8, 0.05, 4));
  const double off = wrench_hull_radius(contact_wrenches(c, Vector3d(0, 0, 0.03), 0.8, 0.05, 4));
  EXPECT_LT(off, centred);
}

TEST(PadContacts, FlatFacesReduceToTheirCorners) {
  // A 0.10 x 0.04 x 0.05 box between the pads: every face's 5 x 4 hitting
  // rays touch one wall (gap 0.03 each side); each side keeps the four
  // corners of its rays' hull on that wall (the single pad |x| <= 0.01, the
  // pair's two pads together |x| <= 0.035), 8 contacts, normals into the box.
  const PadRig s;
  const auto faces = s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.05));
  const auto contacts = pad_contacts(faces, 0.003);
  ASSERT_EQ(contacts.size(), 8u);
  for (const PadContact& c : contacts) {
    EXPECT_NEAR(std::abs(c.point_W.y()), 0.02, kTol);
    EXPECT_TRUE(c.normal_W.isApprox(Vector3d(0, c.point_W.y() < 0 ? 1 : -1, 0)));
    EXPECT_NEAR(std::abs(c.point_W.x()), c.point_W.y() < 0 ? 0.01 : 0.035, kTol);
    const double z = c.point_W.z();
    EXPECT_TRUE(std::abs(z - 0.04) < kTol || std::abs(z - 0.005) < kTol) << z;
  }
  // Box grasps: frictional pads give a positive epsilon, frictionless ones 0.
  const ModelObject box = box_object(0, 0, 0, 0.10, 0.04, 0.05);
  EXPECT_GT(wrench_quality(box, faces, 0.8, 0.003), 0.0);
  EXPECT_EQ(wrench_quality(box, faces, 0.0, 0.003), 0.0);
  // The corners give the same epsilon as every touched ray (inner ones add
  // nothing), up to Qhull's joggle of the input (QJ, about 1e-11 relative per coordinate).
  std::vector<PadContact> all;
  for (const auto& f : faces)
    for (const auto& r : f.rays)
      if (r) all.push_back({r->point_W, -r->normal_W});
  EXPECT_NEAR(wrench_hull_radius(contact_wrenches(all, box.centroid_W, 0.8, torque_scale(box))),
              wrench_quality(box, faces, 0.8, 0.003), 1e-7);
}

TEST(TorqueScale, LargestVertexDistanceFromTheCentroid) {
  // Box 0.06 x 0.04 x 0.05, centroid (0, 0, 0.025): corner distance
  // sqrt(0.03^2 + 0.02^2 + 0.025^2).
  EXPECT_NEAR(torque_scale(box_object(0, 0, 0, 0.06, 0.04, 0.05)), std::sqrt(0.03 * 0.03 + 0.02 * 0.02 + 0.025 * 0.025),
              kTol);
  EXPECT_EQ(torque_scale(ModelObject{}), 1.0);
}

TEST(ContactArea, Table) {
  const PadRig s;
  const double cell = 0.02 * 0.07 / 35;  // one ray's share of a pad
  // All rays of rows 3..6 touch: the single face 20 cells, the pair 40; the smaller 20.
  EXPECT_NEAR(contact_area(s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.05)), s.gripper, s.params, 0.003), 20 * cell,
              kTol);
  // A box only 0.02 wide along x: the pair fingers (|x| >= 0.015) see nothing: 0.
  EXPECT_EQ(contact_area(s.probe(box_object(0, 0, 0, 0.02, 0.04, 0.05)), s.gripper, s.params, 0.003), 0.0);
  // Shifted 5 mm towards the single finger: its face touches (gap 0.025),
  // the pair's gap 0.035 is its own side's minimum, so both still touch fully.
  EXPECT_NEAR(contact_area(s.probe(box_object(0, 0, -0.005, 0.10, 0.04, 0.05)), s.gripper, s.params, 0.003),
              20 * cell, kTol);
  // A step 5 mm deeper on the single side's lower half (0.02 tall): only the
  // rows that meet the nearer face touch within 3 mm, rows 5..6: 10 cells.
  const ModelObject step = test::make_object(0, {Extrusion{test::rectangle(0, 0, 0.10, 0.04), 0.0, 0.05},
                                                 Extrusion{test::rectangle(0, -0.025, 0.10, 0.01), 0.0, 0.02}});
  EXPECT_NEAR(contact_area(s.probe(step), s.gripper, s.params, 0.003), 10 * cell, kTol);
}

TEST(GraspDepth, Table) {
  const PadRig s;
  // 0.05 tall: rows 3..6 hit, 4 rows of 0.01 m.
  EXPECT_NEAR(grasp_depth(s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.05)), s.gripper, s.params), 0.04, kTol);
  // Taller than the pads: every row, capped at the finger length 0.07.
  EXPECT_NEAR(grasp_depth(s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.20)), s.gripper, s.params), 0.07, kTol);
  // Nothing between the pads: 0.
  EXPECT_EQ(grasp_depth(s.probe(box_object(0, 0.5, 0.5, 0.02, 0.02, 0.05)), s.gripper, s.params), 0.0);
  // 0.01 tall: only row 6 (z 0.005) meets it, one row.
  EXPECT_NEAR(grasp_depth(s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.01)), s.gripper, s.params), 0.01, kTol);
}

TEST(ExtraCriteria, NormaliseAndLeaveTheDefaultScoreAlone) {
  const CriteriaWeights w;  // scales 0.5, 0.0014 m^2, 0.07 m; weights 0
  CriteriaValues v;
  v.wrench_quality = 0.25;
  v.contact_area = 0.0007;
  v.grasp_depth = 0.105;
  const CriteriaScores s = normalise(v, w);
  EXPECT_NEAR(s.wrench_quality, 0.5, kTol);
  EXPECT_NEAR(s.contact_area, 0.5, kTol);
  EXPECT_NEAR(s.grasp_depth, 1.0, kTol);
  CriteriaValues other = v;
  other.wrench_quality = 0.0;
  other.contact_area = 0.0;
  other.grasp_depth = 0.0;
  EXPECT_EQ(weighted_score(s, w.weights), weighted_score(normalise(other, w), w.weights));  // weight 0: bit for bit
  CriterionWeights only;
  only.clearance = only.centroid_distance = only.height = only.angle_stddev = only.clearance_deviation =
      only.surface_contact = 0.0;
  only.wrench_quality = 1.0;
  only.grasp_depth = 1.0;
  EXPECT_NEAR(weighted_score(s, only), 0.75, kTol);
}

}  // namespace
}  // namespace graspcell::plan_detail
