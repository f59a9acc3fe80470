#pragma once
/// `graspcell calibrate RESULTS.jsonl... --out weights.yaml`: criteria weights
/// fitted to lift trials, cross-validated by scene (docs/calibration.md).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace graspcell {

/// What `graspcell calibrate` was asked to do.
struct CalibrateRequest {
  std::vector<std::filesystem::path> results;  ///< results.jsonl files, merged by key
  std::filesystem::path out;                   ///< weights YAML to write; calibration.json goes beside it
  std::filesystem::path weights;               ///< hand weights; their thresholds and plan settings are kept
  int folds = 5;
  std::uint64_t seed = 1;
  int bootstrap = 1000;
  std::vector<std::string> criteria;           ///< names the fit may weight (kCriterionNames); empty: all
  std::optional<std::filesystem::path> ranker_out;  ///< success model to write (for --ranker), if any
  std::optional<std::filesystem::path> ranker;      ///< success model to score fixed on the rows, if any
};

/// Reads and checks everything, fits, then writes out and calibration.json
/// beside it (atomically). Throws InputError before writing on bad input.
void run_calibrate(const CalibrateRequest& request, std::ostream& log);

/// Registers the subcommand; when parsed, `run_command` runs it.
void add_calibrate_command(CLI::App& app, std::function<void()>& run_command);

}  // namespace graspcell
