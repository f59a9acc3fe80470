// The lift protocol file (LiftProtocol, its verdict: section, and settle:).
#include "core/errors.hpp"
#include "parsing/load.hpp"

#include <algorithm>
#include <string>
#include <utility>

#include "core/numbers.hpp"
#include "parsing/yaml_reader.hpp"

namespace graspcell {

namespace {

using detail::fmt;
using yaml::Range;
using yaml::Reader;

/// The `verdict:` section of a protocol file (VerdictParams).
VerdictParams read_verdict(const Reader& r) {
  r.keys({"min_trials", "max_trials", "batch", "threshold", "z", "position_sigma", "angle_sigma_deg",
          "friction_spread", "mass_spread", "seed"});
  VerdictParams v;
  v.max_trials = r.integer("max_trials", v.max_trials, 0, 1000);
  v.min_trials = r.integer("min_trials", std::min(v.min_trials, std::max(v.max_trials, 1)), 1, 1000);
  if (v.max_trials > 0 && v.min_trials > v.max_trials) {
    r.fail_at("min_trials", "min_trials (" + std::to_string(v.min_trials) + ") must be <= max_trials (" +
                                std::to_string(v.max_trials) + ")");
  }
  v.batch = r.integer("batch", v.batch, 1, 1000);
  v.threshold = r.number("threshold", v.threshold, Range::open(0.0, 1.0));
  v.z = r.number("z", v.z, Range::positive(10.0));
  v.position_sigma = r.number("position_sigma", v.position_sigma, Range::non_negative(0.1));
  v.angle_sigma_deg = r.number("angle_sigma_deg", v.angle_sigma_deg, Range::non_negative(45.0));
  v.friction_spread = r.number("friction_spread", v.friction_spread, Range::non_negative(0.99));
  v.mass_spread = r.number("mass_spread", v.mass_spread, Range::non_negative(0.99));
  if (const auto seed = r.find("seed")) v.seed = seed->as_uint64();
  return v;
}

std::pair<LiftProtocol, SettleParams> read_protocol_file(const std::filesystem::path& file) {
  const Reader r = Reader::open(file);
  r.keys({"time_step", "solver_iterations", "pregrasp_offset", "approach_speed", "close_speed", "close_timeout",
          "lift_height", "lift_speed", "hold_time", "success_min_rise", "approach_max_push", "stall_speed",
          "stall_time", "missed_margin", "touch_distance", "rolling_friction", "spinning_friction",
          "pad_rolling_friction", "freeze_until_reached", "wake_distance", "max_body_speed",
          "max_angular_speed", "max_penetration", "score_slip_scale", "score_tilt_scale", "approach_max_penetration",
          "shake_enabled", "shake_force_g", "shake_lateral", "shake_tug_time", "shake_ramp_time", "groove_depth",
          "pad_stiffness", "pad_damping", "pad_friction_scale", "gripper_sat", "gripper_sat_fallback", "taking_part_sat", "gripper_margin", "cylinder_sides", "finger_mass_ratio",
          "refine_attempts", "refine_step_divisor", "refine_solver_iterations", "verdict", "settle"});
  LiftProtocol p;
  p.time_step = r.number("time_step", p.time_step, Range::positive(0.1));
  p.solver_iterations = r.integer("solver_iterations", p.solver_iterations, 1, 10000);
  p.pregrasp_offset = r.number("pregrasp_offset", p.pregrasp_offset, Range::non_negative(1.0));
  p.approach_speed = r.number("approach_speed", p.approach_speed, Range::positive(10.0));
  p.close_speed = r.number("close_speed", p.close_speed, Range::positive(10.0));
  p.close_timeout = r.number("close_timeout", p.close_timeout, Range::positive(60.0));
  p.lift_height = r.number("lift_height", p.lift_height, Range::positive(Limits::max_extent));
  p.lift_speed = r.number("lift_speed", p.lift_speed, Range::positive(10.0));
  p.hold_time = r.number("hold_time", p.hold_time, Range::non_negative(600.0));
  p.success_min_rise = r.number("success_min_rise", p.success_min_rise, Range::positive(Limits::max_extent));
  if (p.success_min_rise > p.lift_height) {
    r.fail_at(r.has("success_min_rise") ? "success_min_rise" : "lift_height",
              "success_min_rise (" + fmt(p.success_min_rise) + ") must be <= lift_height (" + fmt(p.lift_height) +
                  ")");
  }
  p.approach_max_push = r.number("approach_max_push", p.approach_max_push, Range::positive(1.0));
  p.stall_speed = r.number("stall_speed", p.stall_speed, Range::positive(1.0));
  p.stall_time = r.number("stall_time", p.stall_time, Range::non_negative(60.0));
  p.missed_margin = r.number("missed_margin", p.missed_margin, Range::non_negative(1.0));
  p.touch_distance = r.number("touch_distance", p.touch_distance, Range::non_negative(1.0));
  p.rolling_friction = r.number("rolling_friction", p.rolling_friction, Range::non_negative());
  p.spinning_friction = r.number("spinning_friction", p.spinning_friction, Range::non_negative());
  p.max_body_speed = r.number("max_body_speed", p.max_body_speed, Range::positive());
  p.max_angular_speed = r.number("max_angular_speed", p.max_angular_speed, Range::positive());
  p.max_penetration = r.number("max_penetration", p.max_penetration, Range::positive(1.0));
  p.score_slip_scale = r.number("score_slip_scale", p.score_slip_scale, Range::positive(1.0));
  p.score_tilt_scale = r.number("score_tilt_scale", p.score_tilt_scale, Range::positive(180.0));
  p.approach_max_penetration =
      r.number("approach_max_penetration", p.approach_max_penetration, Range::non_negative(1.0));
  p.shake_enabled = r.boolean("shake_enabled", p.shake_enabled);
  p.pad_rolling_friction = r.boolean("pad_rolling_friction", p.pad_rolling_friction);
  p.freeze_until_reached = r.boolean("freeze_until_reached", p.freeze_until_reached);
  p.wake_distance = r.number("wake_distance", p.wake_distance, Range::positive(0.1));
  p.shake_force_g = r.number("shake_force_g", p.shake_force_g, Range::non_negative(100.0));
  p.shake_lateral = r.number("shake_lateral", p.shake_lateral, Range::non_negative(100.0));
  p.shake_tug_time = r.number("shake_tug_time", p.shake_tug_time, Range::positive(60.0));
  p.shake_ramp_time = r.number("shake_ramp_time", p.shake_ramp_time, Range::non_negative(30.0));
  if (p.shake_ramp_time > p.shake_tug_time / 2) {
    r.fail_at(r.has("shake_ramp_time") ? "shake_ramp_time" : "shake_tug_time",
              "shake_ramp_time (" + fmt(p.shake_ramp_time) + ") must be <= shake_tug_time / 2 (" +
                  fmt(p.shake_tug_time / 2) + ")");
  }
  p.groove_depth = r.number("groove_depth", p.groove_depth, Range::positive(0.1));
  p.pad_stiffness = r.number("pad_stiffness", p.pad_stiffness, Range::positive());
  p.pad_damping = r.number("pad_damping", p.pad_damping, Range::non_negative());
  p.pad_friction_scale = r.number("pad_friction_scale", p.pad_friction_scale, Range::positive(10.0));
  p.gripper_sat = r.boolean("gripper_sat", p.gripper_sat);
  p.gripper_sat_fallback = r.boolean("gripper_sat_fallback", p.gripper_sat_fallback);
  p.taking_part_sat = r.boolean("taking_part_sat", p.taking_part_sat);
  p.gripper_margin = r.number("gripper_margin", p.gripper_margin, Range::positive(0.05));
  p.cylinder_sides = r.integer("cylinder_sides", p.cylinder_sides, 0, 256);
  if (p.cylinder_sides > 0 && p.cylinder_sides < 8) {
    r.fail_at("cylinder_sides", "cylinder_sides (" + std::to_string(p.cylinder_sides) +
                                    ") must be 0 (Bullet's implicit cylinder) or >= 8");
  }
  p.finger_mass_ratio = r.number("finger_mass_ratio", p.finger_mass_ratio, Range::non_negative(1000.0));
  p.refine_attempts = r.integer("refine_attempts", p.refine_attempts, 0, 4);
  p.refine_step_divisor = r.integer("refine_step_divisor", p.refine_step_divisor, 1, 16);
  p.refine_solver_iterations = r.integer("refine_solver_iterations", p.refine_solver_iterations, 1, 10000);
  if (const auto v = r.find("verdict")) p.verdict = read_verdict(*v);
  SettleParams s;
  if (const auto st = r.find("settle")) {
    st->keys({"time_step", "max_time", "rest_speed", "rest_angular_speed", "rest_duration", "solver_iterations",
              "rolling_friction", "spinning_friction", "lost_depth"});
    s.time_step = st->number("time_step", s.time_step, Range::positive(0.1));
    s.max_time = st->number("max_time", s.max_time, Range::positive(600.0));
    s.rest_speed = st->number("rest_speed", s.rest_speed, Range::positive(1.0));
    s.rest_angular_speed = st->number("rest_angular_speed", s.rest_angular_speed, Range::positive(100.0));
    s.rest_duration = st->number("rest_duration", s.rest_duration, Range::non_negative(600.0));
    s.solver_iterations = st->integer("solver_iterations", s.solver_iterations, 1, 10000);
    s.rolling_friction = st->number("rolling_friction", s.rolling_friction, Range::non_negative());
    s.spinning_friction = st->number("spinning_friction", s.spinning_friction, Range::non_negative());
    s.lost_depth = st->number("lost_depth", s.lost_depth, Range::non_negative(1.0));
    if (s.time_step > s.max_time) {
      st->fail_at("time_step", "time_step (" + fmt(s.time_step) + ") must be <= max_time (" + fmt(s.max_time) + ")");
    }
    if (s.rest_duration > s.max_time) {
      st->fail_at(st->has("rest_duration") ? "rest_duration" : "max_time",
                  "rest_duration (" + fmt(s.rest_duration) + ") must be <= max_time (" + fmt(s.max_time) +
                      "), or nothing ever comes to rest");
    }
  }
  return {p, s};
}

}  // namespace

LiftProtocol load_protocol(const std::filesystem::path& file) { return read_protocol_file(file).first; }

SettleParams load_settle(const std::filesystem::path& file) { return read_protocol_file(file).second; }

}  // namespace graspcell
