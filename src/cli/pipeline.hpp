#pragma once
/// `graspcell run|render|sense|plan|execute`: the loop (loop/loop.hpp) with
/// its files (docs/outputs.md). The stages run in the loop; this front end
/// reads what `--from`, `--cloud` and `--grasps` give and writes each stage's
/// files as the loop reports it done.
#include <filesystem>
#include <optional>
#include <ostream>
#include <vector>

#include "loop/loop.hpp"

namespace graspcell {

/// What `graspcell run|render|sense|plan|execute` was asked to do.
struct RunRequest {
  Stage last = Stage::Execute;                 ///< render: Render, sense: Model, plan: Plan, run and execute: Execute
  std::filesystem::path scene;
  std::filesystem::path out;
  std::optional<std::filesystem::path> from;   ///< reuse this run's outputs of the stages before `last`
  std::vector<std::filesystem::path> grippers; ///< overrides the scene's `grippers`
  std::filesystem::path weights;               ///< criteria weights file
  std::filesystem::path protocol;              ///< lift protocol file
  std::optional<std::filesystem::path> grasps; ///< execute: run these grasps (CSV or grasps.json) instead of the plan's best
  std::optional<int> top;                      ///< with grasps: only the first K (grasps.json: the K best)
  int jobs = 1;                                ///< with grasps: trial worker threads, >= 1 (rows never depend on it)
  bool timing = true;                          ///< with grasps: write each row's wall_ms
  bool exhaustive = false;                     ///< plan every candidate fully (overrides the weights file's plan.exhaustive)
  std::optional<std::filesystem::path> cloud;  ///< plan: model and plan this point cloud (.ply/.pcd, world frame) instead of settle/render/stereo
  std::optional<std::filesystem::path> ranker; ///< rank by this success model (`calibrate --ranker-out`) instead of the weights
};

/// Runs the request; prints progress to `log` and the result to `out`.
/// Throws InputError on bad input, before anything is written.
void run_pipeline(const RunRequest& request, std::ostream& out, std::ostream& log);

}  // namespace graspcell
