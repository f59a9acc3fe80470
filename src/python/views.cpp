#include "python/views.hpp"

#include <string>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "core/errors.hpp"
#include "loop/loop.hpp"
#include "parsing/load.hpp"

namespace py = pybind11;

namespace graspcell {
namespace fs = std::filesystem;

GripperView gripper_view(const fs::path& file) {
  GripperView view;
  static_cast<GripperSpec&>(view) = load_gripper(file);
  view.source = file;
  return view;
}

WeightsView weights_view(const fs::path& file) {
  WeightsView view;
  static_cast<CriteriaWeights&>(view) = load_weights(file);
  view.plan = load_plan_params(file);
  view.source = file;
  return view;
}

ProtocolView protocol_view(const fs::path& file) {
  ProtocolView view;
  static_cast<LiftProtocol&>(view) = load_protocol(file);
  view.settle = load_settle(file);
  view.source = file;
  return view;
}

GripperView as_view(const GripperArg& arg) {
  if (const auto* view = std::get_if<GripperView>(&arg)) return *view;
  return gripper_view(std::get<fs::path>(arg));
}

WeightsView as_view(const WeightsArg& arg) {
  if (const auto* view = std::get_if<WeightsView>(&arg)) return *view;
  return weights_view(std::get<fs::path>(arg));
}

ProtocolView as_view(const ProtocolArg& arg) {
  if (const auto* view = std::get_if<ProtocolView>(&arg)) return *view;
  return protocol_view(std::get<fs::path>(arg));
}

std::vector<GripperSpec> run_grippers(const Scene& scene, const std::vector<GripperArg>& given) {
  if (given.empty()) return load_grippers(gripper_files(scene, {}));
  std::vector<GripperSpec> grippers;
  for (const GripperArg& arg : given) {
    const GripperView view = as_view(arg);
    for (const GripperSpec& earlier : grippers)
      if (earlier.name == view.name)
        throw InputError(view.source, 0, "name", "gripper name '" + view.name + "' is used twice");
    grippers.push_back(view);
  }
  return grippers;
}

namespace {

const char* interface_name(FingerInterface interface) {
  switch (interface) {
    case FingerInterface::Flat: return "flat";
    case FingerInterface::Grooved: return "grooved";
    case FingerInterface::Padded: return "padded";
  }
  return "flat";
}

void bind_gripper(py::module_& m) {
  py::class_<GripperView>(m, "Gripper", "A gripper file, loaded and validated (read-only; frame G: docs/grippers.md)")
      .def_readonly("name", &GripperView::name)
      .def_readonly("source", &GripperView::source, "the file it was loaded from")
      .def_property_readonly("interface", [](const GripperView& g) { return interface_name(g.interface); },
                             "finger interface: 'flat', 'grooved' or 'padded'")
      .def_property_readonly("palm_size",
                             [](const GripperView& g) { return py::make_tuple(g.palm_size.x(), g.palm_size.y(), g.palm_size.z()); },
                             "palm box extents along x_G, y_G, z_G (m)")
      .def_readonly("finger_width", &GripperView::finger_width, "along x_G (m)")
      .def_readonly("finger_thickness", &GripperView::finger_thickness, "along y_G (m)")
      .def_readonly("finger_length", &GripperView::finger_length, "along z_G (m)")
      .def_readonly("finger_spacing", &GripperView::finger_spacing, "centre-to-centre distance of the paired fingers along x_G (m), > 2 finger_width")
      .def_readonly("opening_min", &GripperView::opening_min, "smallest distance between opposing pad faces (m)")
      .def_readonly("opening_max", &GripperView::opening_max, "widest distance between opposing pad faces (m)")
      .def_readonly("finger_force", &GripperView::finger_force, "force limit of each finger's drive (N)")
      .def_readonly("friction", &GripperView::friction, "Coulomb coefficient of the pads")
      .def_readonly("finger_mass", &GripperView::finger_mass, "kg per finger")
      .def("__repr__", [](const GripperView& g) {
        return "<graspcell.Gripper '" + g.name + "' from " + g.source.string() + ">";
      });
}

void bind_weights(py::module_& m) {
  py::class_<CriterionWeights>(m, "CriterionWeights", "One weight per criterion of the weighted rank (dimensionless, >= 0)")
      .def_readonly("clearance", &CriterionWeights::clearance, "dimensionless, >= 0")
      .def_readonly("centroid_distance", &CriterionWeights::centroid_distance, "dimensionless, >= 0")
      .def_readonly("height", &CriterionWeights::height, "dimensionless, >= 0")
      .def_readonly("angle_stddev", &CriterionWeights::angle_stddev, "dimensionless, >= 0")
      .def_readonly("clearance_deviation", &CriterionWeights::clearance_deviation, "dimensionless, >= 0")
      .def_readonly("surface_contact", &CriterionWeights::surface_contact, "dimensionless, >= 0")
      .def_readonly("friction_alignment", &CriterionWeights::friction_alignment, "beyond the paper's seven; 0 reproduces its ranking")
      .def_readonly("gravity_torque", &CriterionWeights::gravity_torque, "beyond the paper's seven; 0 reproduces its ranking")
      .def_readonly("wrench_quality", &CriterionWeights::wrench_quality, "beyond the paper's seven; 0 reproduces its ranking")
      .def_readonly("contact_area", &CriterionWeights::contact_area, "beyond the paper's seven; 0 reproduces its ranking")
      .def_readonly("grasp_depth", &CriterionWeights::grasp_depth, "beyond the paper's seven; 0 reproduces its ranking");
  py::class_<PlanParams>(m, "PlanParams", "Candidate generation and ray sampling of the planner (`plan:` of a weights file)")
      .def_readonly("tip_clearance", &PlanParams::tip_clearance, "m, >= 0: gap kept between the finger tips (top grasps) or the lower finger edge (side grasps) and the surface below")
      .def_readonly("palm_clearance", &PlanParams::palm_clearance, "m, >= 0: gap kept between the palm and the object's modelled top (top grasps)")
      .def_readonly("pad_rays_across", &PlanParams::pad_rays_across, "rays per finger pad along its width (x_G), >= 1; samples include both pad edges")
      .def_readonly("pad_rays_along", &PlanParams::pad_rays_along, "rays per finger pad along its length (z_G), >= 1; samples include both pad edges")
      .def_readonly("threads", &PlanParams::threads, "evaluation threads, >= 0; 0 = hardware concurrency capped at 2 (results never depend on it)")
      .def_readonly("exhaustive", &PlanParams::exhaustive, "evaluate every candidate fully; false prunes those that cannot be their gripper's best (docs/criteria.md, Pruning)");
  py::class_<WeightsView>(m, "Weights",
                          "A criteria weights file, loaded and validated (read-only; docs/criteria.md, docs/formats.md)")
      .def_readonly("source", &WeightsView::source, "the file it was loaded from")
      .def_readonly("weights", &WeightsView::weights, "the criteria's weights (CriterionWeights)")
      .def_readonly("plan", &WeightsView::plan, "the planner's parameters, its `plan:` section (PlanParams)")
      .def_readonly("clearance_min", &WeightsView::clearance_min, "m: less eliminates the candidate")
      .def_readonly("clearance_max", &WeightsView::clearance_max, "m: normalised value peaks here, degrades beyond")
      .def_readonly("centroid_distance_scale", &WeightsView::centroid_distance_scale, "m: distance at which the normalised value reaches 0")
      .def_readonly("height_scale", &WeightsView::height_scale, "m: grasp height at which the normalised value reaches 1")
      .def_readonly("angle_stddev_scale", &WeightsView::angle_stddev_scale, "rad: stddev at which the normalised value reaches 0")
      .def_readonly("clearance_deviation_scale", &WeightsView::clearance_deviation_scale, "m: deviation at which the normalised value reaches 0")
      .def_readonly("surface_contact_scale", &WeightsView::surface_contact_scale, "extrusions at which the normalised value reaches 1")
      .def_readonly("contact_tolerance", &WeightsView::contact_tolerance, "m: an extrusion this close to a closed finger face touches it")
      .def_readonly("min_score", &WeightsView::min_score, "accept only candidates scoring above this")
      .def_readonly("friction_alignment_scale", &WeightsView::friction_alignment_scale, "dimensionless: worst contact angle / friction-cone half-angle at which the normalised value reaches 0")
      .def_readonly("gravity_torque_scale", &WeightsView::gravity_torque_scale, "m: gravity lever arm about the closing axis at which the normalised value reaches 0")
      .def_readonly("wrench_quality_scale", &WeightsView::wrench_quality_scale, "dimensionless: wrench-space epsilon at which the normalised value reaches 1")
      .def_readonly("contact_area_scale", &WeightsView::contact_area_scale, "m^2: pad contact area at which the normalised value reaches 1 (one default pad, 0.02 x 0.07 m)")
      .def_readonly("grasp_depth_scale", &WeightsView::grasp_depth_scale, "m: grasp depth at which the normalised value reaches 1 (the default finger length)")
      .def_readonly("grooved_angle_stddev_factor", &WeightsView::grooved_angle_stddev_factor, "> 0 (> 1 forgives): angle_stddev_scale multiplier for grooved fingers (a V-groove centres round and angled faces)")
      .def_readonly("padded_clearance_deviation_factor", &WeightsView::padded_clearance_deviation_factor, "> 0 (> 1 forgives): clearance_deviation_scale multiplier for padded fingers (a pad conforms to uneven faces)")
      .def("__repr__", [](const WeightsView& w) { return "<graspcell.Weights from " + w.source.string() + ">"; });
}

void bind_protocol(py::module_& m) {
  py::class_<VerdictParams>(m, "VerdictParams", "The robust verdict's perturbed trials (`verdict:`, docs/physics.md)")
      .def_readonly("min_trials", &VerdictParams::min_trials, "perturbed trials before the first stop test, >= 1")
      .def_readonly("max_trials", &VerdictParams::max_trials, "perturbed trials at most, >= min_trials; 0: no verdict, the single nominal trial only")
      .def_readonly("batch", &VerdictParams::batch, "trials added between stop tests after min_trials, >= 1 (fixed: outcomes never depend on threads)")
      .def_readonly("threshold", &VerdictParams::threshold, "success rate the interval is tested against, in (0, 1)")
      .def_readonly("z", &VerdictParams::z, "Wilson interval's normal quantile (1.96: 95 %), > 0")
      .def_readonly("position_sigma", &VerdictParams::position_sigma, "m, standard deviation of the gripper's position error along each axis of G, >= 0")
      .def_readonly("angle_sigma_deg", &VerdictParams::angle_sigma_deg, "deg, standard deviation of its rotation error about each axis of G, >= 0")
      .def_readonly("friction_spread", &VerdictParams::friction_spread, "each object's friction scaled by a uniform factor in [1 - s, 1 + s], in [0, 1)")
      .def_readonly("mass_spread", &VerdictParams::mass_spread, "each object's mass scaled by a uniform factor in [1 - s, 1 + s], in [0, 1)")
      .def_readonly("seed", &VerdictParams::seed, "perturbation seed, mixed with the scene's seed and the grasp's key");
  py::class_<SettleParams>(m, "SettleParams", "Settling of the scene before rendering (`settle:` of a protocol file)")
      .def_readonly("time_step", &SettleParams::time_step, "s")
      .def_readonly("max_time", &SettleParams::max_time, "s")
      .def_readonly("rest_speed", &SettleParams::rest_speed, "m/s: bodies whose mean speed over rest_duration is below this (and its angular analogue) are at rest")
      .def_readonly("rest_angular_speed", &SettleParams::rest_angular_speed, "rad/s: the angular analogue of rest_speed")
      .def_readonly("rest_duration", &SettleParams::rest_duration, "s: the window over which the mean speeds are taken")
      .def_readonly("solver_iterations", &SettleParams::solver_iterations, "sequential-impulse iterations per step")
      .def_readonly("rolling_friction", &SettleParams::rolling_friction, "objects' rolling friction coefficient (dimensionless)")
      .def_readonly("spinning_friction", &SettleParams::spinning_friction, "objects' spinning friction coefficient (m)")
      .def_readonly("lost_depth", &SettleParams::lost_depth, "m, >= 0: an object whose settled centre of mass is more than this below the platform top (z = 0) is lost (SettledScene::lost), as is one whose centre ends outside the platform's x-y extents. A resting object's centre lies above z = 0 (less the few mm a contact may sink), so 1 cm, half the default platform thickness, only catches objects that fell through or off.");
  py::class_<ProtocolView>(m, "Protocol", "A lift protocol file, loaded and validated (read-only; docs/physics.md)")
      .def_readonly("source", &ProtocolView::source, "the file it was loaded from")
      .def_readonly("verdict", &ProtocolView::verdict, "the robust verdict's ensemble, its `verdict:` section")
      .def_readonly("settle", &ProtocolView::settle, "the settle's parameters, its `settle:` section (SettleParams)")
      .def_readonly("time_step", &ProtocolView::time_step, "s, fixed physics step")
      .def_readonly("solver_iterations", &ProtocolView::solver_iterations, "constraint solver iterations per physics step")
      .def_readonly("pregrasp_offset", &ProtocolView::pregrasp_offset, "m, start this far back along the approach axis")
      .def_readonly("approach_speed", &ProtocolView::approach_speed, "m/s")
      .def_readonly("close_speed", &ProtocolView::close_speed, "m/s per finger")
      .def_readonly("close_timeout", &ProtocolView::close_timeout, "s")
      .def_readonly("lift_height", &ProtocolView::lift_height, "m")
      .def_readonly("lift_speed", &ProtocolView::lift_speed, "m/s")
      .def_readonly("hold_time", &ProtocolView::hold_time, "s")
      .def_readonly("success_min_rise", &ProtocolView::success_min_rise, "m the object must rise with the gripper")
      .def_readonly("approach_max_push", &ProtocolView::approach_max_push, "m: an object pushed, or a finger deflected, farther during approach fails the trial")
      .def_readonly("stall_speed", &ProtocolView::stall_speed, "m/s: fingers slower than this are stalled")
      .def_readonly("stall_time", &ProtocolView::stall_time, "s the fingers must stay stalled (after contact) to end closing")
      .def_readonly("missed_margin", &ProtocolView::missed_margin, "m: fingers closed to within this of opening_min grasp nothing")
      .def_readonly("touch_distance", &ProtocolView::touch_distance, "m: a contact point this close (or penetrating) is a touch")
      .def_readonly("rolling_friction", &ProtocolView::rolling_friction, "objects' rolling friction coefficient (dimensionless)")
      .def_readonly("spinning_friction", &ProtocolView::spinning_friction, "objects' spinning friction coefficient (m)")
      .def_readonly("pad_rolling_friction", &ProtocolView::pad_rolling_friction, "Bullet's two rolling-friction rows at every gripper-object contact point. false: gripper contacts keep only their spinning-friction row, 16 % fewer instructions per trial but a bagged box fails its approach (docs/physics.md, \"Where a trial's time goes\").")
      .def_readonly("freeze_until_reached", &ProtocolView::freeze_until_reached, "true: every object (with its bag shell) starts the trial frozen (held still like the platform) and is released, for good, once an awake body (palm, finger, released object) comes within wake_distance of it. Objects nothing reaches then cost nothing (docs/physics.md, \"Objects frozen until reached\").")
      .def_readonly("wake_distance", &ProtocolView::wake_distance, "m: contact distance that releases a frozen object")
      .def_readonly("max_body_speed", &ProtocolView::max_body_speed, "m/s: any body faster is an unstable simulation")
      .def_readonly("max_angular_speed", &ProtocolView::max_angular_speed, "rad/s: any body faster is an unstable simulation")
      .def_readonly("max_penetration", &ProtocolView::max_penetration, "m: any deeper contact is an unstable simulation")
      .def_readonly("score_slip_scale", &ProtocolView::score_slip_scale, "m of slip that costs the full slip half of the score")
      .def_readonly("score_tilt_scale", &ProtocolView::score_tilt_scale, "deg of tilt that costs the full tilt half of the score")
      .def_readonly("approach_max_penetration", &ProtocolView::approach_max_penetration, "m: a gripper body deeper in an object during approach fails the trial")
      .def_readonly("shake_enabled", &ProtocolView::shake_enabled, "after hold, five tugs on the held object (docs/physics.md, \"Shake\")")
      .def_readonly("shake_force_g", &ProtocolView::shake_force_g, "tug force in multiples of the held object's weight m g (dimensionless), >= 0")
      .def_readonly("shake_lateral", &ProtocolView::shake_lateral, "lateral part L of the tug directions (0,0,1), (0,±L,1), (±L,0,1) in frame G, >= 0")
      .def_readonly("shake_tug_time", &ProtocolView::shake_tug_time, "s each tug lasts, ramps included")
      .def_readonly("shake_ramp_time", &ProtocolView::shake_ramp_time, "s of minimum-jerk force ramp at each end of a tug, <= shake_tug_time / 2")
      .def_readonly("groove_depth", &ProtocolView::groove_depth, "m a grooved pad's V (across the full pad width) is cut into the pad face, in (0, 0.1], < finger_thickness")
      .def_readonly("pad_stiffness", &ProtocolView::pad_stiffness, "N/m, contact stiffness of a padded finger (interface: padded)")
      .def_readonly("pad_damping", &ProtocolView::pad_damping, "N s/m, contact damping of a padded finger")
      .def_readonly("pad_friction_scale", &ProtocolView::pad_friction_scale, "padded pads' friction = gripper friction × this (rubber), > 0")
      .def_readonly("gripper_sat", &ProtocolView::gripper_sat, "Pairs with a palm or finger body go through Bullet's SAT polyhedral narrow phase (false: GJK/EPA, whose contacts come late and deep; docs/physics.md, \"Narrow phase\").")
      .def_readonly("gripper_sat_fallback", &ProtocolView::gripper_sat_fallback, "With gripper_sat: a hull pair whose SAT pass finds no contact point while GJK/EPA finds the two penetrating gets GJK/EPA's deepest point (Bullet's face clipping can miss a contact; docs/physics.md, \"Narrow phase\").")
      .def_readonly("taking_part_sat", &ProtocolView::taking_part_sat, "With gripper_sat: pairs with an object taking part in the grasp (one touched by the gripper or by an object taking part) go through SAT too, not GJK/EPA: every pair the instability check watches (docs/physics.md, \"Narrow phase\").")
      .def_readonly("gripper_margin", &ProtocolView::gripper_margin, "m, > 0: collision margin of the palm and finger shapes, inside their envelope (at most 80 % of a box's smallest half extent).")
      .def_readonly("cylinder_sides", &ProtocolView::cylinder_sides, "Sides of the right prism a cylinder object is simulated as in the trial (a hull with polyhedral features, so the gripper's SAT narrow phase applies; same area and inertia), >= 8; 0: Bullet's implicit cylinder (GJK/EPA; docs/physics.md, \"Narrow phase\").")
      .def_readonly("finger_mass_ratio", &ProtocolView::finger_mass_ratio, "Each finger is simulated with at most this x the mass of the grasp target (the object whose bounding box is nearest the point between the pads at the grasp pose), never more than the gripper's finger_mass; 0: always finger_mass (docs/physics.md, \"Finger mass\").")
      .def_readonly("refine_attempts", &ProtocolView::refine_attempts, "A trial that ends as an unstable simulation is run again from the start, up to this many times, each time with steps refine_step_divisor times shorter and at least refine_solver_iterations iterations; the last run is the outcome (docs/physics.md, \"Refinement\"). 0: never.")
      .def_readonly("refine_step_divisor", &ProtocolView::refine_step_divisor, "each refinement divides the step by this, in [1, 16]")
      .def_readonly("refine_solver_iterations", &ProtocolView::refine_solver_iterations, "solver iterations of a refined run, at least")
      .def("__repr__", [](const ProtocolView& p) { return "<graspcell.Protocol from " + p.source.string() + ">"; });
}

}  // namespace

void bind_views(py::module_& m) {
  bind_gripper(m);
  bind_weights(m);
  bind_protocol(m);
  m.def("load_gripper", &gripper_view, py::arg("path"),
        "Loads and validates a gripper file (docs/formats.md); raises InputError on bad input.");
  m.def("load_weights", &weights_view, py::arg("path"),
        "Loads and validates a criteria weights file and its `plan:` section; raises InputError on bad input.");
  m.def("load_protocol", &protocol_view, py::arg("path"),
        "Loads and validates a lift protocol file and its `settle:` section; raises InputError on bad input.");
}

}  // namespace graspcell
