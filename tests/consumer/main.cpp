// The whole loop on a scene from another project, through the installed
// package: plan, lift the best grasp, say whether it held.
// Usage: lift_best SCENE.yaml WEIGHTS.yaml PROTOCOL.yaml
#include <cstddef>
#include <iostream>

#include <graspcell/core/version.hpp>
#include <graspcell/loop/loop.hpp>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: lift_best SCENE.yaml WEIGHTS.yaml PROTOCOL.yaml\n";
    return 2;
  }
  std::cout << "graspcell " << graspcell::version() << " (git " << graspcell::git_revision() << ")\n";
  graspcell::LoopResult result;
  try {
    const graspcell::LoopInputs inputs = graspcell::load_loop_inputs(argv[1], {}, argv[2], argv[3]);
    result = graspcell::Loop().run(inputs, graspcell::LoopRequest{});  // every stage, up to the lift trial
  } catch (const graspcell::InputError& e) {  // names the file, line and key
    std::cerr << e.what() << "\n";
    return 2;
  }
  if (!result.plan->best) {
    std::cout << "no grasp\n";
    return 1;
  }
  const graspcell::Candidate& best = result.plan->candidates[static_cast<std::size_t>(*result.plan->best)];
  const graspcell::LiftOutcome& lift = result.trials.front().outcome;
  std::cout << "best grasp " << best.id << " (" << best.grasp.gripper << ") at "
            << best.grasp.X_WG.translation().transpose() << " m, score " << best.score << "\n"
            << (lift.success ? "lifted" : "dropped") << ", rose " << lift.lift_height * 1000 << " mm\n";
  return lift.success ? 0 : 1;
}
