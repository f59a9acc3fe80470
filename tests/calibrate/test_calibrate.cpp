// Calibration on hand-built rows whose answers are known.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "calibrate/calibrate.hpp"
#include "calibrate/fit_objective.hpp"
#include "core/errors.hpp"
#include "rows.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using testing::RowSpec;

fs::path temp_dir() {
  char pattern[] = "/tmp/graspcell_calibrate_XXXXXX";
  if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

ResultRows parse(const std::vector<RowSpec>& specs, const std::vector<nlohmann::json>& extra = {}) {
  std::stringstream s;
  for (const RowSpec& r : specs) s << testing::row_json(r).dump() << "\n";
  for (const nlohmann::json& j : extra) s << j.dump() << "\n";
  ResultRows rows;
  append_results(s, "results.jsonl", rows);
  finish_results(rows);
  return rows;
}

CriterionVector only(int k, double v) {
  CriterionVector c{};
  c[static_cast<std::size_t>(k)] = v;
  return c;
}

double share(const CriterionWeights& w, int k) {
  const CriterionVector v = to_vector(w);
  double sum = 0;
  for (double x : v) sum += x;
  return v[static_cast<std::size_t>(k)] / sum;
}

CalibrationOptions quick() {
  CalibrationOptions o;
  o.bootstrap = 200;
  o.success_models = false;  // the FittedRanker tests turn them on
  return o;
}

CalibrationOptions with_models() {
  CalibrationOptions o = quick();
  o.success_models = true;
  return o;
}

// Fitted weights are rounded to FitOptions::quantum (0.001): each is the
// double a weights file's 3-decimal text reads back as, so the file shows
// 0.236, not 0.23600000000000002.
TEST(Calibrate, FittedWeightsAreTheDoublesOfTheirRoundedDecimals) {
  const Calibration c = calibrate(parse(testing::height_decides(60, 6, 7)), CriterionWeights{}, quick());
  ASSERT_NE(c.final_fit.method, FitMethod::Hand);
  std::vector<CriterionWeights> all = c.fold_weights;
  all.push_back(c.calibrated);
  for (const CriterionWeights& w : all) {
    for (const double v : to_vector(w)) {
      char text[32];
      std::snprintf(text, sizeof text, "%.3f", v);
      EXPECT_EQ(std::strtod(text, nullptr), v) << text;
    }
  }
}

TEST(Calibrate, HeightDecidesSuccessAndTheHandWeightsDoNot) {
  const ResultRows rows = parse(testing::height_decides(60, 6, 7));
  const Calibration c = calibrate(rows, CriterionWeights{}, quick());
  EXPECT_EQ(c.all.scenes, 60);
  EXPECT_DOUBLE_EQ(c.all.top1_oracle.value, 1.0);
  EXPECT_NEAR(c.all.top1_random.value, 1.0 / 6.0, 1e-12);
  EXPECT_LT(c.all.top1_hand.value, 0.6);
  // Held out, the fitted weights find the highest grasp nearly everywhere.
  EXPECT_GE(c.all.top1_calibrated.value, 0.95);
  EXPECT_GT(share(c.calibrated, 2), 0.6) << "height share of the fitted weights";
  for (const CriterionWeights& w : c.fold_weights) EXPECT_GT(share(w, 2), 0.5);
  EXPECT_GT(c.all.gain.value, 0.3);
  EXPECT_NE(c.final_fit.method, FitMethod::Hand);
  EXPECT_LE(c.all.top1_calibrated.lo, c.all.top1_calibrated.value);
  EXPECT_GE(c.all.top1_calibrated.hi, c.all.top1_calibrated.value);
  // Lift score = height: the calibrated ranking agrees with it more than the hand one.
  EXPECT_GT(c.all.spearman_rho_calibrated.value, c.all.spearman_rho.value);
  EXPECT_EQ(c.by_gripper.size(), 2u);
  EXPECT_EQ(c.by_object_kind.size(), 2u);
  EXPECT_EQ(c.by_object_kind.at("box").scenes, 30);
  const nlohmann::json j = calibration_to_json(c);
  EXPECT_TRUE(j["goal"]["met"].get<bool>());
  for (const char* key : {"top1_hand", "top1_calibrated", "top1_random", "top1_oracle", "spearman_rho"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    for (const char* f : {"value", "lo", "hi", "n"}) EXPECT_TRUE(j[key].contains(f)) << key << "." << f;
    EXPECT_TRUE(j["by_gripper"]["wide"].contains(key));
    EXPECT_TRUE(j["by_object_kind"]["cylinder"].contains(key));
  }
}

TEST(Calibrate, ACriterionTheFitMayNotWeighStaysAtZero) {
  // Height decides success (as above) and the hand weights give it none:
  // with height left out of the free criteria, no weighting of any method,
  // final or per fold, gives it weight, and the held-out top-1 falls back;
  // free again, it takes the weight. The folds are the same either way.
  const ResultRows rows = parse(testing::height_decides(60, 6, 7));
  CriterionWeights hand;
  hand.height = 0.0;
  CalibrationOptions without = quick();
  without.fit.free[2] = false;
  const Calibration c = calibrate(rows, hand, without);
  const Calibration all = calibrate(rows, hand, quick());
  EXPECT_EQ(to_vector(c.calibrated)[2], 0.0);
  for (const CriterionWeights& w : c.fold_weights) EXPECT_EQ(to_vector(w)[2], 0.0);
  EXPECT_GT(share(all.calibrated, 2), 0.6);
  EXPECT_LT(c.all.top1_calibrated.value, all.all.top1_calibrated.value);
  EXPECT_EQ(c.fold_scenes, all.fold_scenes);
  const nlohmann::json j = calibration_to_json(c);
  EXPECT_EQ(j["free_criteria"].size(), static_cast<size_t>(kCriterionCount - 1));
  EXPECT_EQ(criterion_index("grasp_depth"), 10);
  EXPECT_EQ(criterion_index("no_such"), -1);
}

TEST(Calibrate, SameInputGivesIdenticalOutput) {
  const ResultRows rows = parse(testing::height_decides(30, 5, 3));
  const std::string a = calibration_to_json(calibrate(rows, CriterionWeights{}, quick())).dump();
  const std::string b = calibration_to_json(calibrate(rows, CriterionWeights{}, quick())).dump();
  EXPECT_EQ(a, b);
}

TEST(Calibrate, DoesNotInventSignalWhereThereIsNone) {
  // Success independent of the criteria: whichever method the inner
  // cross-validation picks, the held-out top-1 stays near random.
  std::vector<RowSpec> specs = testing::height_decides(40, 5, 9);
  std::mt19937_64 rng(4);
  for (RowSpec& r : specs) r.success = (rng() % 3) == 0;
  const Calibration c = calibrate(parse(specs), CriterionWeights{}, quick());
  EXPECT_NEAR(c.all.top1_calibrated.value, c.all.top1_random.value, 0.2);
}

TEST(FittedRanker, SuccessModelsLearnWhatDecidesSuccess) {
  // Only the highest grasp lifts: a success model increasing in height finds
  // it held out in most scenes (a pointwise model of a per-scene argmax: not
  // all), and predicts better than the base rate.
  const ResultRows rows = parse(testing::height_decides(60, 6, 7));
  const Calibration c = calibrate(rows, CriterionWeights{}, with_models());
  ASSERT_TRUE(c.ranker && c.ranker->model);
  const ModelFigures& logistic = c.ranker->models.at("logistic");
  EXPECT_GE(logistic.top1.value, 0.75);
  EXPECT_GT(logistic.gain.value, 0.3);
  const double base_rate_brier = (1.0 / 6.0) * (5.0 / 6.0);
  EXPECT_LT(logistic.brier, base_rate_brier);
  int binned = 0;
  for (const ReliabilityBin& b : logistic.reliability) binned += b.rows;
  EXPECT_EQ(binned, c.all.rows);
  EXPECT_EQ(c.ranker->fold_choice.size(), static_cast<std::size_t>(c.options.folds));
  EXPECT_GE(c.ranker->chosen.top1_calibrated.value, 0.75);
  const nlohmann::json j = calibration_to_json(c)["ranker"];
  EXPECT_EQ(j["models"]["forest"]["reliability"].size(), 10u);
  EXPECT_TRUE(j["top1_chosen"].contains("lo"));

  // Scored fixed on other scenes, the model keeps its choice; the hand weights do not.
  CalibrationOptions fixed = with_models();
  fixed.fixed_model = c.ranker->model;
  const Calibration other = calibrate(parse(testing::height_decides(60, 6, 8)), CriterionWeights{}, fixed);
  ASSERT_TRUE(other.fixed_model);
  EXPECT_GE(other.fixed_model->top1.value, 0.75);
  EXPECT_LT(other.all.top1_hand.value, 0.6);
  EXPECT_GT(other.fixed_model->gain.value, 0.3);
  EXPECT_GT(other.fixed_model->spearman_rho_within_scene.value, 0.5);
}

TEST(FittedRanker, DoesNotInventSignalWhereThereIsNone) {
  std::vector<RowSpec> specs = testing::height_decides(40, 5, 9);
  std::mt19937_64 rng(4);
  for (RowSpec& r : specs) r.success = (rng() % 3) == 0;
  const Calibration c = calibrate(parse(specs), CriterionWeights{}, with_models());
  ASSERT_TRUE(c.ranker);
  EXPECT_NEAR(c.ranker->chosen.top1_calibrated.value, c.all.top1_random.value, 0.2);
  for (const auto& [name, m] : c.ranker->models) EXPECT_NEAR(m.top1.value, c.all.top1_random.value, 0.2) << name;
}

TEST(Calibrate, NeedsTwoScenes) {
  const ResultRows rows = parse(testing::height_decides(1, 4, 3));
  EXPECT_THROW(calibrate(rows, CriterionWeights{}, quick()), InputError);
}

TEST(Evaluate, RandomIsTheExactExpectationOverChoosableCandidates) {
  std::vector<RowSpec> specs;
  // Scene a: 1 of 3 choosable lifts; an eliminated success and an unexecuted row do not count.
  specs.push_back({"a", "g", 0, "box", only(0, 0.1), true, true, 0.9, ""});
  specs.push_back({"a", "g", 1, "box", only(0, 0.2), true, false, 0.1, ""});
  specs.push_back({"a", "g", 2, "box", only(0, 0.3), true, false, 0.1, ""});
  specs.push_back({"a", "g", 3, "box", only(0, 0.9), true, true, 0.9, "collision"});
  specs.push_back({"a", "g", 4, "box", only(0, 0.8), false, false, 0.0, ""});
  // Scene b: 2 of 2.
  specs.push_back({"b", "g", 0, "box", only(0, 0.5), true, true, 0.8, ""});
  specs.push_back({"b", "g", 1, "box", only(0, 0.6), true, true, 0.7, ""});
  // Scene c: nothing choosable.
  specs.push_back({"c", "g", 0, "box", only(0, 0.5), false, false, 0.0, ""});
  const ResultRows rows = parse(specs);
  const Dataset d = make_dataset(rows.trials);
  ASSERT_EQ(d.scenes, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(d.scenes_without_choice, 1);
  EXPECT_EQ(d.groups[0].rows.size(), 3u);
  const std::vector<double> r = random_per_group(d.groups, rows.trials);
  EXPECT_DOUBLE_EQ(r[0], 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(r[1], 1.0);
  const std::vector<double> o = oracle_per_group(d.groups, rows.trials);
  EXPECT_EQ(o, (std::vector<double>{1.0, 1.0}));
  // Clearance-only weights choose candidate 2 in a (a failure; the eliminated 3 is never chosen), 1 in b.
  CriterionWeights w{};
  w = to_weights(only(0, 1.0));
  const std::vector<double> t = top1_per_group(d.groups, rows.trials, score_rows(rows.trials, w));
  EXPECT_EQ(t, (std::vector<double>{0.0, 1.0}));
}

TEST(Evaluate, TiesGoToTheLowestCandidateId) {
  std::vector<RowSpec> specs = {{"s", "g", 5, "box", only(2, 0.5), true, false, 0.0, ""},
                                {"s", "g", 3, "box", only(2, 0.5), true, true, 1.0, ""}};
  const ResultRows rows = parse(specs);
  const Dataset d = make_dataset(rows.trials);
  const std::vector<double> scores = score_rows(rows.trials, CriterionWeights{});
  EXPECT_EQ(rows.trials[static_cast<std::size_t>(choose(d.groups[0], scores))].candidate, 3);
}

TEST(Evaluate, ScoresAreThePlannersWeightedMean) {
  RowSpec r;
  r.criteria = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8};
  CriterionWeights w;
  w.friction_alignment = 2.0;
  const ResultRows rows = parse({r});
  const double expected = (0.1 + 0.2 + 0.3 + 0.4 + 0.5 + 0.6 + 2 * 0.7) / 8.0;
  EXPECT_NEAR(score_rows(rows.trials, w)[0], expected, 1e-15);
}

TEST(Evaluate, SpearmanHandCases) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3, 4}, {40, 30, 20, 10}), -1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 5, 7, 100}, {0.1, 0.2, 0.3, 0.31}), 1.0);  // monotone, not linear
  // Ties: ranks x = 1, 2.5, 2.5, 4; y = 1..4; rho = 4.5 / sqrt(4.5 * 5).
  EXPECT_NEAR(spearman({1, 2, 2, 3}, {1, 2, 3, 4}), 4.5 / std::sqrt(22.5), 1e-15);
  EXPECT_TRUE(std::isnan(spearman({1, 1, 1}, {1, 2, 3})));
  EXPECT_TRUE(std::isnan(spearman({1}, {1})));
}

TEST(Folds, EveryScenesInExactlyOneBalancedFoldDeterministically) {
  std::vector<std::string> scenes;
  for (int i = 0; i < 103; ++i) scenes.push_back("scene_" + std::to_string(i));
  const std::vector<int> f = assign_folds(scenes, 5, 1);
  ASSERT_EQ(f.size(), scenes.size());
  std::vector<int> count(5, 0);
  for (int k : f) {
    ASSERT_GE(k, 0);
    ASSERT_LT(k, 5);
    ++count[static_cast<std::size_t>(k)];
  }
  for (int c : count) EXPECT_TRUE(c == 20 || c == 21) << c;
  EXPECT_EQ(f, assign_folds(scenes, 5, 1));
  EXPECT_NE(f, assign_folds(scenes, 5, 2));
  // A scene's fold depends on the set of ids, not on their order.
  std::vector<std::string> reversed(scenes.rbegin(), scenes.rend());
  const std::vector<int> g = assign_folds(reversed, 5, 1);
  for (std::size_t i = 0; i < scenes.size(); ++i) EXPECT_EQ(f[i], g[scenes.size() - 1 - i]);
}

TEST(Folds, CalibrationHoldsOutWholeScenes) {
  // Every row of a scene (both grippers) is scored by one fold's weights:
  // fold sizes add up to the scene count.
  const ResultRows rows = parse(testing::height_decides(23, 4, 5));
  const Calibration c = calibrate(rows, CriterionWeights{}, quick());
  int total = 0;
  for (int n : c.fold_scenes) total += n;
  EXPECT_EQ(total, 23);
  EXPECT_EQ(c.fold_weights.size(), 5u);
}

TEST(Rows, DuplicateKeysAreDroppedAndScenesRead) {
  RowSpec r;
  const ResultRows rows =
      parse({r, r}, {{{"type", "scene"}, {"key", "s0/scene"}, {"scene", "s0"}, {"overlay", "scenes/s0/overlay.png"}}});
  EXPECT_EQ(rows.trials.size(), 1u);
  EXPECT_EQ(rows.duplicates, 1);
  ASSERT_EQ(rows.scenes.count("s0"), 1u);
  EXPECT_EQ(*rows.scenes.at("s0").overlay, fs::path("scenes/s0/overlay.png"));
}

TEST(Rows, BadLinesNameFileAndLine) {
  const fs::path dir = temp_dir();
  const fs::path file = dir / "results.jsonl";
  {
    std::ofstream out(file);
    out << testing::row_json(RowSpec{}).dump() << "\n\n{\"type\": \"trial\", oops\n";
  }
  try {
    read_results({file});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), 3);
  }
  nlohmann::json missing = testing::row_json(RowSpec{});
  missing["criteria"].erase("height");
  {
    std::ofstream out(file);
    out << missing.dump() << "\n";
  }
  try {
    read_results({file});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_EQ(e.key(), "criteria.height");
  }
  nlohmann::json wrong = testing::row_json(RowSpec{});
  wrong["lift"]["success"] = "yes";
  {
    std::ofstream out(file);
    out << wrong.dump() << "\n";
  }
  EXPECT_THROW(read_results({file}), InputError);
  EXPECT_THROW(read_results({dir / "absent.jsonl"}), InputError);
  fs::remove_all(dir);
}

TEST(Rows, ReasonsAreReadByNameAndUnknownOnesRejected) {
  RowSpec eliminated;
  eliminated.eliminated = "no_contact";
  RowSpec failed;
  failed.candidate = 1;
  const ResultRows rows = parse({eliminated, failed});
  ASSERT_EQ(rows.trials.size(), 2u);
  EXPECT_EQ(rows.trials[0].eliminated, Elimination::NoContact);
  ASSERT_TRUE(rows.trials[1].lift);
  EXPECT_EQ(rows.trials[1].lift->failure, LiftFailure::DroppedDuringLift);

  const fs::path dir = temp_dir();
  const fs::path file = dir / "results.jsonl";
  nlohmann::json unknown_elimination = testing::row_json(RowSpec{});
  unknown_elimination["eliminated"] = "too_far";
  nlohmann::json unknown_failure = testing::row_json(RowSpec{});
  unknown_failure["lift"]["failure"] = "slipped";
  const std::vector<std::pair<nlohmann::json, std::string>> cases = {{unknown_elimination, "eliminated"},
                                                                      {unknown_failure, "lift.failure"}};
  for (const auto& [row, key] : cases) {
    {
      std::ofstream out(file);
      out << row.dump() << "\n";
    }
    try {
      read_results({file});
      FAIL() << "no error for " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.line(), 1);
      EXPECT_EQ(e.key(), key);
    }
  }
  fs::remove_all(dir);
}

// As experiment --resume: a last line cut short by a kill is dropped with a
// warning naming file and line; the same text inside the file is an error.
TEST(Rows, TruncatedLastLineIsDroppedWithAWarning) {
  RowSpec second;
  second.candidate = 1;
  const std::string cut = testing::row_json(second).dump().substr(0, 40);
  std::stringstream in(testing::row_json(RowSpec{}).dump() + "\n" + cut);
  ResultRows rows;
  std::ostringstream warn;
  append_results(in, "dir/results.jsonl", rows, warn);
  EXPECT_EQ(rows.trials.size(), 1u);
  EXPECT_NE(warn.str().find("dir/results.jsonl:2: warning:"), std::string::npos) << warn.str();
  std::stringstream inside(testing::row_json(RowSpec{}).dump() + "\n" + cut + "\n");
  try {
    append_results(inside, "dir/results.jsonl", rows, warn);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

/// Rows of compare_runs' hand-counted case: candidate c of scene "s0" with
/// the given gripper, outcome and lift score.
RowSpec trial(int c, const std::string& gripper, bool success, double lift_score, bool executed = true) {
  RowSpec r;
  r.candidate = c;
  r.gripper = gripper;
  r.object_kind = gripper == "g" ? "box" : "cylinder";
  r.criteria = only(0, 0.1 * c);
  r.success = success;
  r.lift_score = lift_score;
  r.executed = executed;
  return r;
}

// Four trials compared (two agree), two executed in A only (one of them not
// executed in B), one in B only, one planned differently.
TEST(CompareRuns, CountsAgreementByClassAndOutcome) {
  RowSpec moved_a = trial(8, "g", true, 0.9), moved_b = trial(8, "g", true, 0.9);
  RowSpec chosen_a = trial(2, "g", true, 0.8), chosen_b = trial(2, "g", false, 0.0);
  chosen_a.rank = chosen_b.rank = 1;
  moved_b.criteria = only(0, 0.5);
  const ResultRows a = parse({trial(1, "g", true, 0.9), chosen_a, trial(3, "g", false, 0.0),
                              trial(4, "h", false, 0.0), trial(5, "g", true, 0.7), trial(6, "h", true, 0.6),
                              moved_a});
  const ResultRows b = parse({trial(1, "g", true, 0.7), chosen_b, trial(3, "g", false, 0.0),
                              trial(4, "h", true, 0.5), trial(6, "h", false, 0.0, false), trial(7, "h", true, 0.4),
                              moved_b});
  const Agreement ag = compare_runs(a, b);
  EXPECT_EQ(ag.all.trials, 4);
  EXPECT_EQ(ag.all.same_success, 2);
  EXPECT_EQ(ag.all.lifted_a, 2);
  EXPECT_EQ(ag.all.lifted_b, 2);
  EXPECT_EQ(ag.only_a, 2);
  EXPECT_EQ(ag.only_b, 1);
  EXPECT_EQ(ag.mismatched, 1);
  EXPECT_DOUBLE_EQ(ag.same_success.value, 0.5);
  // Wilson 95 % of 2 in 4: (0.5 +- 1.96 sqrt(0.0625 + z^2/64)) / (1 + z^2/4).
  EXPECT_NEAR(ag.same_success.lo, 0.15003, 1e-4);
  EXPECT_NEAR(ag.same_success.hi, 0.84997, 1e-4);
  EXPECT_NEAR(ag.mean_abs_score_difference, (0.2 + 0.8 + 0.0 + 0.5) / 4, 1e-12);
  EXPECT_EQ(ag.outcomes.at("success").at("success"), 1);
  EXPECT_EQ(ag.outcomes.at("success").at("dropped during lift"), 1);
  EXPECT_EQ(ag.outcomes.at("dropped during lift").at("dropped during lift"), 1);
  EXPECT_EQ(ag.outcomes.at("dropped during lift").at("success"), 1);
  EXPECT_EQ(ag.by_gripper.at("g").trials, 3);
  EXPECT_EQ(ag.by_gripper.at("g").same_success, 2);
  EXPECT_EQ(ag.by_gripper.at("h").same_success, 0);
  EXPECT_EQ(ag.by_object_kind.at("cylinder").lifted_b, 1);
  EXPECT_EQ(ag.chosen.trials, 1);
  EXPECT_EQ(ag.chosen.same_success, 0);
  EXPECT_EQ(ag.chosen.lifted_a, 1);
  EXPECT_EQ(ag.chosen.lifted_b, 0);
  const nlohmann::json j = agreement_to_json(ag);
  EXPECT_EQ(j["lifted_only_in_a"].get<int>(), 1);
  EXPECT_EQ(j["lifted_only_in_b"].get<int>(), 1);
  EXPECT_EQ(j["outcomes"]["dropped during lift"]["success"].get<int>(), 1);
}

TEST(CompareRuns, RunsWithoutACommonTrialThrow) {
  EXPECT_THROW(compare_runs(parse({trial(1, "g", true, 0.9)}), parse({trial(2, "g", true, 0.9)})), InputError);
  EXPECT_THROW(compare_runs(parse({trial(1, "g", true, 0.9)}), parse({trial(1, "g", true, 0.9, false)})),
               InputError);
}

/// A row of scene `scene`, candidate `c` with clearance 0.1 c, judged by a
/// verdict of `successes` in `trials` whose single trial failed (or, with
/// trials = 0, by a single trial that lifted).
RowSpec judged(const std::string& scene, int c, int trials, int successes) {
  RowSpec r;
  r.scene = scene;
  r.candidate = c;
  r.criteria = only(0, 0.1 * c);
  r.success = trials == 0;
  r.lift_score = 0.3;
  r.verdict_trials = trials;
  r.verdict_successes = successes;
  return r;
}

// Scene a: p_success 1/4, 3/4, 2/4 at clearance 0.1, 0.2, 0.3. Scene b: a
// single trial that lifted at 0.1, p_success 4/4 at 0.4, 2/8 at 0.6.
// Clearance-only weights choose a/2 (0.5) and b/6 (0.25): top-1 (0.5 + 0.25)
// / 2 = 0.375. Oracle (0.75 + 1) / 2 = 0.875; random ((0.25 + 0.75 + 0.5) / 3
// + (1 + 1 + 0.25) / 3) / 2 = (0.5 + 0.75) / 2 = 0.625.
std::vector<RowSpec> two_judged_scenes() {
  return {judged("a", 1, 4, 1), judged("a", 2, 4, 3), judged("a", 3, 4, 2),
          judged("b", 1, 0, 0), judged("b", 4, 4, 4), judged("b", 6, 8, 2)};
}

TEST(Verdicts, TopOneOracleAndRandomAreMeansOfPSuccess) {
  const ResultRows rows = parse(two_judged_scenes());
  ASSERT_TRUE(rows.trials[0].verdict);
  EXPECT_DOUBLE_EQ(expected_success(rows.trials[0]), 0.25);
  EXPECT_DOUBLE_EQ(lift_measure(rows.trials[0]), 0.25);
  EXPECT_FALSE(rows.trials[3].verdict);  // b/1: the single trial's 1 and lift score
  EXPECT_DOUBLE_EQ(expected_success(rows.trials[3]), 1.0);
  EXPECT_DOUBLE_EQ(lift_measure(rows.trials[3]), 0.3);
  const Dataset d = make_dataset(rows.trials);
  const CriterionWeights clearance = to_weights(only(0, 1.0));
  EXPECT_EQ(top1_per_group(d.groups, rows.trials, score_rows(rows.trials, clearance)), (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(oracle_per_group(d.groups, rows.trials), (std::vector<double>{0.75, 1.0}));
  const std::vector<double> random = random_per_group(d.groups, rows.trials);
  EXPECT_DOUBLE_EQ(random[0], 0.5);
  EXPECT_DOUBLE_EQ(random[1], 0.75);

  const Calibration c = calibrate(rows, clearance, quick());
  EXPECT_DOUBLE_EQ(c.all.top1_hand.value, 0.375);
  EXPECT_DOUBLE_EQ(c.all.top1_oracle.value, 0.875);
  EXPECT_DOUBLE_EQ(c.all.top1_random.value, 0.625);
  // Bootstrap over the two scenes: each figure's interval spans its per-scene values.
  EXPECT_DOUBLE_EQ(c.all.top1_hand.lo, 0.25);
  EXPECT_DOUBLE_EQ(c.all.top1_hand.hi, 0.5);
  EXPECT_DOUBLE_EQ(c.all.top1_oracle.lo, 0.75);
  EXPECT_DOUBLE_EQ(c.all.top1_oracle.hi, 1.0);
  EXPECT_EQ(c.verdict_rows, 5);
  EXPECT_EQ(c.executed_rows, 6);
  const nlohmann::json j = calibration_to_json(c);
  EXPECT_EQ(j["target"], "mixed");
  EXPECT_EQ(j["verdict_rows"], 5);
  // Pooled rho of clearance against p_success (b/1: its lift score 0.3):
  // ranks x = 1.5 (a/1, b/1 tie at 0.1), 3, 4, 1.5, 5, 6 against y = 0.25, 0.75,
  // 0.5, 0.3, 1, 0.25, computed by spearman() on the same values.
  EXPECT_DOUBLE_EQ(c.all.spearman_rho.value,
                   spearman({0.1, 0.2, 0.3, 0.1, 0.4, 0.6}, {0.25, 0.75, 0.5, 0.3, 1.0, 0.25}));
}

TEST(Verdicts, CalibrationSaysWhichTargetItUsed) {
  std::vector<RowSpec> specs = two_judged_scenes();
  specs[3].verdict_trials = 2;  // b/1 judged too: 0 of 2
  EXPECT_EQ(calibration_to_json(calibrate(parse(specs), CriterionWeights{}, quick()))["target"], "p_success");
  for (RowSpec& r : specs) r.verdict_trials = 0;
  const nlohmann::json single = calibration_to_json(calibrate(parse(specs), CriterionWeights{}, quick()));
  EXPECT_EQ(single["target"], "single trial");
  EXPECT_EQ(single["verdict_rows"], 0);
}

// A results file of the earlier schema has no "verdict" key at all: read as single trials.
TEST(Verdicts, RowsWithoutTheVerdictKeyAreSingleTrials) {
  nlohmann::json row = testing::row_json(judged("a", 1, 0, 0));
  row.erase("verdict");
  std::stringstream in(row.dump() + "\n");
  ResultRows rows;
  append_results(in, "old/results.jsonl", rows);
  ASSERT_EQ(rows.trials.size(), 1u);
  EXPECT_FALSE(rows.trials[0].verdict);
  EXPECT_DOUBLE_EQ(expected_success(rows.trials[0]), 1.0);
}

TEST(Verdicts, BadVerdictFieldsNameFileLineAndField) {
  const fs::path dir = temp_dir();
  const fs::path file = dir / "results.jsonl";
  nlohmann::json bad = testing::row_json(judged("a", 2, 4, 3));
  bad["verdict"]["p_success"] = 1.25;
  {
    std::ofstream out(file);
    out << testing::row_json(judged("a", 1, 4, 1)).dump() << "\n" << bad.dump() << "\n";
  }
  const auto error = [&]() -> std::optional<InputError> {
    try {
      read_results({file});
    } catch (const InputError& e) {
      return e;
    }
    return std::nullopt;
  }();
  ASSERT_TRUE(error) << "no error";
  EXPECT_EQ(error->file(), file);
  EXPECT_EQ(error->line(), 2);
  EXPECT_EQ(error->key(), "verdict.p_success");
  fs::remove_all(dir);
}

// Each of 12 scenes: candidate 0 high on height, p_success 3/4, whose single
// trial failed; candidate 1 high on clearance, p_success 1/4, whose single
// trial lifted. Fitted to p_success the weights rank candidate 0 first; fitted
// to the single trials (the same rows without verdicts), candidate 1.
std::vector<RowSpec> verdicts_against_single_trials() {
  std::vector<RowSpec> specs;
  for (int s = 0; s < 12; ++s) {
    RowSpec tall, wide;
    tall.scene = wide.scene = "scene_" + std::to_string(s);
    tall.candidate = 0;
    wide.candidate = 1;
    tall.criteria.fill(0.5);
    wide.criteria.fill(0.5);
    tall.criteria[2] = 0.9;  // height
    tall.criteria[0] = 0.1;  // clearance
    wide.criteria[2] = 0.1;
    wide.criteria[0] = 0.9;
    tall.success = false;
    wide.success = true;
    tall.verdict_trials = wide.verdict_trials = 8;
    tall.verdict_successes = 6;
    wide.verdict_successes = 2;
    specs.push_back(tall);
    specs.push_back(wide);
  }
  return specs;
}

TEST(Verdicts, FitOnFractionalTargetsRanksTheHigherPSuccessFirst) {
  std::vector<RowSpec> specs = verdicts_against_single_trials();
  const ResultRows rows = parse(specs);
  const Dataset d = make_dataset(rows.trials);
  const CriterionWeights hand = to_weights(only(0, 1.0));  // clearance: chooses p_success 1/4 everywhere
  const FitResult f = fit(rows.trials, d.groups, hand, FitOptions{});
  EXPECT_NE(f.method, FitMethod::Hand);
  EXPECT_GT(share(f.weights, 2), share(f.weights, 0));
  EXPECT_EQ(top1_per_group(d.groups, rows.trials, score_rows(rows.trials, f.weights)),
            std::vector<double>(12, 0.75));
  EXPECT_DOUBLE_EQ(f.inner_top1[0], 0.25);  // the hand weights, held out
  EXPECT_DOUBLE_EQ(f.inner_top1[static_cast<std::size_t>(f.method)], 0.75);

  for (RowSpec& r : specs) r.verdict_trials = 0;
  const ResultRows single = parse(specs);
  const CriterionWeights height = to_weights(only(2, 1.0));
  const FitResult g = fit(single.trials, make_dataset(single.trials).groups, height, FitOptions{});
  EXPECT_GT(share(g.weights, 0), share(g.weights, 2));
}

// The fit's objectives with expected successes that are not 0 or 1.
TEST(FitObjective, SmoothedTopOneAndLogLikelihoodByHand) {
  fitting::ChoiceProblem p;
  p.x = {only(0, 0.5), only(0, 0.5 - 0.02 * std::log(3.0))};
  p.success = {0.2, 0.6};
  // Clearance-only weights score 0.5 and 0.5 - T ln 3: softmax weights 1 and
  // 1/3 at T = 0.02; smoothed top-1 (0.2 + 0.6 / 3) / (4 / 3) = 0.3.
  std::vector<double> scratch;
  const fitting::Top1 t = fitting::top1(p, to_weights(only(0, 1.0)), 0.02, scratch);
  EXPECT_DOUBLE_EQ(t.exact, 0.2);
  EXPECT_NEAR(t.smooth, 0.3, 1e-12);
  // v = ln 3 on clearance with x = 1 and 0: p = 3/4, 1/4; log(0.75 0.2 + 0.25 0.6) = log 0.3.
  fitting::ChoiceProblem q;
  q.x = {only(0, 1.0), only(0, 0.0)};
  q.success = {0.2, 0.6};
  EXPECT_NEAR(fitting::listwise_log_likelihood(q, only(0, std::log(3.0))), std::log(0.3), 1e-12);
}

TEST(FitObjective, GradientMatchesFiniteDifferencesForFractionalTargets) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  fitting::ChoiceProblem p;
  p.success = {0.25, 0.8, 0.0, 0.5};
  p.x.resize(p.success.size());
  for (CriterionVector& x : p.x) {
    for (double& v : x) v = u(rng);
  }
  CriterionVector v{};
  for (double& w : v) w = 2.0 * u(rng);
  CriterionVector grad{};
  std::vector<double> scratch;
  fitting::add_listwise_gradient(p, v, grad, scratch);
  const double h = 1e-6;
  for (std::size_t k = 0; k < v.size(); ++k) {
    CriterionVector plus = v, minus = v;
    plus[k] += h;
    minus[k] -= h;
    const double numeric =
        (fitting::listwise_log_likelihood(p, plus) - fitting::listwise_log_likelihood(p, minus)) / (2 * h);
    // Central differences: error O(h^2) plus rounding ~1e-16 / h.
    EXPECT_NEAR(grad[k], numeric, 1e-7) << "criterion " << k;
  }
}

/// Compare's hand-counted case with verdicts: candidate c of scene "s0",
/// single trial `success`, and a verdict of `successes` in `trials` (none when 0).
RowSpec judged_trial(int c, bool success, int trials, int successes) {
  RowSpec r = trial(c, "g", success, success ? 0.8 : 0.0);
  r.verdict_trials = trials;
  r.verdict_successes = successes;
  return r;
}

// p_success A / B: c1 0.75 / 0.5 (both lift), c2 0.25 / 0.75 (differ; rank 1),
// c3 0 / 0.25 (both fail), c4 1 / none (single trial only), c5 0.5 / 0.375
// (differ). Robustly: 2 of 4 agree, mean |A - B| (0.25 + 0.5 + 0.25 + 0.125) / 4.
TEST(CompareRuns, RobustVerdictsAgreeOnTheSameSideOfTheThreshold) {
  RowSpec chosen_a = judged_trial(2, false, 4, 1), chosen_b = judged_trial(2, true, 4, 3);
  chosen_a.rank = chosen_b.rank = 1;
  const ResultRows a = parse({judged_trial(1, true, 4, 3), chosen_a, judged_trial(3, false, 4, 0),
                              judged_trial(4, true, 4, 4), judged_trial(5, true, 8, 4)});
  const ResultRows b = parse({judged_trial(1, true, 4, 2), chosen_b, judged_trial(3, false, 4, 1),
                              judged_trial(4, true, 0, 0), judged_trial(5, false, 8, 3)});
  const Agreement ag = compare_runs(a, b);
  EXPECT_EQ(ag.all.trials, 5);
  EXPECT_EQ(ag.all.same_success, 3);  // the single trials: c1, c3, c4
  EXPECT_EQ(ag.all.verdicts, 4);
  EXPECT_EQ(ag.all.same_verdict, 2);
  EXPECT_EQ(ag.all.verdict_lifted_a, 2);  // c1, c5 (0.5 lifts)
  EXPECT_EQ(ag.all.verdict_lifted_b, 2);  // c1, c2
  EXPECT_EQ(ag.same_verdict.n, 4);
  EXPECT_DOUBLE_EQ(ag.same_verdict.value, 0.5);
  EXPECT_NEAR(ag.same_verdict.lo, 0.15003, 1e-4);  // Wilson 95 % of 2 in 4, as above
  EXPECT_NEAR(ag.same_verdict.hi, 0.84997, 1e-4);
  EXPECT_DOUBLE_EQ(ag.mean_abs_p_success_difference, 1.125 / 4);
  EXPECT_EQ(ag.chosen.verdicts, 1);
  EXPECT_EQ(ag.chosen.same_verdict, 0);
  const nlohmann::json j = agreement_to_json(ag);
  EXPECT_EQ(j["same_verdict"], 2);
  EXPECT_DOUBLE_EQ(j["same_verdict_share"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["mean_abs_p_success_difference"].get<double>(), 0.28125);
  EXPECT_NEAR(j["same_verdict_interval"]["lo"].get<double>(), 0.15003, 1e-4);
  EXPECT_EQ(j["chosen"]["same_verdict"], 0);
  EXPECT_EQ(j["verdict_threshold"], 0.5);
}

TEST(CompareRuns, WithoutVerdictsTheRobustFiguresAreNull) {
  const Agreement ag = compare_runs(parse({trial(1, "g", true, 0.9)}), parse({trial(1, "g", false, 0.0)}));
  EXPECT_EQ(ag.all.verdicts, 0);
  EXPECT_TRUE(std::isnan(ag.same_verdict.value));
  const nlohmann::json j = agreement_to_json(ag);
  EXPECT_TRUE(j["same_verdict_share"].is_null());
  EXPECT_TRUE(j["same_verdict_interval"]["lo"].is_null());
  EXPECT_TRUE(j["mean_abs_p_success_difference"].is_null());
}

}  // namespace
}  // namespace graspcell
