#pragma once
/// `graspcell experiment EXP.yaml --out DIR` and `graspcell merge DIR...
/// --out DIR` (docs/experiments.md).
#include <functional>

#include <CLI/CLI.hpp>

namespace graspcell {

/// Registers `experiment` and `merge`; when parsed, `run_command` runs it.
/// `exit_status` receives the experiment's status (0, 1 or 130 when interrupted).
void add_experiment_commands(CLI::App& app, std::function<void()>& run_command, int& exit_status);

}  // namespace graspcell
