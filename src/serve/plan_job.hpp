#pragma once
/// POST /v1/plan's and POST /v1/execute's work on a worker: the request's
/// files read by the command line's loaders, the loop run (from the given
/// stereo pair to the plan; or the settle and the given grasps' lift trials),
/// the answer as JSON (docs/serve.md).
#include <memory>

#include <nlohmann/json.hpp>

#include "core/cancel.hpp"

#include "loop/loop.hpp"
#include "serve/request.hpp"

namespace graspcell {

/// What the loop is given for `request` (its stereo pair as 8-bit,
/// 3-channel BGR images, or its point cloud) and the inputs of `cell` with
/// the rig, weights and grippers the request replaces or narrows. Reads the
/// request's camera, weights and cloud files through a private temporary
/// folder with the command line's loaders; an InputError names the file as
/// the request did (RequestFile::name), not the temporary file.
struct PlanInputs {
  LoopInputs inputs;
  LoopGiven given;
};
PlanInputs plan_inputs(const PlanRequest& request, const LoopInputs& cell);

/// {error, field, line}: the body of every error answer (field "" and line
/// 0 are written as null).
nlohmann::json error_body(const std::string& error, const std::string& field = "", int line = 0);

/// An HTTP status and its JSON body.
struct Answer {
  int status = 500;
  nlohmann::json body;
};

/// The answer to an InputError: 413 for RequestTooLarge, else 400, with its
/// FILE:LINE: KEY: message text, key and line.
Answer input_error_answer(const InputError& e);

/// Runs POST /v1/plan's work on `loop`: plan_inputs, the loop from the
/// given pair or cloud to the plan, plan_response. The loop stops at its
/// next cancellation point once `cancel` is set (a 504 answer). Never
/// throws: bad input is input_error_answer, any other failure a 500.
Answer run_plan(const PlanRequest& request, const LoopInputs& cell, Loop& loop,
                std::shared_ptr<const CancelToken> cancel = nullptr);

/// The answer to a plan: the top_k accepted candidates ranked by score (as
/// select_candidates ranks them), each as grasps.json writes a candidate
/// plus its `rank`; `best`; the model summary (with `points` for a given
/// cloud); the times of the stages that ran (ms).
nlohmann::json plan_response(const LoopResult& result, const std::vector<GripperSpec>& grippers, int top_k,
                             bool given_cloud);

/// Runs POST /v1/execute's work on `loop`: the request's scene (with the
/// grippers, protocol and settings of `cell`) settled, then each given grasp
/// lifted as `graspcell execute --grasps` does (robustly when the protocol
/// says so). 200 with {`trials`: trials.jsonl's rows, `lifted`, `timing_ms`
/// {settle, execute}}; bad input (a scene whose settle loses an object
/// included) is input_error_answer, cancelled (as run_plan) a 504, any other
/// failure a 500. Never throws.
Answer run_execute(const ExecuteRequest& request, const LoopInputs& cell, Loop& loop,
                   std::shared_ptr<const CancelToken> cancel = nullptr);

}  // namespace graspcell
