/// graspcell: the workcell loop's command line (docs/cli.md).
#include <malloc.h>

#include <filesystem>
#include <functional>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/calibrate_command.hpp"
#include "cli/compare_command.hpp"
#include "cli/experiment_command.hpp"
#include "cli/generate_command.hpp"
#include "cli/pipeline.hpp"
#include "cli/report_command.hpp"
#include "cli/serve_command.hpp"
#include "cli/stereo_command.hpp"
#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "core/version.hpp"

namespace {

/// Exit statuses: 0 done, 1 internal failure, 2 bad input or usage.
constexpr int exit_bad_input = 2;
constexpr int exit_failure = 1;

void add_run_options(CLI::App& sub, graspcell::RunRequest& request, bool allow_from) {
  sub.add_option("scene", request.scene, "Scene file (YAML, docs/formats.md)")->required();
  sub.add_option("--out", request.out, "Output directory (created; files replaced atomically)")->required();
  if (allow_from)
    sub.add_option("--from", request.from,
                   "Reuse an earlier run's outputs of the stages before this one instead of recomputing them");
  sub.add_option("--gripper", request.grippers, "Gripper file (repeatable; default: the scene's grippers)");
  sub.add_option("--weights", request.weights, "Criteria weights file")->capture_default_str();
  sub.add_option("--protocol", request.protocol, "Lift protocol file")->capture_default_str();
  sub.add_option("--ranker", request.ranker,
                 "Rank the candidates by this success model (`graspcell calibrate --ranker-out`) instead of the "
                 "weighted sum; the weights still eliminate (docs/calibration.md, Fitted ranker)");
}

/// One loop verb: runs the loop up to `stage`.
struct LoopVerb {
  const char* name;
  const char* help;
  graspcell::Stage stage;
  bool allow_from;
};

const LoopVerb kLoopVerbs[] = {
    {"run", "The whole loop: settle, render, sense, plan, execute the best grasp", graspcell::Stage::Execute, false},
    {"render", "Settle and render: left.png, right.png, camera.yaml, depth_gt.pfm, mask_gt.png",
     graspcell::Stage::Render, true},
    {"sense", "... and stereo + surface model: disparity.pfm, cloud.ply, depth_error.json, model.json",
     graspcell::Stage::Model, true},
    {"plan", "... and plan: grasps.json (every candidate, seven criteria), overlay.png", graspcell::Stage::Plan, true},
    {"execute", "... and execute the best grasp in Bullet: trial.json", graspcell::Stage::Execute, true},
};

/// plan --cloud: plan on a point cloud from elsewhere (docs/cli.md).
void add_plan_cloud_option(CLI::App& plan_cmd, graspcell::RunRequest& request) {
  plan_cmd
      .add_option("--cloud", request.cloud,
                  "Plan on this point cloud (.ply or .pcd, world frame, z up, platform top at z = 0) instead of "
                  "settling, rendering and stereo; the scene file gives platform, obstacles, model settings and "
                  "grippers")
      ->check(CLI::ExistingFile)
      ->excludes("--from");
}

/// execute --grasps: a batch of lift trials instead of the plan's best (docs/physics.md).
void add_execute_batch_options(CLI::App& execute_cmd, graspcell::RunRequest& request) {
  CLI::Option* grasps_opt = execute_cmd.add_option(
      "--grasps", request.grasps,
      "Execute these grasps (grasps.json or CSV, docs/physics.md) instead of planning: OUT/trials.jsonl");
  execute_cmd.add_option("--top", request.top, "With --grasps: only the first K (grasps.json: the K best)")
      ->check(CLI::PositiveNumber)
      ->needs(grasps_opt);
  execute_cmd.add_option("--jobs", request.jobs, "With --grasps: trial threads (rows do not depend on it)")
      ->check(CLI::PositiveNumber)
      ->needs(grasps_opt)
      ->capture_default_str();
  execute_cmd.add_flag_callback("--no-timing", [&request] { request.timing = false; },
                                "With --grasps: omit wall_ms, so rows are byte-identical between runs")
      ->needs(grasps_opt);
}

/// The loop verbs (kLoopVerbs) and their options; the parsed one sets request.last.
void add_loop_commands(CLI::App& app, graspcell::RunRequest& request) {
  for (const LoopVerb& c : kLoopVerbs) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    add_run_options(*sub, request, c.allow_from);
    if (c.stage >= graspcell::Stage::Plan)
      sub->add_flag("--exhaustive", request.exhaustive,
                    "Evaluate every grasp candidate fully instead of pruning those that cannot be a best");
    const graspcell::Stage stage = c.stage;
    sub->callback([&request, stage] { request.last = stage; });
  }
  add_plan_cloud_option(*app.get_subcommand("plan"), request);
  add_execute_batch_options(*app.get_subcommand("execute"), request);
}

/// stereo: the disparity of an external rectified pair.
CLI::App* add_stereo_command(CLI::App& app, graspcell::StereoRequest& stereo) {
  CLI::App* stereo_cmd = app.add_subcommand(
      "stereo", "Disparity of an external rectified pair: disparity.pfm, and cloud.ply with --camera");
  stereo_cmd->add_option("--left", stereo.left, "Left image (reference)")->required();
  stereo_cmd->add_option("--right", stereo.right, "Right image")->required();
  stereo_cmd->add_option("--num-disparities", stereo.num_disparities, "Search range, px, multiple of 16")
      ->required();
  stereo_cmd->add_option("--min-disparity", stereo.min_disparity, "Smallest disparity, px")->capture_default_str();
  stereo_cmd->add_option("--camera", stereo.camera, "OpenCV FileStorage camera file (as camera.yaml)");
  stereo_cmd->add_option("--out", stereo.out, "Output directory")->required();
  return stereo_cmd;
}

/// Runs the parsed command: 0 when it ran through, else the exit status its exception maps to.
int run_parsed_command(const std::function<void()>& run_command, const CLI::App& stereo_cmd,
                       const graspcell::StereoRequest& stereo, const graspcell::RunRequest& request) {
  try {
    if (run_command)
      run_command();
    else if (stereo_cmd.parsed())
      graspcell::run_stereo(stereo, std::cerr);
    else
      graspcell::run_pipeline(request, std::cout, std::cerr);
  } catch (const graspcell::InputError& e) {
    std::cerr << "graspcell: error: " << e.what() << "\n";
    return exit_bad_input;
  } catch (const std::exception& e) {
    std::cerr << "graspcell: internal failure: " << e.what() << "\n";
    return exit_failure;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe allocates and frees large buffers every frame; without top
  // padding glibc returns them to the kernel and page-faults them back
  // (bench_render: 100k-triangle frame 161 -> 16 ms of main-thread CPU).
  mallopt(M_TOP_PAD, 64 << 20);
  CLI::App app{
      "graspcell: a stereo-vision grasp-planning workcell. Bullet settles the scene, OSMesa renders a stereo "
      "pair, OpenCV SGBM senses it, the planner ranks grasps on an extrusion model by seven criteria, and "
      "Bullet executes the best one. Exit status: 0 done, 1 internal failure, 2 bad input."};
  app.require_subcommand(1);
  const std::string version_line =
      std::string("graspcell ") + graspcell::version() + " (git " + graspcell::git_revision() + ")";
  app.set_version_flag("--version", version_line);
  // The version needs no data folder (everything else does, --help included: below).
  if (argc == 2 && std::string(argv[1]) == "--version") {
    std::cout << version_line << "\n";
    return 0;
  }
  graspcell::RunRequest request;
  // The defaults below (and the commands') live in the data folder: without one, no command runs.
  std::filesystem::path data;
  try {
    data = graspcell::data_dir();
    request.weights = data / "scenes/config/weights.yaml";
    request.protocol = data / "scenes/config/lift_protocol.yaml";
  } catch (const std::runtime_error& e) {
    std::cerr << "graspcell: error: " << e.what() << "\n";
    return exit_bad_input;
  }
  add_loop_commands(app, request);
  graspcell::StereoRequest stereo;
  const CLI::App* stereo_cmd = add_stereo_command(app, stereo);

  // Commands defined in their own files (src/cli/*_command.hpp) register here:
  // each adds its subcommand to `app` and, when parsed, sets `run_command`.
  std::function<void()> run_command;
  graspcell::add_calibrate_command(app, run_command);
  graspcell::add_compare_command(app, run_command);
  graspcell::add_report_command(app, run_command);
  graspcell::add_generate_command(app, run_command);
  graspcell::add_serve_command(app, run_command, data);
  int command_status = 0;  // a command that ends with a status of its own (experiment: 130 interrupted)
  graspcell::add_experiment_commands(app, run_command, command_status);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_bad_input;
  }
  const int failure = run_parsed_command(run_command, *stereo_cmd, stereo, request);
  return failure != 0 ? failure : command_status;
}
