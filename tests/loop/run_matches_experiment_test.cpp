// `graspcell run` on a scene and an experiment row of the same scene run the
// same loop: the same plan and the same trial outcome (the real executable).
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "../cli/cli_harness.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = GRASPCELL_SOURCE_DIR;

json read(const fs::path& file) {
  std::ifstream in(file);
  return json::parse(in);
}

TEST(OneLoop, RunAndAnExperimentRowGiveTheSamePlanAndTrial) {
  const fs::path dir = testing::make_temp_dir("one_loop");
  const fs::path scene = kSource / "scenes/demo.yaml";
  const testing::Result run = testing::run_graspcell("run " + scene.string() + " --out " + (dir / "run").string(), dir);
  ASSERT_EQ(run.status, 0) << run.err;

  const fs::path experiment = dir / "one.yaml";
  std::ofstream(experiment) << "name: one\nseed: 5\nscenes: [" << scene.string()
                            << "]\nexecute: {top: 1, sample: 0}\n";
  const testing::Result exp = testing::run_graspcell(
      "experiment " + experiment.string() + " --out " + (dir / "exp").string() + " --no-timing", dir);
  ASSERT_EQ(exp.status, 0) << exp.err;

  const json grasps = read(dir / "run/grasps.json");
  const json trial = read(dir / "run/trial.json");
  std::ifstream rows(dir / "exp/results.jsonl");
  json scene_row, trial_row;
  for (std::string line; std::getline(rows, line);) {
    const json row = json::parse(line);
    (row["type"] == "scene" ? scene_row : trial_row) = row;
  }
  ASSERT_FALSE(trial_row.is_null()) << "one executed candidate";
  // The plan: the same best, with the same score and grasp.
  ASSERT_FALSE(grasps["best"].is_null());
  EXPECT_EQ(scene_row["best"], grasps["best"]);
  EXPECT_EQ(trial_row["candidate"], grasps["best"]);
  EXPECT_EQ(trial_row["rank"], 1);
  const int best = grasps["best"].get<int>();
  json best_candidate;
  for (const json& c : grasps["candidates"])
    if (c["id"] == best) best_candidate = c;
  ASSERT_FALSE(best_candidate.is_null());
  EXPECT_EQ(trial_row["score"], best_candidate["score"]);
  EXPECT_EQ(trial_row["opening"], best_candidate["opening"]);
  // The trial: every outcome field equal (wall time aside).
  json lift = trial_row["lift"], single = trial;
  single.erase("wall_ms");
  single.erase("grasp");
  single.erase("verdict");
  lift.erase("wall_ms");
  EXPECT_EQ(lift, single);
  // The robust verdict: the same perturbed trials both ways.
  json row_verdict = trial_row["verdict"], run_verdict = trial["verdict"];
  ASSERT_TRUE(row_verdict.is_object());
  row_verdict.erase("wall_ms");
  run_verdict.erase("wall_ms");
  EXPECT_EQ(row_verdict, run_verdict);
  EXPECT_GE(row_verdict["trials"].get<int>(), 4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspcell
