#pragma once
/// `graspcell serve`: the planner as a workcell service (serve/service.hpp,
/// docs/serve.md). Prints "listening on HOST:PORT" once bound; SIGINT or
/// SIGTERM drains the requests in flight and ends it with status 0.
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include <CLI/CLI.hpp>

namespace graspcell {

/// Registers the subcommand; when parsed, `run_command` runs it.
/// `data`: the data folder (data_dir()), whose demo scene, weights and protocol are the defaults.
void add_serve_command(CLI::App& app, std::function<void()>& run_command, const std::filesystem::path& data);

}  // namespace graspcell
