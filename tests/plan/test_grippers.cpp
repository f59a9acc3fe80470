/// The shipped grippers: each wins where its geometry says it should, and
/// the finger interface changes the ranking as documented.
#include <gtest/gtest.h>

#include <string>

#include "fixtures.hpp"
#include "parsing/load.hpp"

namespace graspcell {
namespace {

using test::box_object;

GripperSpec shipped(const char* name) {
  return load_gripper(std::string(GRASPCELL_SOURCE_DIR) + "/grippers/" + name + ".yaml");
}

std::vector<GripperSpec> all_three() {
  return {shipped("two_one_flat"), shipped("two_one_grooved"), shipped("two_one_padded")};
}

SurfaceModel single(const ModelObject& o) {
  SurfaceModel m;
  m.objects.push_back(o);
  return m;
}

TEST(Grippers, ShippedFilesDiffer) {
  const auto g = all_three();
  EXPECT_EQ(g[0].interface, FingerInterface::Flat);
  EXPECT_EQ(g[1].interface, FingerInterface::Grooved);
  EXPECT_EQ(g[2].interface, FingerInterface::Padded);
  EXPECT_EQ(g[1].opening_max, 0.08);
  EXPECT_EQ(g[1].finger_length, 0.09);
  EXPECT_EQ(g[2].opening_max, 0.12);
  EXPECT_GT(g[2].friction, g[0].friction);
}

TEST(Grippers, OnlyThePaddedOneSpansAWideBox) {
  // 0.11 x 0.11 x 0.05: wider than the flat (0.10) and grooved (0.08)
  // openings, so their open fingers cut into it; the padded one (0.12) leaves
  // 0.005 a side (>= clearance_min 0.003).
  for (const bool exhaustive : {true, false}) {
    PlanParams p;
    p.exhaustive = exhaustive;
    const auto r = plan(single(box_object(0, 0, 0, 0.11, 0.11, 0.05)), all_three(), {}, CriteriaWeights{}, p);
    ASSERT_EQ(r.best_per_gripper.size(), 3u);
    EXPECT_FALSE(r.best_per_gripper[0]);
    EXPECT_FALSE(r.best_per_gripper[1]);
    ASSERT_TRUE(r.best_per_gripper[2]);
    EXPECT_EQ(r.best, r.best_per_gripper[2]);
    const Candidate& best = r.candidates[static_cast<size_t>(*r.best)];
    EXPECT_NEAR(best.values.clearance, 0.005, 1e-12);
    for (const auto& c : r.candidates)
      if (c.gripper < 2 && c.kind == GraspKind::Top) {
        EXPECT_EQ(c.eliminated, Elimination::Collision) << c.id;
      }
  }
}

TEST(Grippers, OnlyTheGroovedOneHoldsASmallPost) {
  // 0.025 x 0.025 post (|x| <= 0.0125 about its centre): the paired fingers
  // of the flat gripper (|x_G| in [0.015, 0.035]) and the padded one
  // ([0.02, 0.05]) straddle it; the grooved pair ([0.01, 0.025]) meets it.
  const auto r = plan(single(box_object(0, 0, 0, 0.025, 0.025, 0.05)), all_three(), {}, CriteriaWeights{});
  EXPECT_FALSE(r.best_per_gripper[0]);
  ASSERT_TRUE(r.best_per_gripper[1]);
  EXPECT_FALSE(r.best_per_gripper[2]);
  EXPECT_EQ(r.best, r.best_per_gripper[1]);
  EXPECT_NEAR(r.candidates[static_cast<size_t>(*r.best)].values.clearance, (0.08 - 0.025) / 2, 1e-12);
  for (const auto& c : r.candidates)
    if (c.gripper != 1 && c.kind == GraspKind::Top) {
      EXPECT_EQ(c.eliminated, Elimination::NoContact) << c.id;
    }
}

/// Scores of one gripper geometry with two interfaces, candidate by candidate.
void expect_interface_helps(const ModelObject& object, FingerInterface interface, bool on_angles) {
  GripperSpec flat = test::default_gripper("flat");
  GripperSpec other = flat;
  other.name = "other";
  other.interface = interface;
  PlanParams p;
  p.exhaustive = true;
  const auto r = plan(single(object), {flat, other}, {}, CriteriaWeights{}, p);
  int better = 0;
  // Candidates alternate gripper 0 (Top, Side), gripper 1 (Top, Side) per segment.
  for (size_t i = 0; i + 2 < r.candidates.size(); i += 4) {
    for (size_t k = 0; k < 2; ++k) {
      const Candidate& a = r.candidates[i + k];
      const Candidate& b = r.candidates[i + 2 + k];
      ASSERT_EQ(a.gripper, 0);
      ASSERT_EQ(b.gripper, 1);
      EXPECT_EQ(a.values.clearance, b.values.clearance);  // same geometry, same raw values
      // Flat scales 0.5 rad and 0.03 m, doubled for the other interface: the
      // other scores higher wherever the flat score is not already clamped at 0.
      const double raw = on_angles ? a.values.angle_stddev : a.values.clearance_deviation;
      const double flat_scale = on_angles ? 0.5 : 0.03;
      if (raw > 1e-9 && raw < 2 * flat_scale) {  // above rounding noise
        EXPECT_GT(b.score, a.score) << i + k;
        ++better;
      } else {
        EXPECT_EQ(b.score, a.score) << i + k;
      }
    }
  }
  EXPECT_GT(better, 0);
}

TEST(Grippers, GrooveForgivesAngleSpreadOnARoundObject) {
  // A 24-gon cylinder r 0.03: the rays meet several facets, angle stddev > 0.
  expect_interface_helps(test::make_object(0, {Extrusion{test::regular_polygon(0, 0, 0.03, 24), 0.0, 0.05}}),
                         FingerInterface::Grooved, true);
}

TEST(Grippers, PadForgivesUnevenFaces) {
  // A pentagon r 0.03: opposite each segment is a vertex, so the pair pads
  // meet faces at +-36 deg and their gaps spread across the pad.
  expect_interface_helps(test::make_object(0, {Extrusion{test::regular_polygon(0, 0, 0.03, 5), 0.0, 0.05}}),
                         FingerInterface::Padded, false);
}

}  // namespace
}  // namespace graspcell
