// `graspcell calibrate` end to end: files written, bytes repeatable, bad input.
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../cli/cli_harness.hpp"
#include "parsing/load.hpp"
#include "rank/success_model.hpp"
#include "rows.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using testing::slurp;

class CalibrateCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("calibrate_cli");
    const std::vector<testing::RowSpec> rows = testing::height_decides(40, 5, 11);
    // Two shards with an overlap: rows merge by key.
    const std::vector<testing::RowSpec> first(rows.begin(), rows.begin() + 120), second(rows.begin() + 100, rows.end());
    testing::write_rows(dir_ / "a.jsonl", first);
    testing::write_rows(dir_ / "b.jsonl", second);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string shards() const { return (dir_ / "a.jsonl").string() + " " + (dir_ / "b.jsonl").string(); }
  fs::path dir_;
};

TEST_F(CalibrateCli, WritesLoadableWeightsAndCalibrationRepeatably) {
  const testing::Result r = testing::run_graspcell(
      "calibrate " + shards() + " --out " + (dir_ / "out/weights.yaml").string() + " --bootstrap 200", dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const CriteriaWeights w = load_weights(dir_ / "out/weights.yaml");
  EXPECT_GT(w.weights.height, 0.5);
  const nlohmann::json c = nlohmann::json::parse(slurp(dir_ / "out/calibration.json"));
  EXPECT_EQ(c["scenes"].get<int>(), 40);
  EXPECT_EQ(c["duplicate_rows"].get<int>(), 20);
  EXPECT_EQ(c["weights_calibrated"]["height"].get<double>(), w.weights.height);
  EXPECT_GE(c["top1_calibrated"]["value"].get<double>(), 0.9);
  const std::string yaml = slurp(dir_ / "out/weights.yaml"), json = slurp(dir_ / "out/calibration.json");
  const testing::Result again = testing::run_graspcell(
      "calibrate " + shards() + " --out " + (dir_ / "out/weights.yaml").string() + " --bootstrap 200", dir_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(dir_ / "out/weights.yaml"), yaml);
  EXPECT_EQ(slurp(dir_ / "out/calibration.json"), json);
}

TEST_F(CalibrateCli, BadLineExitsTwoNamingFileAndLineAndWritesNothing) {
  {
    std::ofstream out(dir_ / "b.jsonl", std::ios::app);
    out << "{\"type\": \"trial\", \"key\": \n";
  }
  const std::string text = slurp(dir_ / "b.jsonl");
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  const testing::Result r =
      testing::run_graspcell("calibrate " + shards() + " --out " + (dir_ / "out/weights.yaml").string(), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find((dir_ / "b.jsonl").string() + ":" + std::to_string(lines) + ":"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// What kill -9 leaves: the last line cut short. Dropped with a warning, as by experiment --resume.
TEST_F(CalibrateCli, TruncatedLastLineIsDroppedWithAWarning) {
  const std::string text = slurp(dir_ / "a.jsonl");
  const int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  {
    std::ofstream out(dir_ / "a.jsonl", std::ios::app);
    out << "{\"type\": \"trial\", \"key\": \"s9/g/";
  }
  const testing::Result r = testing::run_graspcell(
      "calibrate " + shards() + " --out " + (dir_ / "out/weights.yaml").string() + " --bootstrap 50", dir_);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find((dir_ / "a.jsonl").string() + ":" + std::to_string(lines + 1) + ": warning:"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out/weights.yaml"));
}

// --ranker-out writes a success model that --ranker scores fixed on rows,
// and that `graspcell run --ranker` reads; a file that is not one exits 2.
TEST_F(CalibrateCli, RankerOutWritesAModelThatRankerScores) {
  const fs::path model = dir_ / "out/ranker.yaml";
  const testing::Result r = testing::run_graspcell("calibrate " + shards() + " --out " + (dir_ / "out/weights.yaml").string() +
                                                       " --bootstrap 50 --ranker-out " + model.string(),
                                                   dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("top-1 fitted ranker"), std::string::npos) << r.out;
  const SuccessModel loaded = SuccessModel::load(model);
  const nlohmann::json c = nlohmann::json::parse(slurp(dir_ / "out/calibration.json"));
  EXPECT_EQ(c["ranker"]["model"].get<std::string>(), success_model_name(loaded.kind()));
  const double brier = c["ranker"]["models"]["logistic"]["brier"].get<double>();
  EXPECT_GE(brier, 0.0);
  EXPECT_LT(brier, 0.2 * 0.8);  // better than the base rate of one lift in five

  const testing::Result fixed = testing::run_graspcell(
      "calibrate " + (dir_ / "a.jsonl").string() + " --out " + (dir_ / "fixed/weights.yaml").string() +
          " --bootstrap 50 --ranker " + model.string(),
      dir_);
  ASSERT_EQ(fixed.status, 0) << fixed.err;
  const nlohmann::json f = nlohmann::json::parse(slurp(dir_ / "fixed/calibration.json"));
  EXPECT_EQ(f["fixed_model"]["kind"].get<std::string>(), success_model_name(loaded.kind()));
  EXPECT_GT(f["fixed_model"]["top1"]["value"].get<double>(), f["top1_hand"]["value"].get<double>());

  const testing::Result bad = testing::run_graspcell(
      "calibrate " + shards() + " --out " + (dir_ / "bad/weights.yaml").string() + " --ranker " +
          (dir_ / "a.jsonl").string(),
      dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find((dir_ / "a.jsonl").string()), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  const testing::Result run_bad = testing::run_graspcell(
      "plan " + (fs::path(GRASPCELL_SOURCE_DIR) / "scenes/demo.yaml").string() + " --out " + (dir_ / "plan").string() +
          " --ranker " + (dir_ / "none.yaml").string(),
      dir_);
  EXPECT_EQ(run_bad.status, 2);
  EXPECT_NE(run_bad.err.find("none.yaml"), std::string::npos) << run_bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "plan"));
}

TEST_F(CalibrateCli, MissingFileExitsTwo) {
  const testing::Result r = testing::run_graspcell(
      "calibrate " + (dir_ / "none.jsonl").string() + " --out " + (dir_ / "w.yaml").string(), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("none.jsonl"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "w.yaml"));
}

// `graspcell compare`: a run as a file or as its directory, the JSON beside
// the summary; a bad line exits 2 naming file and line, and writes nothing.
TEST_F(CalibrateCli, CompareCountsTheTrialsBothRunsExecuted) {
  std::vector<testing::RowSpec> rows = testing::height_decides(10, 4, 5);
  testing::write_rows(dir_ / "a.jsonl", rows);
  for (std::size_t i = 0; i < rows.size(); i += 4) rows[i].success = !rows[i].success;
  fs::create_directories(dir_ / "run_b");
  testing::write_rows(dir_ / "run_b/results.jsonl", rows);
  const testing::Result r = testing::run_graspcell(
      "compare " + (dir_ / "a.jsonl").string() + " " + (dir_ / "run_b").string() + " --out " +
          (dir_ / "out/agreement.json").string(),
      dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(dir_ / "out/agreement.json"));
  EXPECT_EQ(j["trials"].get<int>(), 40);
  EXPECT_EQ(j["same_success"].get<int>(), 30);
  EXPECT_EQ(j["b"].get<std::string>(), (dir_ / "run_b/results.jsonl").string());
  EXPECT_NE(r.out.find("40 trials in both runs: same success 75.0 %"), std::string::npos) << r.out;
  std::ofstream(dir_ / "empty.jsonl").close();
  const testing::Result none =
      testing::run_graspcell("compare " + (dir_ / "a.jsonl").string() + " " + (dir_ / "empty.jsonl").string(), dir_);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.err.find("no executed trial in common"), std::string::npos) << none.err;

  {
    std::ofstream out(dir_ / "a.jsonl", std::ios::app);
    out << "{\"type\": \"trial\", \"key\": \n";
  }
  fs::remove_all(dir_ / "out");
  const testing::Result bad = testing::run_graspcell(
      "compare " + (dir_ / "a.jsonl").string() + " " + (dir_ / "run_b").string() + " --out " +
          (dir_ / "out/agreement.json").string(),
      dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find((dir_ / "a.jsonl").string() + ":41:"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

// With verdicts, calibrate says its target is p_success, and compare prints
// the robust verdicts' agreement above the single trials'.
TEST_F(CalibrateCli, VerdictRowsAreCalibratedAndComparedByPSuccess) {
  std::vector<testing::RowSpec> rows = testing::height_decides(10, 4, 5);
  for (testing::RowSpec& r : rows) {
    r.verdict_trials = 4;
    r.verdict_successes = r.success ? 3 : 1;
  }
  testing::write_rows(dir_ / "a.jsonl", rows);
  const testing::Result cal = testing::run_graspcell(
      "calibrate " + (dir_ / "a.jsonl").string() + " --out " + (dir_ / "out/weights.yaml").string() +
          " --bootstrap 50",
      dir_);
  ASSERT_EQ(cal.status, 0) << cal.err;
  EXPECT_NE(cal.out.find("target p_success (40 of 40 executed rows with a robust verdict)"), std::string::npos)
      << cal.out;
  const nlohmann::json c = nlohmann::json::parse(slurp(dir_ / "out/calibration.json"));
  EXPECT_EQ(c["target"], "p_success");
  EXPECT_DOUBLE_EQ(c["top1_oracle"]["value"].get<double>(), 0.75);

  // In B the first candidate of every scene moves to 2 of 4 (still lifts) or
  // from 1 to 3 of 4 (now lifts): 10 scenes' first rows, of which those that
  // failed in A change sides.
  int changed = 0;
  for (std::size_t i = 0; i < rows.size(); i += 4) {
    changed += rows[i].success ? 0 : 1;
    rows[i].verdict_successes = rows[i].success ? 2 : 3;
  }
  testing::write_rows(dir_ / "b.jsonl", rows);
  const testing::Result r = testing::run_graspcell(
      "compare " + (dir_ / "a.jsonl").string() + " " + (dir_ / "b.jsonl").string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  char share[32];
  std::snprintf(share, sizeof share, "%.1f %%", 100.0 * (40 - changed) / 40);
  EXPECT_NE(r.out.find("40 candidates with a verdict in both runs: same robust verdict (p_success >= 0.50) " +
                       std::string(share)),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("40 trials in both runs: same success 100.0 %"), std::string::npos) << r.out;
  EXPECT_GT(changed, 0);
}

}  // namespace
}  // namespace graspcell
