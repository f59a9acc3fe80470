#pragma once
/// POST /v1/plan's work on a worker: the request's files read by the
/// command line's loaders, the loop run from the given stereo pair to the
/// plan, the answer as JSON (docs/serve.md, "POST /v1/plan").
#include <nlohmann/json.hpp>

#include "loop/loop.hpp"
#include "serve/request.hpp"

namespace graspcell {

/// The stereo pair of `request` as the loop takes it (8-bit, 3-channel BGR),
/// and the rig, weights and grippers of `cell` that the request replaces or
/// narrows. Reads the camera and weights files through a private temporary
/// folder with the command line's loaders; an InputError names
/// request.camera_name or weights_name instead of the temporary file. Throws InputError.
struct PlanInputs {
  LoopInputs inputs;
  StereoFrame frame;
};
PlanInputs plan_inputs(const PlanRequest& request, const LoopInputs& cell);

/// The answer to a plan: the top_k accepted candidates ranked by score (as
/// select_candidates ranks them), each as grasps.json writes a candidate
/// plus its `rank`; `best`; the model summary; the stage times (ms).
nlohmann::json plan_response(const LoopResult& result, const std::vector<GripperSpec>& grippers, int top_k);

}  // namespace graspcell
