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

}  // namespace
}  // namespace graspcell
