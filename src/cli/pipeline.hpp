#pragma once
/// The loop, stage by stage, with its files (docs/outputs.md). Thin
/// orchestration: each stage's work lives in its own library.
#include <filesystem>
#include <optional>
#include <ostream>
#include <vector>

namespace graspcell {

/// The last stage a run performs.
enum class Stage { Render = 0, Sense = 1, Plan = 2, Execute = 3 };

/// What `graspcell run|render|sense|plan|execute` was asked to do.
struct RunRequest {
  Stage last = Stage::Execute;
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
};

/// Runs the request; prints progress to `log` and the result to `out`.
/// Throws InputError on bad input, before anything is written.
void run_pipeline(const RunRequest& request, std::ostream& out, std::ostream& log);

}  // namespace graspcell
