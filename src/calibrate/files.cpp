// `graspcell calibrate`'s files: read results, fit, write the weights, calibration.json and the ranker.
#include "calibrate/files.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

#include "calibrate/calibrate.hpp"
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
  log << "wrote " << out.string() << " and " << (dir / "calibration.json").string() << "\n";
}

}  // namespace graspcell
