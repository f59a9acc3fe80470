#pragma once
/// Read-only Python views of the loaded input files (docs/python.md): a
/// gripper, a criteria weights file and a lift protocol file, each validated
/// by its loader (parsing/load.hpp) and remembering the file it came from.
#include <filesystem>
#include <variant>
#include <vector>

#include <pybind11/pybind11.h>

#include "core/params.hpp"
#include "scene/gripper.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// graspcell.Gripper: a gripper file, loaded.
struct GripperView : GripperSpec {
  std::filesystem::path source;  ///< the file it was loaded from
};

/// graspcell.Weights: a criteria weights file, loaded (its `plan:` section too).
struct WeightsView : CriteriaWeights {
  PlanParams plan;
  std::filesystem::path source;  ///< the file it was loaded from
};

/// graspcell.Protocol: a lift protocol file, loaded (its `settle:` section too).
struct ProtocolView : LiftProtocol {
  SettleParams settle;
  std::filesystem::path source;  ///< the file it was loaded from
};

/// A view, or the path of a file to load into one (a run()'s argument).
using GripperArg = std::variant<GripperView, std::filesystem::path>;
using WeightsArg = std::variant<WeightsView, std::filesystem::path>;
using ProtocolArg = std::variant<ProtocolView, std::filesystem::path>;

/// Loads a file into its view. Throw InputError.
GripperView gripper_view(const std::filesystem::path& file);
WeightsView weights_view(const std::filesystem::path& file);
ProtocolView protocol_view(const std::filesystem::path& file);

/// The view given, or the file loaded. Throw InputError.
GripperView as_view(const GripperArg& arg);
WeightsView as_view(const WeightsArg& arg);
ProtocolView as_view(const ProtocolArg& arg);

/// The grippers a run plans for: `given` (views or files) in order, else the
/// scene's (gripper_files). Throws InputError when two share a name.
std::vector<GripperSpec> run_grippers(const Scene& scene, const std::vector<GripperArg>& given);

/// Binds Gripper, Weights (with CriterionWeights, PlanParams), Protocol (with
/// VerdictParams, SettleParams) and load_gripper, load_weights, load_protocol.
void bind_views(pybind11::module_& m);

}  // namespace graspcell
