#pragma once
/// `graspcell generate --seed S --objects N [--pile] [--bagged F] [--kinds ...]
/// [--mesh-dir DIR] --out scene.yaml`: a seeded random scene file
/// (scenegen/generate.hpp, docs/cli.md).
#include <functional>

#include <CLI/CLI.hpp>

namespace graspcell {

/// Registers the subcommand; when parsed, `run_command` writes the scene.
void add_generate_command(CLI::App& app, std::function<void()>& run_command);

}  // namespace graspcell
