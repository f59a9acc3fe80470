#pragma once
/// What the Python module's files share (src/python): JSON records as Python
/// objects and a run's loaded inputs from Python arguments.
#include <atomic>
#include <functional>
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

/// Runs `work` without the GIL on this thread. On Python's main thread (with
/// Python's SIGINT handler in place) a SIGINT meanwhile (Ctrl-C) cancels
/// `cancel` and stores SIGINT in `stop_signal` (either may be null) so that
/// `work` ends at its next cancellation point; then Python's handler runs
/// (KeyboardInterrupt by default) and its error is raised, whatever `work`
/// ended with. Otherwise `work`'s own exception, if any, propagates. Called
/// with the GIL held.
void run_interruptibly(const std::function<void()>& work, CancelToken* cancel, std::atomic<int>* stop_signal);

/// run_interruptibly for a loop run: `request` gets a fresh cancel token,
/// the one a SIGINT sets.
void run_loop_interruptibly(LoopRequest& request, const std::function<void()>& work);

/// Binds execute, experiment and calibrate (python/batch.cpp).
void bind_batch(pybind11::module_& m);

}  // namespace graspcell
