#pragma once
/// `graspcell calibrate RESULTS.jsonl... --out weights.yaml`: criteria weights
/// fitted to lift trials, cross-validated by scene (docs/calibration.md).
#include <functional>

#include <CLI/CLI.hpp>

#include "calibrate/files.hpp"

namespace graspcell {

/// Registers the subcommand; when parsed, `run_command` runs it.
void add_calibrate_command(CLI::App& app, std::function<void()>& run_command);

}  // namespace graspcell
