#pragma once
/// What the Python module's files share (src/python): JSON records as Python
/// objects and a run's loaded inputs from Python arguments.
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "loop/loop.hpp"
#include "python/views.hpp"

namespace graspcell {

/// A JSON record as the Python objects json.loads makes of its text (dicts,
/// lists, numbers, strings, None; a non-finite number None, as the text has
/// it), converted directly.
pybind11::object from_json(const nlohmann::json& record);

/// The loop's inputs: `scene`, `grippers` (views or files; empty: the
/// scene's), the weights and protocol (views or files; default the shipped
/// scenes/config ones). Throws InputError. Needs no GIL.
LoopInputs loop_inputs(const Scene& scene, const std::vector<GripperArg>& grippers,
                       const std::optional<WeightsArg>& weights, const std::optional<ProtocolArg>& protocol);

/// Binds execute, experiment and calibrate (python/batch.cpp).
void bind_batch(pybind11::module_& m);

}  // namespace graspcell
