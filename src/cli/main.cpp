/// graspcell: the workcell loop's command line (docs/cli.md).
#include <malloc.h>

#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/pipeline.hpp"
#include "scene/load.hpp"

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
  graspcell::RunRequest request;
  request.weights = std::string(GRASPCELL_DATA_DIR) + "/scenes/config/weights.yaml";
  request.protocol = std::string(GRASPCELL_DATA_DIR) + "/scenes/config/lift_protocol.yaml";

  struct Command {
    const char* name;
    const char* help;
    graspcell::Stage stage;
    bool allow_from;
  };
  const Command commands[] = {
      {"run", "The whole loop: settle, render, sense, plan, execute the best grasp", graspcell::Stage::Execute,
       false},
      {"render", "Settle and render: left.png, right.png, camera.yaml, depth_gt.pfm, mask_gt.png",
       graspcell::Stage::Render, true},
      {"sense", "... and stereo + surface model: disparity.pfm, cloud.ply, depth_error.json, model.json",
       graspcell::Stage::Sense, true},
      {"plan", "... and plan: grasps.json (every candidate, seven criteria), overlay.png", graspcell::Stage::Plan,
       true},
      {"execute", "... and execute the best grasp in Bullet: trial.json", graspcell::Stage::Execute, true},
  };
  for (const Command& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    add_run_options(*sub, request, c.allow_from);
    const graspcell::Stage stage = c.stage;
    sub->callback([&request, stage] { request.last = stage; });
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_bad_input;
  }

  try {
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
