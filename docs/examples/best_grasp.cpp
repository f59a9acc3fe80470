// A new front end in a page: run the loop on a scene file, print the best grasp.
// Usage: best_grasp SCENE.yaml WEIGHTS.yaml PROTOCOL.yaml
#include <iostream>

#include "loop/loop.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: best_grasp SCENE.yaml WEIGHTS.yaml PROTOCOL.yaml\n";
    return 2;
  }
  graspcell::LoopResult result;
  try {
    const graspcell::LoopInputs inputs = graspcell::load_loop_inputs(argv[1], {}, argv[2], argv[3]);
    graspcell::LoopRequest request;
    request.last = graspcell::Stage::Plan;  // settle, sense and plan; Stage::Execute lifts it too
    result = graspcell::Loop().run(inputs, request);
  } catch (const std::exception& e) {  // InputError names the file, line and key
    std::cerr << e.what() << "\n";
    return 2;
  }
  if (!result.plan->best) {
    std::cout << "no grasp\n";
    return 1;
  }
  const graspcell::Candidate& best = result.plan->candidates[static_cast<std::size_t>(*result.plan->best)];
  std::cout << "best grasp " << best.id << " (" << best.grasp.gripper << ") at "
            << best.grasp.X_WG.translation().transpose() << " m, score " << best.score << "\n";
  return 0;
}
