#pragma once
/// JSON forms of the stages' outputs that runs write and read back
/// (docs/outputs.md): settled.json, model.json, poses (grasps.json:
/// records/grasps.hpp).
/// Readers throw InputError naming the file and the field.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/model.hpp"
#include "physics/physics.hpp"
#include "plan/plan.hpp"
#include "scene/gripper.hpp"

namespace graspcell {

/// A pose as {"position": [x, y, z], "orientation": [qx, qy, qz, qw]}.
nlohmann::json pose_to_json(const Eigen::Isometry3d& X);
Eigen::Isometry3d pose_from_json(const nlohmann::json& j, const std::filesystem::path& file, const std::string& key);

nlohmann::json settled_to_json(const SettledScene& settled, const Scene& scene);
/// Reads settled poses; the object count must match the scene's.
SettledScene settled_from_json(const nlohmann::json& j, const Scene& scene, const std::filesystem::path& file);

nlohmann::json model_to_json(const SurfaceModel& model);
SurfaceModel model_from_json(const nlohmann::json& j, const std::filesystem::path& file);

/// One candidate of a grasps.json, as needed to execute it.
struct StoredGrasp {
  int id = 0;
  Grasp grasp;
};

/// The candidate `best` of a grasps.json (GraspsRecord, records/grasps.hpp;
/// nullopt when `best` is null). Reads only `best` and that candidate's
/// gripper, pose and opening, so that a trimmed or hand-edited file executes.
std::optional<StoredGrasp> best_grasp_from_json(const nlohmann::json& j, const std::filesystem::path& file);

/// "top" or "side", as grasps.json and results.jsonl name a GraspKind.
const char* kind_name(GraspKind kind);

}  // namespace graspcell
