#include "cli/report_command.hpp"

#include <iostream>
#include <memory>

#include "calibrate/calibrate.hpp"
#include "core/errors.hpp"
#include "io/io.hpp"
#include "report/report.hpp"

namespace graspcell {
namespace fs = std::filesystem;

void run_report(const ReportRequest& request, std::ostream& log) {
  const fs::path results = request.dir / "results.jsonl";
  if (!fs::is_regular_file(results)) throw InputError(results, 0, "", "no results file (run graspcell experiment)");
  const ResultRows rows = read_results({results});
  std::optional<nlohmann::json> calibration;
  if (request.calibration) {
    calibration = read_json(*request.calibration);
    check_calibration(*calibration, *request.calibration);
  } else if (fs::is_regular_file(request.dir / "calibration.json")) {
    calibration = read_json(request.dir / "calibration.json");
    check_calibration(*calibration, request.dir / "calibration.json");
  }
  ReportOptions options;
  options.gallery = request.gallery;
  options.title = "graspcell report: " + fs::absolute(request.dir).lexically_normal().filename().string();
  const std::string html = report_html(rows, calibration, options);
  write_text(request.dir / "report.html", html);
  log << "wrote " << (request.dir / "report.html").string() << " (" << html.size() / 1024 << " KiB)\n";
}

void add_report_command(CLI::App& app, std::function<void()>& run_command) {
  auto request = std::make_shared<ReportRequest>();
  CLI::App* sub = app.add_subcommand(
      "report",
      "DIR/report.html from DIR/results.jsonl (and calibration.json): success by object kind and gripper, "
      "failures, calibration, rank vs lift score, weights, a gallery; one self-contained file");
  sub->add_option("dir", request->dir, "Experiment folder holding results.jsonl")->required();
  sub->add_option("--calibration", request->calibration, "calibration.json to show (default: DIR/calibration.json if present)");
  sub->add_option("--gallery", request->gallery, "Scenes in the gallery, failures first")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  sub->callback([request, &run_command] { run_command = [request] { run_report(*request, std::cout); }; });
}

}  // namespace graspcell
