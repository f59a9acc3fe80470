#include "cli/calibrate_command.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "calibrate/calibrate.hpp"
#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "io/io.hpp"
#include "parsing/load.hpp"

namespace graspcell {
namespace fs = std::filesystem;

namespace {

std::string percent(const Interval& i) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%5.1f %% [%5.1f, %5.1f]", 100 * i.value, 100 * i.lo, 100 * i.hi);
  return buf;
}

std::string rho(const Interval& i) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%+.3f [%+.3f, %+.3f]", i.value, i.lo, i.hi);
  return buf;
}

}  // namespace

void run_calibrate(const CalibrateRequest& request, std::ostream& log) {
  const CriteriaWeights base = load_weights(request.weights);
  const PlanParams plan = load_plan_params(request.weights);
  const ResultRows rows = read_results(request.results);
  CalibrationOptions options;
  options.folds = request.folds;
  options.seed = request.seed;
  options.bootstrap = request.bootstrap;
  if (!request.criteria.empty()) {
    options.fit.free.fill(false);
    for (const std::string& name : request.criteria) {
      const int k = criterion_index(name);
      if (k < 0) throw InputError("calibrate", 0, "--criteria", "unknown criterion '" + name + "'");
      options.fit.free[static_cast<std::size_t>(k)] = true;
    }
  }
  if (request.ranker) options.fixed_model = SuccessModel::load(*request.ranker);
  const Calibration cal = calibrate(rows, base.weights, options);
  if (request.ranker_out && !cal.ranker->model)
    throw InputError(request.results.front(), 0, "--ranker-out",
                     "no success model can be fitted: every choosable row has the same expected success");

  CriteriaWeights fitted = base;
  fitted.weights = cal.calibrated;
  const std::string target = calibration_target(cal);
  const std::string judged = target == "single trial" ? " lift trials), " : " candidates, target " + target + "), ";
  const std::string header = "# Calibrated by `graspcell calibrate` from " + std::to_string(cal.all.scenes) +
                             " scenes (" + std::to_string(cal.all.rows) + judged + std::to_string(cal.options.folds) +
                             "-fold cross-validated by scene: see calibration.json and docs/calibration.md.\n";
  const fs::path out = request.out;
  const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
  fs::create_directories(dir);
  const nlohmann::json report = calibration_to_json(cal);
  save_weights(out, fitted, plan, header);
  write_json(dir / "calibration.json", report);
  if (request.ranker_out) cal.ranker->model->save(*request.ranker_out);

  const Figures& f = cal.all;
  log << "scenes " << f.scenes << ", choosable trials " << f.rows << ", folds " << cal.options.folds << "\n"
      << "target " << target << " (" << cal.verdict_rows << " of " << cal.executed_rows
      << " executed rows with a robust verdict)\n"
      << "top-1 hand        " << percent(f.top1_hand) << "\n"
      << "top-1 calibrated  " << percent(f.top1_calibrated) << "  (held out)\n"
      << "top-1 random      " << percent(f.top1_random) << "\n"
      << "top-1 oracle      " << percent(f.top1_oracle) << "\n"
      << "spearman rho hand " << rho(f.spearman_rho) << " pooled, " << rho(f.spearman_rho_within_scene)
      << " within scene\n";
  for (const auto& [name, m] : cal.ranker->models) {
    char brier[32];
    std::snprintf(brier, sizeof brier, "%.4f", m.brier);
    log << "top-1 " << name << (name == "forest" ? "    " : "  ") << "    " << percent(m.top1) << "  (held out, Brier "
        << brier << ")\n";
  }
  log << "top-1 fitted ranker " << percent(cal.ranker->chosen.top1_calibrated) << "  (held out; folds chose";
  for (const std::string& c : cal.ranker->fold_choice) log << " " << c;
  log << ")\n";
  if (cal.fixed_model) {
    char brier[32];
    std::snprintf(brier, sizeof brier, "%.4f", cal.fixed_model->brier);
    log << "top-1 --ranker       " << percent(cal.fixed_model->top1) << "  (fixed, Brier " << brier << ")\n";
  }
  if (request.ranker_out)
    log << "wrote " << request.ranker_out->string() << " (" << success_model_name(cal.ranker->model->kind()) << ")\n";
  log
      << "wrote " << out.string() << " and " << (dir / "calibration.json").string() << "\n";
}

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
