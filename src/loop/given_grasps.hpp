#pragma once
/// Grasps given from outside the planner: a grasps file read into trial
/// requests, and the trials.jsonl row of each trial run. Shared by
/// `graspcell execute --grasps` and `POST /v1/execute`.
#include <filesystem>
#include <optional>
#include <vector>

#include "loop/loop.hpp"
#include "records/run_files.hpp"

namespace graspcell {

/// The grasps of `file` (grasps.json or another planner's CSV, docs/physics.md
/// "Batch execution"; only the first `top` if given), each as a TrialRequest
/// with selection "given". Throws InputError naming the file, line and key
/// for a gripper not in `grippers` (non-empty) or an opening outside its range.
std::vector<TrialRequest> read_given_grasps(const std::filesystem::path& file, const std::vector<GripperSpec>& grippers,
                                            std::optional<int> top);

/// The trials.jsonl row of grasp `index` of a grasps file (the request's
/// candidate: its id in a grasps.json), with its verdict if judged; `wall_ms`
/// only if `timing`.
GraspTrialRecord trial_row(int index, const TrialResult& trial, bool timing);

}  // namespace graspcell
