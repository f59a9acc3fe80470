#pragma once
/// Loading and validation of every input file (scene, gripper, weights,
/// protocol). Bad input throws InputError naming file, line and key; nothing
/// else in graspcell parses YAML.
#include <filesystem>
#include <string>

#include "core/errors.hpp"
#include "core/params.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Load a scene file; mesh paths and gripper paths resolve relative to it.
/// Meshes are loaded (assimp) and scaled. Throws InputError.
Scene load_scene(const std::filesystem::path& file);

/// As load_scene(file), its relative mesh and gripper paths resolved from
/// `folder` instead: a scene received elsewhere (graspcell serve) read as if
/// it lay in `folder`. Errors still name `file`.
Scene load_scene(const std::filesystem::path& file, const std::filesystem::path& folder);

/// Load a gripper file. Throws InputError.
GripperSpec load_gripper(const std::filesystem::path& file);

/// Load a criteria weights file. Throws InputError.
CriteriaWeights load_weights(const std::filesystem::path& file);

/// Load the planner's candidate and sampling parameters: the optional `plan:`
/// section of a criteria weights file (defaults when absent). Throws InputError.
PlanParams load_plan_params(const std::filesystem::path& file);

/// The text of a criteria weights file (the form of scenes/config/weights.yaml,
/// docs/formats.md), every field commented, preceded by `header` (comment
/// lines, each ending in '\n'). load_weights and load_plan_params read back
/// exactly `weights` and `plan` (numbers are written in their shortest exact
/// form). To write the file atomically, use save_weights (io/io.hpp).
std::string weights_yaml(const CriteriaWeights& weights, const PlanParams& plan, const std::string& header = "");

/// Load a lift protocol file. Throws InputError.
LiftProtocol load_protocol(const std::filesystem::path& file);

/// Load the settling parameters: the optional `settle:` section of a lift
/// protocol file (defaults when absent). Throws InputError.
SettleParams load_settle(const std::filesystem::path& file);

}  // namespace graspcell
