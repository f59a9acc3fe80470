#pragma once
/// `graspcell report DIR`: DIR/report.html, one self-contained page of an
/// experiment's results and calibration (docs/calibration.md, Report).
#include <filesystem>
#include <functional>
#include <optional>
#include <ostream>

#include <CLI/CLI.hpp>

namespace graspcell {

/// What `graspcell report` was asked to do.
struct ReportRequest {
  std::filesystem::path dir;                        ///< experiment folder with results.jsonl
  std::optional<std::filesystem::path> calibration; ///< default: DIR/calibration.json when present
  int gallery = 60;                                 ///< scenes in the gallery, failures first
};

/// Reads DIR/results.jsonl (and the calibration), writes DIR/report.html
/// atomically. Throws InputError before writing on bad input.
void run_report(const ReportRequest& request, std::ostream& log);

/// Registers the subcommand; when parsed, `run_command` runs it.
void add_report_command(CLI::App& app, std::function<void()>& run_command);

}  // namespace graspcell
