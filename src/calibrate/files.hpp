#pragma once
/// `graspcell calibrate`'s work on files (docs/calibration.md): results.jsonl
/// in; the fitted weights file, calibration.json beside it and optionally the
/// success model out. The command line and the Python module both call it.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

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

}  // namespace graspcell
