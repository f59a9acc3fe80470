#pragma once
/// `graspcell execute SCENE --grasps FILE`: a batch of lift trials, one fresh
/// Bullet world per grasp, from one settled scene, written to trials.jsonl
/// (docs/outputs.md, docs/physics.md "Batch execution"). The trials run in
/// the loop (loop/loop.hpp) as given grasps.
#include <ostream>
#include <optional>

#include "cli/pipeline.hpp"
#include "loop/loop.hpp"

namespace graspcell {

/// The --grasps path of `graspcell execute`: reads request.grasps (InputError
/// before anything is written), settles the scene (or reuses
/// request.from/settled.json), runs every grasp on request.jobs threads and
/// writes DIR/settled.json, DIR/trials.jsonl and DIR/summary.json atomically.
void execute_grasp_file(const RunRequest& request, const LoopInputs& in, std::ostream& out, std::ostream& log);

}  // namespace graspcell
