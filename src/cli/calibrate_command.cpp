#include "cli/calibrate_command.hpp"

#include <iostream>
#include <memory>

#include "core/data_dir.hpp"

namespace graspcell {

void add_calibrate_command(CLI::App& app, std::function<void()>& run_command) {
  auto request = std::make_shared<CalibrateRequest>();
  request->weights = data_dir() / "scenes/config/weights.yaml";
  CLI::App* sub = app.add_subcommand(
      "calibrate",
      "Fit the criteria weights to lift trials for top-1 expected success (p_success of rows with a robust "
      "verdict, else the single trial), cross-validated by scene: the weights YAML and calibration.json beside it "
      "(docs/calibration.md)");
  sub->add_option("results", request->results, "results.jsonl files of `graspcell experiment` (merged by key)")
      ->required();
  sub->add_option("--out", request->out, "Weights file to write (calibration.json is written beside it)")->required();
  sub->add_option("--folds", request->folds, "Cross-validation folds (by scene)")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  sub->add_option("--weights", request->weights,
                  "Hand weights to compare with; their thresholds and plan settings are copied to --out")
      ->capture_default_str();
  sub->add_option("--seed", request->seed, "Seed of the fold assignment and the bootstrap")->capture_default_str();
  sub->add_option("--bootstrap", request->bootstrap, "Bootstrap resamples of the scenes for the 95 % intervals")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--criteria", request->criteria,
                  "Criteria the fit may weight, comma-separated names of calibration.json's weights (default: all); "
                  "the others keep weight 0 in every fitted weighting")
      ->delimiter(',');
  sub->add_option("--ranker-out", request->ranker_out,
                  "Success model to write (the better of logistic and forest by inner cross-validation, fitted on "
                  "every row), for `--ranker` of plan, run and experiment (docs/calibration.md, Fitted ranker)");
  sub->add_option("--ranker", request->ranker,
                  "A success model (--ranker-out of another calibration) to score fixed on these rows, beside the "
                  "--weights: calibration.json's fixed_model (docs/calibration.md, Validation)");
  sub->callback([request, &run_command] { run_command = [request] { run_calibrate(*request, std::cout); }; });
}

}  // namespace graspcell
