/// Criteria 2-7 (pad rays) and the normalisation: tables of hand-worked cases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fixtures.hpp"

namespace graspcell::plan_detail {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using test::box_object;
using test::rectangle;

constexpr double kTol = 1e-12;  // exact arithmetic up to rounding of m-scale values
constexpr double kDeg = M_PI / 180.0;

using test::PadRig;


TEST(CastRay, Table) {
  const ModelObject box = box_object(0, 0, 0, 0.04, 0.04, 0.05);
  const Vector3d x = Vector3d::UnitX();
  {
    const auto hit = cast_ray(box, {-0.1, 0, 0.01}, x, 1.0);  // wall x = -0.02: 0.08 away
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->gap, 0.08, kTol);
    EXPECT_TRUE(hit->normal_W.isApprox(-x));
    EXPECT_TRUE(hit->wall);
    EXPECT_EQ(hit->extrusion, 0);
  }
  EXPECT_FALSE(cast_ray(box, {-0.1, 0, 0.06}, x, 1.0));   // passes above the top z = 0.05
  EXPECT_FALSE(cast_ray(box, {-0.1, 0, 0.01}, x, 0.07));  // stops 1 cm short
  EXPECT_FALSE(cast_ray(box, {0.1, 0, 0.01}, x, 1.0));    // points away
  EXPECT_NEAR(cast_ray(box, {0, 0, 0.01}, x, 1.0)->gap, 0.0, kTol);  // starts inside
  {
    const auto hit = cast_ray(box, {0, 0, 0.1}, -Vector3d::UnitZ(), 1.0);  // onto the top cap
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->gap, 0.05, kTol);
    EXPECT_FALSE(hit->wall);
  }
  {
    // Towards the corner (-0.02, -0.02) along the diagonal: 0.03 sqrt(2).
    const auto hit = cast_ray(box, {-0.05, -0.05, 0.01}, Vector3d(1, 1, 0).normalized(), 1.0);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->gap, 0.03 * std::sqrt(2.0), 1e-12);
  }
  {
    // A clockwise copy gives the same hit and outward normal.
    Polygon2 cw = rectangle(0, 0, 0.04, 0.04);
    std::reverse(cw.begin(), cw.end());
    const ModelObject o = test::make_object(0, {Extrusion{cw, 0.0, 0.05}});
    const auto hit = cast_ray(o, {-0.1, 0, 0.01}, x, 1.0);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->gap, 0.08, kTol);
    EXPECT_TRUE(hit->normal_W.isApprox(-x));
  }
  {
    // Two extrusions in a row: the nearer (index 1, wall x = -0.06) is hit first.
    const ModelObject o = test::make_object(0, {Extrusion{rectangle(0, 0, 0.04, 0.04), 0, 0.05},
                                                Extrusion{rectangle(-0.05, 0, 0.02, 0.04), 0, 0.05}});
    const auto hit = cast_ray(o, {-0.1, 0, 0.01}, x, 1.0);
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->extrusion, 1);
    EXPECT_NEAR(hit->gap, 0.04, kTol);
  }
}

struct ClearanceCase {
  const char* name;
  double width;   // box extent along the closing axis y (m)
  double offset;  // box centre y (m)
  double expected;
};

TEST(Clearance, CentredAndOffsetBoxes) {
  // Box 0.10 long along x (covers every pad). Single gap = (offset - w/2) + 0.05,
  // pair gap = 0.05 - (offset + w/2); clearance = the smaller; flat faces: deviation 0.
  const ClearanceCase cases[] = {
      {"0.04 centred", 0.04, 0.0, 0.03},
      {"0.04 offset 0.01 toward the pair", 0.04, 0.01, 0.02},
      {"0.04 offset 0.01 toward the single", 0.04, -0.01, 0.02},
      {"0.06 centred", 0.06, 0.0, 0.02},
      {"0.098 centred", 0.098, 0.0, 0.001},
  };
  const PadRig s;
  for (const auto& c : cases) {
    const auto faces = s.probe(box_object(0, 0, c.offset, 0.10, c.width, 0.05));
    EXPECT_TRUE(has_contact(faces)) << c.name;
    EXPECT_NEAR(clearance(faces), c.expected, kTol) << c.name;
    EXPECT_NEAR(clearance_deviation(faces), 0.0, kTol) << c.name;
    EXPECT_NEAR(angle_stddev(faces), 0.0, kTol) << c.name;
  }
}

TEST(Clearance, NoContactBetweenThePairFingers) {
  // 0.02 along x (|x| <= 0.01): the single pad meets it, the pair (|x| >= 0.015) does not.
  const PadRig s;
  const auto faces = s.probe(box_object(0, 0, 0, 0.02, 0.04, 0.05));
  EXPECT_FALSE(has_contact(faces));
  EXPECT_NEAR(clearance(faces), 0.03, kTol);  // the single side still measures its gap
  // Nothing between the pads at all: clearance is +inf.
  const auto none = s.probe(box_object(0, 0.5, 0.5, 0.02, 0.02, 0.05));
  EXPECT_FALSE(has_contact(none));
  EXPECT_EQ(clearance(none), std::numeric_limits<double>::infinity());
  EXPECT_EQ(surface_contact(none, 0.003), 0);
}

TEST(ClearanceDeviation, FaceTurnedTenDegrees) {
  // Box 0.20 x 0.04 turned 10 deg about z: its faces are y = x tan10 -+ 0.02/cos10.
  // Over a pad of width w = 0.02 the gap changes by w tan10 (rays include both
  // pad edges), on every pad: deviation = 0.02 tan10 = 0.0035265 m.
  // Smallest gap: pair side at x = 0.035: 0.05 - 0.035 tan10 - 0.02/cos10.
  // Every hit sees the same signed angle (10 deg): stddev 0.
  Polygon2 p = rectangle(0, 0, 0.20, 0.04);
  const Eigen::Rotation2Dd R(10 * kDeg);
  for (auto& v : p) v = R * v;
  const PadRig s;
  const auto faces = s.probe(test::make_object(0, {Extrusion{p, 0.0, 0.05}}));
  const double t = std::tan(10 * kDeg);
  EXPECT_NEAR(clearance_deviation(faces), 0.02 * t, 1e-12);
  EXPECT_NEAR(clearance(faces), 0.05 - 0.035 * t - 0.02 / std::cos(10 * kDeg), 1e-12);
  EXPECT_NEAR(angle_stddev(faces), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(contact_angle(faces[0].rays.back().value(), faces[0].direction_W)), 10 * kDeg, 1e-12);
  EXPECT_NEAR(std::abs(contact_angle(faces[1].rays.back().value(), faces[1].direction_W)), 10 * kDeg, 1e-12);
}

/// A box whose face toward the single finger is a saw of 45-degree teeth:
/// outer vertices (y = -0.02) at x = -0.0075 + 0.02k, inner (y = -0.01) at
/// x = 0.0025 + 0.02k; the pair side is flat at y = 0.02.
Polygon2 saw_polygon() {
  Polygon2 p;
  for (int k = -2; k <= 2; ++k) {
    p.emplace_back(-0.0075 + 0.02 * k, -0.02);
    p.emplace_back(0.0025 + 0.02 * k, -0.01);
  }
  p.emplace_back(0.0525, -0.02);
  p.emplace_back(0.0525, 0.02);
  p.emplace_back(-0.0475, 0.02);
  return p;
}

TEST(AngleStddev, JaggedFace) {
  // The face toward the single finger is a saw of 45-degree teeth: outer
  // vertices (y = -0.02) at x = -0.0075 + 0.02k, inner (y = -0.01) at
  // x = 0.0025 + 0.02k; the pair side is flat at y = 0.02. One row of rays
  // (z = 0.04). Single rays at x = -0.01, -0.005, 0, 0.005, 0.01 land on
  // edges of slope -1, +1, +1, -1, -1 (+-45 deg), gaps 0.0325, 0.0325,
  // 0.0375, 0.0375, 0.0325 (deviation 0.005); the 10 pair rays see 0 deg,
  // gap 0.03. Angles: 3 x a, 2 x (-a), 10 x 0 with a = 45 deg:
  // mean = a/15 = 3 deg, variance = 5 a^2/15 - 9 = 666 deg^2.
  const Polygon2 p = saw_polygon();
  ASSERT_GT(signed_area(p), 0.0);
  PadRig s;
  s.params.pad_rays_along = 1;
  const auto faces = s.probe(test::make_object(0, {Extrusion{p, 0.0, 0.05}}));
  EXPECT_NEAR(angle_stddev(faces), std::sqrt(666.0) * kDeg, 1e-12);
  EXPECT_NEAR(clearance_deviation(faces), 0.005, 1e-12);
  EXPECT_NEAR(clearance(faces), 0.03, 1e-12);
}

TEST(CentroidDistance, Table) {
  const ModelObject box = box_object(0, 0, 0, 0.04, 0.04, 0.05);  // centroid (0, 0, 0.025)
  struct {
    Vector3d p;
    double expected;
  } cases[] = {
      {{0, 0, 0.04}, 0.015},       // straight above
      {{0.03, 0.04, 0.025}, 0.05},  // 3-4-5 in the centroid's plane
      {{0, 0, 0.025}, 0.0},
  };
  for (const auto& c : cases)
    EXPECT_NEAR(centroid_distance(box, test::top_pose(c.p, {1, 0})), c.expected, kTol);
  // Stack: 0.04 x 0.04 x 0.02 (volume 3.2e-5, centre z 0.01) under 0.02 x
  // 0.02 x 0.02 (8e-6, z 0.03): centroid z = (3.2e-7 + 2.4e-7) / 4e-5 = 0.014.
  const ModelObject stack = test::make_object(
      0, {Extrusion{rectangle(0, 0, 0.04, 0.04), 0, 0.02}, Extrusion{rectangle(0, 0, 0.02, 0.02), 0.02, 0.04}});
  EXPECT_NEAR(centroid_distance(stack, test::top_pose({0, 0, 0.114}, {1, 0})), 0.1, kTol);
}

TEST(GraspHeight, Table) {
  for (double z : {0.0, 0.04, 0.123})
    EXPECT_DOUBLE_EQ(grasp_height(test::top_pose({0.1, -0.2, z}, {0, 1})), z);
}

TEST(SurfaceContact, StacksOfExtrusions) {
  // Lower extrusion 0.10 x 0.04, z [0, 0.025] (rows z = 0.005, 0.0167);
  // upper z [0.025, 0.05] (rows 0.0283, 0.04) with the given y-range. A side
  // counts extrusions within tolerance of its first contact (gap 0.03).
  struct {
    const char* name;
    Polygon2 upper;
    double tolerance;
    int expected;
  } cases[] = {
      {"flush stack", rectangle(0, 0, 0.10, 0.04), 0.003, 2},
      {"upper 2 mm in on each side", rectangle(0, 0, 0.10, 0.036), 0.003, 2},
      {"upper 10 mm in on each side", rectangle(0, 0, 0.10, 0.02), 0.003, 1},
      {"upper 10 mm in, tolerance 11 mm", rectangle(0, 0, 0.10, 0.02), 0.011, 2},
      {"upper flush on the pair side only", rectangle(0, 0.005, 0.10, 0.03), 0.003, 2},
  };
  const PadRig s;
  for (const auto& c : cases) {
    const ModelObject o =
        test::make_object(0, {Extrusion{rectangle(0, 0, 0.10, 0.04), 0, 0.025}, Extrusion{c.upper, 0.025, 0.05}});
    EXPECT_EQ(surface_contact(s.probe(o), c.tolerance), c.expected) << c.name;
  }
  EXPECT_EQ(surface_contact(s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.05)), 0.003), 1);
}

TEST(Normalise, Table) {
  const CriteriaWeights w;  // clearance_max 0.03, scales 0.1 m, 0.3 m, 0.5 rad, 0.03 m, 10
  auto score = [&](auto set) {
    CriteriaValues v;
    set(v);
    return normalise(v, w);
  };
  // Clearance: c / 0.03 up to 0.03, then 2 - c / 0.03 down to 0 at 0.06.
  EXPECT_NEAR(score([](CriteriaValues& v) { v.clearance = 0.015; }).clearance, 0.5, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.clearance = 0.03; }).clearance, 1.0, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.clearance = 0.045; }).clearance, 0.5, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.clearance = 0.08; }).clearance, 0.0, kTol);
  EXPECT_EQ(score([](CriteriaValues& v) { v.clearance = std::numeric_limits<double>::infinity(); }).clearance, 0.0);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.centroid_distance = 0.05; }).centroid_distance, 0.5, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.centroid_distance = 0.2; }).centroid_distance, 0.0, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.height = 0.15; }).height, 0.5, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.height = 0.6; }).height, 1.0, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.height = -0.1; }).height, 0.0, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.angle_stddev = 0.25; }).angle_stddev, 0.5, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.clearance_deviation = 0.015; }).clearance_deviation, 0.5, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.surface_contact = 4; }).surface_contact, 0.4, kTol);
  EXPECT_NEAR(score([](CriteriaValues& v) { v.surface_contact = 12; }).surface_contact, 1.0, kTol);
}

TEST(WeightedScore, Table) {
  CriteriaScores s;
  s.clearance = 1.0;
  s.height = 0.5;
  CriterionWeights w;  // all 1: (1 + 0.5) / 6
  EXPECT_NEAR(weighted_score(s, w), 0.25, kTol);
  w = CriterionWeights{1.0, 0.0, 2.0, 0.0, 0.0, 0.0};  // (1 + 2 x 0.5) / 3
  EXPECT_NEAR(weighted_score(s, w), 2.0 / 3.0, kTol);
  w = CriterionWeights{0, 0, 0, 0, 0, 0};
  EXPECT_THROW(weighted_score(s, w), std::invalid_argument);
}

TEST(FrictionAlignment, Table) {
  // Worst |contact angle| over the touched hits, over atan(friction).
  const PadRig s;
  const auto square = s.probe(box_object(0, 0, 0, 0.10, 0.04, 0.05));  // faces parallel to the pads: 0
  EXPECT_NEAR(friction_alignment(square, 0.8, 0.003), 0.0, kTol);
  EXPECT_NEAR(friction_alignment(square, 0.0, 0.003), 0.0, kTol);  // aligned needs no friction
  // The box of ClearanceDeviation turned 10 deg: every hit at 10 deg.
  Polygon2 p = rectangle(0, 0, 0.20, 0.04);
  const Eigen::Rotation2Dd R(10 * kDeg);
  for (auto& v : p) v = R * v;
  const auto turned = s.probe(test::make_object(0, {Extrusion{p, 0.0, 0.05}}));
  EXPECT_NEAR(friction_alignment(turned, 0.8, 0.003), 10 * kDeg / std::atan(0.8), 1e-12);
  EXPECT_NEAR(friction_alignment(turned, std::tan(10 * kDeg), 0.003), 1.0, 1e-12);  // on the cone's edge
  EXPECT_EQ(friction_alignment(turned, 0.0, 0.003), std::numeric_limits<double>::infinity());
  // No hits at all: 0.
  EXPECT_EQ(friction_alignment(s.probe(box_object(0, 0.5, 0.5, 0.02, 0.02, 0.05)), 0.8, 0.003), 0.0);
}

TEST(FrictionAlignment, OnlyTouchedHitsCount) {
  // The saw of AngleStddev.JaggedFace: the single side's first contacts
  // (gap 0.0325, rays x = -0.01, -0.005, 0.01) are on +-45 deg teeth; the
  // pair side is flat. Worst 45 deg, over atan(1) = 45 deg: 1.
  const Polygon2 p = saw_polygon();
  PadRig s;
  s.params.pad_rays_along = 1;
  const auto jagged = s.probe(test::make_object(0, {Extrusion{p, 0.0, 0.05}}));
  EXPECT_NEAR(friction_alignment(jagged, 1.0, 0.003), 1.0, 1e-12);
  // Flat first contacts (lower extrusion 0.10 x 0.04, z [0, 0.025], gap
  // 0.03 both sides) under a diamond (a square turned 45 deg, half-diagonal
  // 0.012, z [0.025, 0.05]) that only single rays meet, at gaps 0.038 to
  // 0.048: touched, at 45 deg, only when the tolerance reaches 0.008.
  const Polygon2 diamond{{0, -0.012}, {0.012, 0}, {0, 0.012}, {-0.012, 0}};
  const ModelObject stack = test::make_object(
      0, {Extrusion{rectangle(0, 0, 0.10, 0.04), 0, 0.025}, Extrusion{diamond, 0.025, 0.05}});
  const auto faces = PadRig{}.probe(stack);
  EXPECT_NEAR(friction_alignment(faces, 1.0, 0.003), 0.0, kTol);  // the diamond is not touched
  EXPECT_NEAR(friction_alignment(faces, 1.0, 0.05), 1.0, 1e-12);  // with a 5 cm tolerance it is: 45 deg
}

TEST(GravityTorque, Table) {
  // Box centroid (0, 0, 0.025); lever arm a = centroid - origin; torque of
  // -z_W about y_G over m g: |(a x -z_W) . y_G| = |(-a_y, a_x, 0) . y_G|.
  const ModelObject box = box_object(0, 0, 0, 0.04, 0.04, 0.05);
  struct {
    const char* name;
    Vector3d p;
    Vector2d closing;
    double expected;
  } cases[] = {
      {"above the centroid", {0, 0, 0.04}, {0, 1}, 0.0},
      {"off by 0.03 across the closing axis", {0.03, 0, 0.04}, {0, 1}, 0.03},
      {"off along the closing axis: no torque about it", {0, 0.03, 0.04}, {0, 1}, 0.0},
      {"closing along x, off by 0.02 in y", {0, 0.02, 0.04}, {1, 0}, 0.02},
      {"height does not matter", {0.03, 0.04, 0.3}, {0, 1}, 0.03},
      {"closing diagonal, off (0.03, 0) -> 0.03 / sqrt 2", {0.03, 0, 0.04}, Vector2d(1, 1).normalized(),
       0.03 / std::sqrt(2.0)},
  };
  for (const auto& c : cases)
    EXPECT_NEAR(gravity_torque(box, test::top_pose(c.p, c.closing)), c.expected, kTol) << c.name;
}

TEST(Normalise, ExtraCriteriaAndInterfaces) {
  const CriteriaWeights w;  // friction_alignment_scale 1, gravity_torque_scale 0.05 m, factors 2
  CriteriaValues v;
  v.friction_alignment = 0.25;
  v.gravity_torque = 0.0125;
  v.angle_stddev = 0.25;          // 0.5 rad scale: 0.5 flat, 1 - 0.25 / 1.0 = 0.75 grooved
  v.clearance_deviation = 0.015;  // 0.03 m scale: 0.5 flat, 1 - 0.015 / 0.06 = 0.75 padded
  const CriteriaScores flat = normalise(v, w);
  EXPECT_NEAR(flat.friction_alignment, 0.75, kTol);
  EXPECT_NEAR(flat.gravity_torque, 0.75, kTol);
  EXPECT_NEAR(flat.angle_stddev, 0.5, kTol);
  EXPECT_NEAR(flat.clearance_deviation, 0.5, kTol);
  const CriteriaScores grooved = normalise(v, w, FingerInterface::Grooved);
  EXPECT_NEAR(grooved.angle_stddev, 0.75, kTol);
  EXPECT_NEAR(grooved.clearance_deviation, 0.5, kTol);
  const CriteriaScores padded = normalise(v, w, FingerInterface::Padded);
  EXPECT_NEAR(padded.angle_stddev, 0.5, kTol);
  EXPECT_NEAR(padded.clearance_deviation, 0.75, kTol);
  v.friction_alignment = 1.5;  // outside the cone
  v.gravity_torque = 0.2;
  EXPECT_NEAR(normalise(v, w).friction_alignment, 0.0, kTol);
  EXPECT_NEAR(normalise(v, w).gravity_torque, 0.0, kTol);
  v.friction_alignment = std::numeric_limits<double>::infinity();
  EXPECT_EQ(normalise(v, w).friction_alignment, 0.0);
}

TEST(WeightedScore, ExtraCriteria) {
  CriteriaScores s;
  s.friction_alignment = 0.2;
  s.gravity_torque = 0.6;
  s.height = 1.0;
  CriterionWeights w{0, 0, 0, 0, 0, 0, 1, 1};  // (0.2 + 0.6) / 2
  EXPECT_NEAR(weighted_score(s, w), 0.4, kTol);
  w = CriterionWeights{};  // the extra two default to 0: (1) / 6
  EXPECT_NEAR(weighted_score(s, w), 1.0 / 6.0, kTol);
}

TEST(ScoreUpperBound, Table) {
  const CriteriaWeights w;  // weights 1 on the seven, 0 on the extra two
  CriteriaValues pose;
  pose.height = 0.15;             // 0.5
  pose.centroid_distance = 0.05;  // 0.5
  pose.gravity_torque = 0.05;     // 0, but weight 0
  // (clearance 1 + 0.5 + 0.5 + angle 1 + deviation 1 + contact 2 / 10) / 6 = 4.2 / 6
  EXPECT_NEAR(score_upper_bound(pose, 2, w, FingerInterface::Flat), 0.7, kTol);
  CriteriaWeights g = w;
  g.weights = CriterionWeights{0, 0, 0, 0, 0, 0, 1, 1};  // friction (bound 1) + gravity (0): 0.5
  EXPECT_NEAR(score_upper_bound(pose, 2, g, FingerInterface::Flat), 0.5, kTol);
  pose.gravity_torque = 0.0125;  // 0.75: (1 + 0.75) / 2
  EXPECT_NEAR(score_upper_bound(pose, 2, g, FingerInterface::Padded), 0.875, kTol);
}

}  // namespace
}  // namespace graspcell::plan_detail
