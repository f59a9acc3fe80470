#pragma once
/// `graspcell compare RUN_A RUN_B [--out FILE]`: trial-by-trial agreement of
/// two runs of one experiment, e.g. under two lift protocols (docs/experiments.md).
#include <filesystem>
#include <functional>
#include <ostream>

#include <CLI/CLI.hpp>

namespace graspcell {

/// What `graspcell compare` was asked to do.
struct CompareRequest {
  std::filesystem::path a, b;  ///< results.jsonl files, or directories holding one
  std::filesystem::path out;   ///< agreement JSON to write; empty: summary only
};

/// Reads both runs, compares them and prints a summary to `log`; writes
/// `out` (atomically) when set. Throws InputError before writing on bad input.
void run_compare(const CompareRequest& request, std::ostream& log);

/// Registers the subcommand; when parsed, `run_command` runs it.
void add_compare_command(CLI::App& app, std::function<void()>& run_command);

}  // namespace graspcell
