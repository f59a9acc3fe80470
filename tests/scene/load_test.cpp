// Loading the shipped files and the well-formed variants of each format; writing a weights file back.
#include <gtest/gtest.h>

#include <cmath>
#include <iterator>

#include "core/errors.hpp"
#include "io/io.hpp"
#include "parsing/load.hpp"
#include "test_files.hpp"

namespace graspcell {
namespace {

using testing::source_file;
using testing::TempDir;

// A valid scene with the camera block and the objects block as parameters.
std::string scene_text(const std::string& camera_pose, const std::string& objects) {
  return "platform:\n  size: [0.6, 0.6]\ncamera:\n  width: 640\n  height: 480\n  focal_length: 600\n"
         "  baseline: 0.06\n" +
         camera_pose + objects;
}
const std::string kDownPose = "  pose:\n    position: [0, 0, 0.75]\n    quaternion: [1, 0, 0, 0]\n";

void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol = 1e-12) {
  EXPECT_LT((a - b).norm(), tol) << "got " << a.transpose() << ", want " << b.transpose();
}

TEST(LoadScene, DemoValues) {
  const Scene s = load_scene(source_file("scenes/demo.yaml"));
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.platform.size, Eigen::Vector2d(0.6, 0.6));
  EXPECT_DOUBLE_EQ(s.platform.thickness, 0.02);
  EXPECT_DOUBLE_EQ(s.platform.friction, 0.6);

  EXPECT_EQ(s.rig.width, 640);
  EXPECT_EQ(s.rig.height, 480);
  EXPECT_DOUBLE_EQ(s.rig.fx, 600.0);
  EXPECT_DOUBLE_EQ(s.rig.fy, 600.0);
  EXPECT_DOUBLE_EQ(s.rig.cx, 319.5);  // (w - 1) / 2
  EXPECT_DOUBLE_EQ(s.rig.cy, 239.5);
  EXPECT_DOUBLE_EQ(s.rig.baseline, 0.06);
  EXPECT_DOUBLE_EQ(s.rig.near, 0.05);
  EXPECT_DOUBLE_EQ(s.rig.far, 3.0);
  // Looking straight down: x_C = +x_W, y_C = -y_W, z_C = -z_W.
  const Eigen::Matrix3d R_WL = s.rig.X_WL.linear();
  expect_near(R_WL.col(0), Eigen::Vector3d::UnitX());
  expect_near(R_WL.col(1), -Eigen::Vector3d::UnitY());
  expect_near(R_WL.col(2), -Eigen::Vector3d::UnitZ());
  expect_near(s.rig.X_WL.translation(), Eigen::Vector3d(0, 0, 0.75));
  expect_near(s.rig.X_WR().translation(), Eigen::Vector3d(0.06, 0, 0.75));

  EXPECT_EQ(s.sensor.num_disparities, 64);
  EXPECT_EQ(s.sensor.min_disparity, 16);
  EXPECT_DOUBLE_EQ(s.sensor.noise_stddev, 2.0);
  EXPECT_EQ(s.sensor.block_size, SensorParams{}.block_size);  // not given: default

  ASSERT_EQ(s.objects.size(), 2u);
  const ObjectSpec& box = s.objects[0];
  EXPECT_EQ(box.name, "box");
  EXPECT_EQ(box.shape.kind, ShapeKind::Box);
  expect_near(box.shape.size, Eigen::Vector3d(0.06, 0.04, 0.05));
  EXPECT_DOUBLE_EQ(box.mass, 0.2);
  EXPECT_DOUBLE_EQ(box.friction, 0.6);
  expect_near(box.X_WO.translation(), Eigen::Vector3d(-0.1, 0.05, 0.03));
  EXPECT_TRUE(box.X_WO.linear().isIdentity(1e-15));
  const ObjectSpec& cyl = s.objects[1];
  EXPECT_EQ(cyl.name, "cylinder");
  EXPECT_EQ(cyl.shape.kind, ShapeKind::Cylinder);
  EXPECT_DOUBLE_EQ(cyl.shape.radius, 0.03);
  EXPECT_DOUBLE_EQ(cyl.shape.height, 0.08);
  EXPECT_DOUBLE_EQ(cyl.mass, 0.25);
  expect_near(cyl.X_WO.translation(), Eigen::Vector3d(0.1, -0.05, 0.045));
  EXPECT_NE(box.texture.colour, cyl.texture.colour);
  EXPECT_NE(box.texture.seed, cyl.texture.seed);
  EXPECT_NE(box.texture.seed, s.platform.texture.seed);
  EXPECT_TRUE(s.obstacles.empty());

  ASSERT_EQ(s.grippers.size(), 1u);
  EXPECT_TRUE(s.grippers[0].is_absolute());
  EXPECT_TRUE(std::filesystem::equivalent(s.grippers[0], source_file("grippers/two_one_flat.yaml")));
}

TEST(LoadGripper, ShippedTwoOneFlat) {
  const GripperSpec g = load_gripper(source_file("grippers/two_one_flat.yaml"));
  EXPECT_EQ(g.name, "two_one_flat");
  EXPECT_EQ(g.interface, FingerInterface::Flat);
  EXPECT_DOUBLE_EQ(g.finger_width, 0.02);
  EXPECT_DOUBLE_EQ(g.finger_thickness, 0.008);
  EXPECT_DOUBLE_EQ(g.finger_length, 0.07);
  EXPECT_DOUBLE_EQ(g.finger_spacing, 0.05);
  EXPECT_DOUBLE_EQ(g.opening_min, 0.0);
  EXPECT_DOUBLE_EQ(g.opening_max, 0.10);
  EXPECT_DOUBLE_EQ(g.finger_force, 20.0);
  EXPECT_DOUBLE_EQ(g.friction, 0.8);
  EXPECT_DOUBLE_EQ(g.finger_mass, 0.05);
  EXPECT_EQ(g.palm_size, Eigen::Vector3d(0.08, 0.14, 0.03));
}

TEST(LoadGripper, InterfaceEnumAndDefaultName) {
  TempDir dir;
  const std::string body =
      "finger: {width: 0.02, thickness: 0.008, length: 0.07, spacing: 0.05}\nopening: {min: 0, max: 0.1}\n"
      "finger_force: 20\nfriction: 0.8\nfinger_mass: 0.05\npalm_size: [0.12, 0.14, 0.03]\n";
  EXPECT_EQ(load_gripper(dir.write("g1.yaml", "interface: grooved\n" + body)).interface, FingerInterface::Grooved);
  const GripperSpec padded = load_gripper(dir.write("soft_pads.yaml", "interface: padded\n" + body));
  EXPECT_EQ(padded.interface, FingerInterface::Padded);
  EXPECT_EQ(padded.name, "soft_pads");  // the file stem
}

// Every field of two weight sets, compared exactly.
void expect_same(const CriteriaWeights& w, const CriteriaWeights& d) {
  EXPECT_EQ(w.weights.clearance, d.weights.clearance);
  EXPECT_EQ(w.weights.centroid_distance, d.weights.centroid_distance);
  EXPECT_EQ(w.weights.height, d.weights.height);
  EXPECT_EQ(w.weights.angle_stddev, d.weights.angle_stddev);
  EXPECT_EQ(w.weights.clearance_deviation, d.weights.clearance_deviation);
  EXPECT_EQ(w.weights.surface_contact, d.weights.surface_contact);
  EXPECT_EQ(w.weights.friction_alignment, d.weights.friction_alignment);
  EXPECT_EQ(w.weights.gravity_torque, d.weights.gravity_torque);
  EXPECT_EQ(w.friction_alignment_scale, d.friction_alignment_scale);
  EXPECT_EQ(w.gravity_torque_scale, d.gravity_torque_scale);
  EXPECT_EQ(w.grooved_angle_stddev_factor, d.grooved_angle_stddev_factor);
  EXPECT_EQ(w.padded_clearance_deviation_factor, d.padded_clearance_deviation_factor);
  EXPECT_EQ(w.clearance_min, d.clearance_min);
  EXPECT_EQ(w.clearance_max, d.clearance_max);
  EXPECT_EQ(w.centroid_distance_scale, d.centroid_distance_scale);
  EXPECT_EQ(w.height_scale, d.height_scale);
  EXPECT_EQ(w.angle_stddev_scale, d.angle_stddev_scale);
  EXPECT_EQ(w.clearance_deviation_scale, d.clearance_deviation_scale);
  EXPECT_EQ(w.surface_contact_scale, d.surface_contact_scale);
  EXPECT_EQ(w.contact_tolerance, d.contact_tolerance);
  EXPECT_EQ(w.min_score, d.min_score);
}

void expect_same(const PlanParams& p, const PlanParams& pd) {
  EXPECT_EQ(p.tip_clearance, pd.tip_clearance);
  EXPECT_EQ(p.palm_clearance, pd.palm_clearance);
  EXPECT_EQ(p.pad_rays_across, pd.pad_rays_across);
  EXPECT_EQ(p.pad_rays_along, pd.pad_rays_along);
  EXPECT_EQ(p.threads, pd.threads);
  EXPECT_EQ(p.exhaustive, pd.exhaustive);
}

// The shipped config files hold exactly the params.hpp defaults.
TEST(LoadWeights, ShippedFileEqualsDefaults) {
  const CriteriaWeights w = load_weights(source_file("scenes/config/weights.yaml"));
  expect_same(w, CriteriaWeights{});
  EXPECT_EQ(w.weights.friction_alignment, 0.0);  // the paper's ranking by default
  EXPECT_EQ(w.weights.gravity_torque, 0.0);
  expect_same(load_plan_params(source_file("scenes/config/weights.yaml")), PlanParams{});
}

// save_weights writes what load_weights and load_plan_params read back exactly,
// values that have no short decimal form included.
TEST(SaveWeights, RoundTripsEveryField) {
  TempDir dir;
  CriteriaWeights w;
  w.weights = {0.125, 0.0, 1.0, 1.0 / 3.0, 0.001, 0.75, 0.5, 2.0};
  w.clearance_min = 0.0025;
  w.clearance_max = 0.04;
  w.centroid_distance_scale = 0.11;
  w.height_scale = 0.123456789;
  w.angle_stddev_scale = 0.7;
  w.clearance_deviation_scale = 0.02;
  w.surface_contact_scale = 7.0;
  w.contact_tolerance = 0.0015;
  w.min_score = -0.5;
  w.friction_alignment_scale = 0.9;
  w.gravity_torque_scale = 1e-7;
  w.grooved_angle_stddev_factor = 3.0;
  w.padded_clearance_deviation_factor = 1.25;
  PlanParams p;
  p.tip_clearance = 0.004;
  p.palm_clearance = 0.007;
  p.pad_rays_across = 3;
  p.pad_rays_along = 9;
  p.threads = 2;
  p.exhaustive = true;
  const std::filesystem::path file = dir.path() / "weights.yaml";
  save_weights(file, w, p, "# a header line\n");
  expect_same(load_weights(file), w);
  expect_same(load_plan_params(file), p);
  // Written over an existing file; the shipped defaults survive unchanged.
  save_weights(file, load_weights(source_file("scenes/config/weights.yaml")),
               load_plan_params(source_file("scenes/config/weights.yaml")));
  expect_same(load_weights(file), CriteriaWeights{});
  expect_same(load_plan_params(file), PlanParams{});
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), std::filesystem::directory_iterator()), 1)
      << "no temporary file is left beside the target";
}

TEST(LoadWeights, ValuesAreRead) {
  TempDir dir;
  const CriteriaWeights w =
      load_weights(dir.write("w.yaml", "weights: {clearance: 0, height: 2.5}\nclearance_max: 0.05\nmin_score: -1\n"));
  EXPECT_EQ(w.weights.clearance, 0.0);
  EXPECT_EQ(w.weights.height, 2.5);
  EXPECT_EQ(w.weights.surface_contact, CriterionWeights{}.surface_contact);
  EXPECT_EQ(w.clearance_max, 0.05);
  EXPECT_EQ(w.min_score, -1.0);
  const PlanParams p = load_plan_params(dir.write("p.yaml", "plan: {pad_rays_across: 3, threads: 2}\n"));
  EXPECT_EQ(p.pad_rays_across, 3);
  EXPECT_EQ(p.threads, 2);
  EXPECT_EQ(p.pad_rays_along, PlanParams{}.pad_rays_along);
}

TEST(LoadProtocol, ShippedFileEqualsDefaults) {
  const auto file = source_file("scenes/config/lift_protocol.yaml");
  const LiftProtocol p = load_protocol(file);
  const LiftProtocol d;
  EXPECT_EQ(p.time_step, d.time_step);
  EXPECT_EQ(p.solver_iterations, d.solver_iterations);
  EXPECT_EQ(p.pregrasp_offset, d.pregrasp_offset);
  EXPECT_EQ(p.approach_speed, d.approach_speed);
  EXPECT_EQ(p.close_speed, d.close_speed);
  EXPECT_EQ(p.close_timeout, d.close_timeout);
  EXPECT_EQ(p.lift_height, d.lift_height);
  EXPECT_EQ(p.lift_speed, d.lift_speed);
  EXPECT_EQ(p.hold_time, d.hold_time);
  EXPECT_EQ(p.success_min_rise, d.success_min_rise);
  EXPECT_EQ(p.approach_max_push, d.approach_max_push);
  EXPECT_EQ(p.stall_speed, d.stall_speed);
  EXPECT_EQ(p.stall_time, d.stall_time);
  EXPECT_EQ(p.missed_margin, d.missed_margin);
  EXPECT_EQ(p.touch_distance, d.touch_distance);
  EXPECT_EQ(p.rolling_friction, d.rolling_friction);
  EXPECT_EQ(p.spinning_friction, d.spinning_friction);
  EXPECT_EQ(p.max_body_speed, d.max_body_speed);
  EXPECT_EQ(p.max_angular_speed, d.max_angular_speed);
  EXPECT_EQ(p.max_penetration, d.max_penetration);
  EXPECT_EQ(p.score_slip_scale, d.score_slip_scale);
  EXPECT_EQ(p.score_tilt_scale, d.score_tilt_scale);
  EXPECT_EQ(p.approach_max_penetration, d.approach_max_penetration);
  EXPECT_EQ(p.shake_enabled, d.shake_enabled);
  EXPECT_EQ(p.pad_rolling_friction, d.pad_rolling_friction);
  EXPECT_EQ(p.freeze_until_reached, d.freeze_until_reached);
  EXPECT_EQ(p.wake_distance, d.wake_distance);
  EXPECT_EQ(p.shake_force_g, d.shake_force_g);
  EXPECT_EQ(p.shake_lateral, d.shake_lateral);
  EXPECT_EQ(p.shake_tug_time, d.shake_tug_time);
  EXPECT_EQ(p.shake_ramp_time, d.shake_ramp_time);
  EXPECT_EQ(p.groove_depth, d.groove_depth);
  EXPECT_EQ(p.pad_stiffness, d.pad_stiffness);
  EXPECT_EQ(p.pad_damping, d.pad_damping);
  EXPECT_EQ(p.pad_friction_scale, d.pad_friction_scale);
  EXPECT_EQ(p.gripper_sat, d.gripper_sat);
  EXPECT_EQ(p.gripper_sat_fallback, d.gripper_sat_fallback);
  EXPECT_EQ(p.taking_part_sat, d.taking_part_sat);
  EXPECT_EQ(p.gripper_margin, d.gripper_margin);
  EXPECT_EQ(p.cylinder_sides, d.cylinder_sides);
  EXPECT_EQ(p.finger_mass_ratio, d.finger_mass_ratio);
  EXPECT_EQ(p.refine_attempts, d.refine_attempts);
  EXPECT_EQ(p.refine_step_divisor, d.refine_step_divisor);
  EXPECT_EQ(p.refine_solver_iterations, d.refine_solver_iterations);
  EXPECT_EQ(p.verdict.min_trials, d.verdict.min_trials);
  EXPECT_EQ(p.verdict.max_trials, d.verdict.max_trials);
  EXPECT_EQ(p.verdict.batch, d.verdict.batch);
  EXPECT_EQ(p.verdict.threshold, d.verdict.threshold);
  EXPECT_EQ(p.verdict.z, d.verdict.z);
  EXPECT_EQ(p.verdict.position_sigma, d.verdict.position_sigma);
  EXPECT_EQ(p.verdict.angle_sigma_deg, d.verdict.angle_sigma_deg);
  EXPECT_EQ(p.verdict.friction_spread, d.verdict.friction_spread);
  EXPECT_EQ(p.verdict.mass_spread, d.verdict.mass_spread);
  EXPECT_EQ(p.verdict.seed, d.verdict.seed);
  const SettleParams s = load_settle(file);
  const SettleParams sd;
  EXPECT_EQ(s.time_step, sd.time_step);
  EXPECT_EQ(s.max_time, sd.max_time);
  EXPECT_EQ(s.rest_speed, sd.rest_speed);
  EXPECT_EQ(s.rest_angular_speed, sd.rest_angular_speed);
  EXPECT_EQ(s.rest_duration, sd.rest_duration);
  EXPECT_EQ(s.solver_iterations, sd.solver_iterations);
  EXPECT_EQ(s.rolling_friction, sd.rolling_friction);
  EXPECT_EQ(s.spinning_friction, sd.spinning_friction);
}

TEST(LoadProtocol, ValuesAreRead) {
  TempDir dir;
  const auto file = dir.write(
      "p.yaml", "solver_iterations: 50\nhold_time: 0\nscore_tilt_scale: 10\nsettle: {max_time: 2.5, solver_iterations: 7}\n");
  const LiftProtocol p = load_protocol(file);
  EXPECT_EQ(p.solver_iterations, 50);
  EXPECT_EQ(p.hold_time, 0.0);
  EXPECT_EQ(p.score_tilt_scale, 10.0);
  EXPECT_EQ(load_settle(file).max_time, 2.5);
  EXPECT_EQ(load_settle(file).solver_iterations, 7);
}

TEST(LoadProtocol, VerdictValuesAreReadAndChecked) {
  TempDir dir;
  const LiftProtocol p = load_protocol(dir.write(
      "p.yaml", "gripper_sat: false\ngripper_sat_fallback: false\ntaking_part_sat: false\nverdict:\n  max_trials: 8\n  min_trials: 2\n  threshold: 0.7\n  seed: 5\n"));
  EXPECT_FALSE(p.gripper_sat);
  EXPECT_FALSE(p.gripper_sat_fallback);
  EXPECT_FALSE(p.taking_part_sat);
  EXPECT_EQ(p.verdict.max_trials, 8);
  EXPECT_EQ(p.verdict.min_trials, 2);
  EXPECT_EQ(p.verdict.threshold, 0.7);
  EXPECT_EQ(p.verdict.seed, 5u);
  EXPECT_EQ(load_protocol(dir.write("off.yaml", "verdict: {max_trials: 0}\n")).verdict.max_trials, 0);
  const auto error_of = [&](const std::string& text) {
    try {
      load_protocol(dir.write("b.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error_of("verdict:\n  max_trials: 4\n  min_trials: 6\n").find("b.yaml:3: verdict.min_trials"),
            std::string::npos)
      << error_of("verdict:\n  max_trials: 4\n  min_trials: 6\n");
  EXPECT_NE(error_of("verdict:\n  threshold: 1\n").find("verdict.threshold"), std::string::npos);
  EXPECT_NE(error_of("verdict:\n  trails: 3\n").find("trails"), std::string::npos);
  EXPECT_NE(error_of("verdict:\n  mass_spread: 1.5\n").find("verdict.mass_spread"), std::string::npos);
}

TEST(LoadProtocol, PadRollingFrictionIsABoolean) {
  TempDir dir;
  EXPECT_TRUE(LiftProtocol{}.pad_rolling_friction);
  EXPECT_FALSE(load_protocol(dir.write("p.yaml", "pad_rolling_friction: false\n")).pad_rolling_friction);
  EXPECT_THROW(load_protocol(dir.write("b.yaml", "pad_rolling_friction: 1\n")), InputError);
}

TEST(LoadProtocol, FreezeUntilReachedAndItsWakeDistance) {
  TempDir dir;
  EXPECT_TRUE(LiftProtocol{}.freeze_until_reached);
  const LiftProtocol p =
      load_protocol(dir.write("p.yaml", "freeze_until_reached: false\nwake_distance: 0.02\n"));
  EXPECT_FALSE(p.freeze_until_reached);
  EXPECT_EQ(p.wake_distance, 0.02);
  EXPECT_THROW(load_protocol(dir.write("b.yaml", "freeze_until_reached: yes please\n")), InputError);
  try {
    load_protocol(dir.write("w.yaml", "time_step: 0.004\nwake_distance: 0\n"));
    ADD_FAILURE() << "a zero wake distance was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml:2: wake_distance"), std::string::npos) << e.what();
  }
}

TEST(LoadProtocol, RefinementFieldsAreRangeChecked) {
  TempDir dir;
  const LiftProtocol p =
      load_protocol(dir.write("a.yaml", "refine_attempts: 0\nrefine_step_divisor: 4\nrefine_solver_iterations: 50\n"));
  EXPECT_EQ(p.refine_attempts, 0);
  EXPECT_EQ(p.refine_step_divisor, 4);
  EXPECT_EQ(p.refine_solver_iterations, 50);
  for (const std::string bad : {"refine_attempts: -1", "refine_attempts: 5", "refine_attempts: twice",
                                "refine_step_divisor: 0", "refine_step_divisor: 1.5",
                                "refine_solver_iterations: 0"}) {
    try {
      load_protocol(dir.write("c.yaml", "time_step: 0.004\n" + bad + "\n"));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      const std::string field = bad.substr(0, bad.find(':'));
      EXPECT_NE(std::string(e.what()).find("c.yaml:2: " + field), std::string::npos) << e.what();
    }
  }
}

TEST(LoadProtocol, FingerMassRatioIsZeroOrPositive) {
  TempDir dir;
  EXPECT_EQ(load_protocol(dir.write("a.yaml", "finger_mass_ratio: 0\n")).finger_mass_ratio, 0.0);
  EXPECT_EQ(load_protocol(dir.write("b.yaml", "finger_mass_ratio: 2.5\n")).finger_mass_ratio, 2.5);
  for (const char* bad : {"finger_mass_ratio: -1\n", "finger_mass_ratio: heavy\n"}) {
    try {
      load_protocol(dir.write("c.yaml", std::string("time_step: 0.004\n") + bad));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("c.yaml:2: finger_mass_ratio"), std::string::npos) << e.what();
    }
  }
}

TEST(LoadProtocol, CylinderSidesAreZeroOrAtLeastEight) {
  TempDir dir;
  EXPECT_EQ(load_protocol(dir.write("a.yaml", "cylinder_sides: 0\n")).cylinder_sides, 0);
  EXPECT_EQ(load_protocol(dir.write("b.yaml", "cylinder_sides: 8\n")).cylinder_sides, 8);
  for (const char* bad : {"cylinder_sides: 5\n", "cylinder_sides: -1\n", "cylinder_sides: 12.5\n"}) {
    try {
      load_protocol(dir.write("c.yaml", std::string("time_step: 0.004\n") + bad));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("c.yaml:2: cylinder_sides"), std::string::npos) << e.what();
    }
  }
}

TEST(LoadProtocol, ShakeValuesAreReadAndChecked) {
  TempDir dir;
  const LiftProtocol p = load_protocol(
      dir.write("p.yaml", "shake_enabled: false\nshake_force_g: 2\nshake_tug_time: 0.4\nshake_ramp_time: 0.2\n"));
  EXPECT_FALSE(p.shake_enabled);
  EXPECT_EQ(p.shake_force_g, 2.0);
  EXPECT_EQ(p.shake_tug_time, 0.4);
  EXPECT_EQ(p.shake_ramp_time, 0.2);
  EXPECT_THROW(load_protocol(dir.write("b.yaml", "shake_enabled: maybe\n")), InputError);
  EXPECT_THROW(load_protocol(dir.write("c.yaml", "shake_tug_time: 0.2\nshake_ramp_time: 0.15\n")), InputError);
  EXPECT_THROW(load_protocol(dir.write("d.yaml", "groove_depth: 0\n")), InputError);
}

TEST(LoadScene, ZeroObjectsIsLegal) {
  TempDir dir;
  const Scene empty_list = load_scene(dir.write("a.yaml", scene_text(kDownPose, "objects: []\n")));
  EXPECT_TRUE(empty_list.objects.empty());
  EXPECT_EQ(empty_list.name, "a");  // the file stem
  const Scene no_key = load_scene(dir.write("b.yaml", scene_text(kDownPose, "")));
  EXPECT_TRUE(no_key.objects.empty());
  EXPECT_TRUE(no_key.grippers.empty());
}

TEST(LoadScene, MassFromDensityForBoxAndCylinder) {
  TempDir dir;
  const Scene s = load_scene(dir.write(
      "s.yaml", scene_text(kDownPose,
                           "objects:\n"
                           "  - {shape: {type: box, size: [0.1, 0.2, 0.3]}, pose: {position: [0, 0, 0.2]}, "
                           "density: 500}\n"
                           "  - {shape: {type: cylinder, radius: 0.1, height: 0.2}, pose: {position: [0, 0, 0.5]}, "
                           "density: 1000}\n")));
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_NEAR(s.objects[0].mass, 0.1 * 0.2 * 0.3 * 500, 1e-12);  // 3 kg
  EXPECT_NEAR(s.objects[1].mass, 6.283185307179586, 1e-12);      // pi 0.1^2 0.2 1000
  EXPECT_EQ(s.objects[0].name, "object0");
  EXPECT_EQ(s.objects[1].name, "object1");
}

TEST(LoadScene, MassFromDensityForClosedMesh) {
  TempDir dir;
  dir.write("cube.obj", testing::cube_obj(0.1));
  const Scene s = load_scene(dir.write(
      "s.yaml", scene_text(kDownPose,
                           "objects:\n"
                           "  - {shape: {type: mesh, file: cube.obj}, pose: {position: [0, 0, 0.1]}, density: 2000}\n"
                           "  - {shape: {type: mesh, file: cube.obj, scale: 2}, pose: {position: [0, 0, 0.3]}, "
                           "density: 2000}\n")));
  ASSERT_EQ(s.objects.size(), 2u);
  // assimp stores vertices as float32: relative error ~1e-7 per coordinate.
  EXPECT_NEAR(s.objects[0].mass, 2.0, 2.0 * 1e-6);    // 0.1^3 m^3 x 2000 kg/m^3
  EXPECT_NEAR(s.objects[1].mass, 16.0, 16.0 * 1e-6);  // (0.2)^3 x 2000
  EXPECT_EQ(s.objects[0].shape.kind, ShapeKind::Mesh);
  EXPECT_EQ(s.objects[0].shape.mesh.triangles.size(), 12u);
  EXPECT_TRUE(s.objects[0].shape.mesh_path.is_absolute());
  EXPECT_DOUBLE_EQ(s.objects[1].shape.mesh_scale, 2.0);
}

// One object with the given orientation line; returns its rotation.
Eigen::Matrix3d object_rotation(const TempDir& dir, const std::string& orientation) {
  const Scene s = load_scene(dir.write(
      "r.yaml", scene_text(kDownPose, "objects:\n  - shape: {type: box, size: [0.1, 0.1, 0.1]}\n    mass: 1\n"
                                      "    pose:\n      position: [0, 0, 0.1]\n      " +
                                          orientation + "\n")));
  return s.objects.at(0).X_WO.linear();
}

TEST(LoadScene, RpyAndQuaternionGiveTheSamePose) {
  TempDir dir;
  const double s45 = std::sqrt(0.5);
  // Yaw 90 deg = [0, 0, sin 45, cos 45].
  EXPECT_TRUE(object_rotation(dir, "rpy: [0, 0, 1.5707963267948966]")
                  .isApprox(object_rotation(dir, "quaternion: [0, 0, " + std::to_string(s45) + ", " +
                                                     std::to_string(s45) + "]"),
                            1e-6));
  // Roll 90 then yaw 90: q = qz qx = (1 + i + j + k) / 2.
  const Eigen::Matrix3d R = object_rotation(dir, "rpy: [1.5707963267948966, 0, 1.5707963267948966]");
  EXPECT_TRUE(R.isApprox(object_rotation(dir, "quaternion: [0.5, 0.5, 0.5, 0.5]"), 1e-12));
  expect_near(R * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
  // A non-unit quaternion is normalised.
  EXPECT_TRUE(R.isApprox(object_rotation(dir, "quaternion: [2, 2, 2, 2]"), 1e-12));
}

TEST(LoadScene, FovGivesFocalLength) {
  TempDir dir;
  auto with_fov = [&](const std::string& fov) {
    std::string text = scene_text(kDownPose, "");
    text.replace(text.find("focal_length: 600"), 17, "fov_deg: " + fov);
    return load_scene(dir.write("f.yaml", text)).rig;
  };
  EXPECT_NEAR(with_fov("90").fx, 320.0, 1e-9);                  // (640 / 2) / tan 45
  EXPECT_NEAR(with_fov("60").fx, 320.0 * std::sqrt(3.0), 1e-9);  // (640 / 2) / tan 30
  EXPECT_DOUBLE_EQ(with_fov("60").fy, with_fov("60").fx);
}

TEST(LoadScene, PrincipalPointOverridesCentre) {
  TempDir dir;
  const Scene s = load_scene(dir.write("p.yaml", scene_text("  principal_point: [300, 250]\n" + kDownPose, "")));
  EXPECT_EQ(s.rig.cx, 300.0);
  EXPECT_EQ(s.rig.cy, 250.0);
}

TEST(LoadScene, LookAtStraightDownMatchesTheDemoOrientation) {
  TempDir dir;
  const Scene s = load_scene(
      dir.write("l.yaml", scene_text("  look_at: {eye: [0, 0, 0.75], target: [0, 0, 0]}\n", "")));
  expect_near(s.rig.X_WL.linear().col(0), Eigen::Vector3d::UnitX());
  expect_near(s.rig.X_WL.linear().col(1), -Eigen::Vector3d::UnitY());
  expect_near(s.rig.X_WL.linear().col(2), -Eigen::Vector3d::UnitZ());
  expect_near(s.rig.X_WL.translation(), Eigen::Vector3d(0, 0, 0.75));
}

TEST(LoadScene, LookAtObliqueKeepsUpInTheImage) {
  TempDir dir;
  const Scene s = load_scene(
      dir.write("l.yaml", scene_text("  look_at: {eye: [0.5, 0, 0.5], target: [0, 0, 0]}\n", "")));
  const Eigen::Matrix3d R = s.rig.X_WL.linear();
  const double a = std::sqrt(0.5);
  expect_near(R.col(2), Eigen::Vector3d(-a, 0, -a));  // towards the target
  expect_near(R.col(0), Eigen::Vector3d::UnitY());    // image right, seen from +x
  expect_near(R.col(1), Eigen::Vector3d(a, 0, -a));   // image down has -z_W
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(LoadScene, ObstaclesAndSensorAndModel) {
  TempDir dir;
  const Scene s = load_scene(dir.write(
      "o.yaml", scene_text(kDownPose,
                           "obstacles:\n  - name: wall\n    shape: {type: box, size: [0.02, 0.6, 0.1]}\n"
                           "    pose: {position: [0.29, 0, 0.05], rpy: [0, 0, 0]}\n    friction: 0.3\n"
                           "sensor: {block_size: 7, p1_per_channel: 4, p2_per_channel: 64, disp12_max_diff: -1,"
                           " pre_filter_cap: 31}\n"
                           "model: {cell_size: 0.001, layer_height: 0.005, ransac_iterations: 50}\n")));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].name, "wall");
  EXPECT_DOUBLE_EQ(s.obstacles[0].friction, 0.3);
  EXPECT_EQ(s.sensor.block_size, 7);
  EXPECT_EQ(s.sensor.p2_per_channel, 64);
  EXPECT_EQ(s.sensor.disp12_max_diff, -1);
  EXPECT_EQ(s.sensor.pre_filter_cap, 31);
  EXPECT_EQ(s.model.ransac_iterations, 50);
  EXPECT_DOUBLE_EQ(s.model.cell_size, 0.001);
  EXPECT_DOUBLE_EQ(s.model.layer_height, 0.005);
  EXPECT_DOUBLE_EQ(s.model.discontinuity, ModelParams{}.discontinuity);
}

TEST(LoadScene, TextureSeedsAreDerivedDeterministically) {
  TempDir dir;
  const std::string objects =
      "objects:\n  - {shape: {type: box, size: [0.1, 0.1, 0.1]}, pose: {position: [0, 0, 0.1]}, mass: 1}\n"
      "  - {shape: {type: box, size: [0.1, 0.1, 0.1]}, pose: {position: [0, 0, 0.3]}, mass: 1,"
      " texture: {seed: 42}}\n";
  const Scene a = load_scene(dir.write("a.yaml", "seed: 7\n" + scene_text(kDownPose, objects)));
  const Scene again = load_scene(dir.write("b.yaml", "seed: 7\n" + scene_text(kDownPose, objects)));
  const Scene other = load_scene(dir.write("c.yaml", "seed: 8\n" + scene_text(kDownPose, objects)));
  EXPECT_EQ(a.objects[0].texture.seed, again.objects[0].texture.seed);
  EXPECT_EQ(a.platform.texture.seed, again.platform.texture.seed);
  EXPECT_NE(a.objects[0].texture.seed, other.objects[0].texture.seed);
  EXPECT_NE(a.objects[0].texture.seed, a.platform.texture.seed);
  EXPECT_EQ(a.objects[1].texture.seed, 42u);
  EXPECT_EQ(other.objects[1].texture.seed, 42u);
}

TEST(InputErrorFormat, FileLineKeyMessage) {
  EXPECT_STREQ(InputError("a.yaml", 3, "camera.width", "bad").what(), "a.yaml:3: camera.width: bad");
  EXPECT_STREQ(InputError("a.yaml", 0, "", "file not found").what(), "a.yaml: file not found");
  EXPECT_STREQ(InputError("a.yaml", 2, "", "syntax").what(), "a.yaml:2: syntax");
}

}  // namespace
}  // namespace graspcell
