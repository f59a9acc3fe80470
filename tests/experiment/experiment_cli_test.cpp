// `graspcell experiment` and `graspcell merge` end to end, through the real
// executable, on scenes/experiments/smoke.yaml (3 scenes, 4 trials each):
// the rows do not depend on --jobs, survive kill -9 and Ctrl-C with --resume,
// and shards merge into the full run.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "experiment/experiment.hpp"
#include "parsing/load.hpp"
#include "scenegen/generate.hpp"

namespace graspcell::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSmoke = std::string(GRASPCELL_SOURCE_DIR) + "/scenes/experiments/smoke.yaml";

class ExperimentCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("graspcell_experiment_cli_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    // The reference: one uninterrupted run with one job.
    const Result r = run_graspcell("experiment " + kSmoke + " --out " + (root_ / "ref").string() + " --no-timing",
                                   root_);
    ASSERT_EQ(r.status, 0) << r.err;
    reference_ = slurp(root_ / "ref/results.jsonl");
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  static fs::path root_;
  static std::string reference_;
};
fs::path ExperimentCli::root_;
std::string ExperimentCli::reference_;

/// The rows of a results.jsonl, parsed.
std::vector<json> rows_of(const std::string& text) {
  std::vector<json> rows;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    rows.push_back(json::parse(text.substr(pos, end - pos)));
    pos = end + 1;
  }
  return rows;
}

/// Scene rows in `file` so far (0 if it does not exist yet).
int scene_rows(const fs::path& file) {
  const std::string text = slurp(file);
  int n = 0;
  for (std::size_t p = text.find("\"type\":\"scene\""); p != std::string::npos; p = text.find("\"type\":\"scene\"", p + 1))
    ++n;
  return n;
}

/// How a run that was sent a signal ended.
struct Signalled {
  bool started = false;  ///< a scene had finished by then (false: the run had ended first, or 5 min passed)
  int status = -1;       ///< exit status, -1 if a signal ended it
};

/// Runs the smoke experiment into `out` with one job (stdout and stderr to
/// `dir`/spawn_stdout.txt and spawn_stderr.txt) and sends it `signal` as soon
/// as its first scene is finished.
Signalled signal_after_first_scene(int signal, const fs::path& out, const fs::path& dir) {
  Child child = spawn_graspcell({"experiment", kSmoke, "--out", out.string(), "--no-timing", "--jobs", "1"},
                                dir / "spawn_stdout.txt", dir / "spawn_stderr.txt");
  Signalled s;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    s.started = scene_rows(out / "results.jsonl") >= 1;
    if (s.started || !child.running()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  child.kill(signal);
  s.status = child.wait();
  return s;
}

TEST_F(ExperimentCli, ReferenceRunHasTheDocumentedRows) {
  const std::vector<json> rows = rows_of(reference_);
  std::set<std::string> keys, scenes;
  int trials = 0;
  for (const json& r : rows) {
    EXPECT_TRUE(keys.insert(r["key"].get<std::string>()).second) << "duplicate key " << r["key"];
    scenes.insert(r["scene"].get<std::string>());
    EXPECT_FALSE(r.contains("timing_ms"));
    if (r["type"] == "scene") {
      EXPECT_EQ(r["key"], r["scene"].get<std::string>() + "/scene");
      EXPECT_TRUE(r["error"].is_null()) << r.dump();
      EXPECT_FALSE(r.contains("sensing"));
      continue;
    }
    ++trials;
    ASSERT_EQ(r["type"], "trial");
    EXPECT_EQ(r["key"], r["scene"].get<std::string>() + "/" + r["gripper"].get<std::string>() + "/" +
                            std::to_string(r["candidate"].get<int>()));
    for (const char* k : {"seed", "scene_file", "pile", "objects", "object", "object_kind", "bagged", "candidate_kind",
                          "selection", "eliminated", "score", "rank"})
      EXPECT_TRUE(r.contains(k)) << k;
    for (const char* k : {"collision", "clearance", "centroid_distance", "height", "angle_stddev",
                          "clearance_deviation", "surface_contact", "friction_alignment", "gravity_torque",
                          "wrench_quality", "contact_area", "grasp_depth"})
      EXPECT_TRUE(r["criteria_raw"].contains(k)) << k;
    // Epsilon is unweighed by default, yet an executed accepted candidate has it.
    if (r["eliminated"].is_null()) {
      EXPECT_TRUE(r["criteria_raw"]["wrench_quality"].is_number()) << r.dump();
    }
    EXPECT_FALSE(r["criteria"].contains("collision"));
    EXPECT_EQ(r["criteria"].size(), 11u);
    for (const char* k : {"success", "failure", "slip_mm", "tilt_deg", "min_contacts", "disturbance_mm", "score", "sim_s"})
      EXPECT_TRUE(r["lift"].contains(k)) << k;
    EXPECT_FALSE(r["lift"].contains("wall_ms"));
    if (r["selection"] == "top") {
      EXPECT_LE(r["rank"].get<int>(), 2);
    }
  }
  EXPECT_EQ(scenes, (std::set<std::string>{"demo", "gen-000000", "gen-000001"}));
  EXPECT_GE(trials, 6);
  EXPECT_TRUE(fs::is_regular_file(root_ / "ref/scenes/gen-000001.yaml"));
  EXPECT_TRUE(fs::is_regular_file(root_ / "ref/experiment.json"));
}

TEST_F(ExperimentCli, SameRowsForAnyJobs) {
  const fs::path out = root_ / "jobs2";
  const Result r = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --no-timing --jobs 2", root_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(out / "results.jsonl"), reference_);
}

TEST_F(ExperimentCli, TimingFieldsOnlyWhereDocumented) {
  const fs::path out = root_ / "timed";
  const Result r = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --jobs 2", root_);
  ASSERT_EQ(r.status, 0) << r.err;
  std::string stripped;
  for (json row : rows_of(slurp(out / "results.jsonl"))) {
    if (row["type"] == "scene") {
      EXPECT_TRUE(row["timing_ms"].contains("plan"));
      row.erase("timing_ms");
    } else {
      EXPECT_TRUE(row["lift"].contains("wall_ms"));
      row["lift"].erase("wall_ms");
      EXPECT_TRUE(row["verdict"].contains("wall_ms"));
      row["verdict"].erase("wall_ms");
    }
    stripped += row.dump() + "\n";
  }
  EXPECT_EQ(stripped, reference_);
}

TEST_F(ExperimentCli, KillNineThenResumeLosesAndDuplicatesNothing) {
  const fs::path out = root_ / "killed";
  const Signalled run = signal_after_first_scene(SIGKILL, out, root_);
  ASSERT_TRUE(run.started) << slurp(root_ / "spawn_stderr.txt");
  if (run.status != -1) GTEST_SKIP() << "the run finished before it could be killed";
  const int before = scene_rows(out / "results.jsonl");
  EXPECT_GE(before, 1);
  EXPECT_LT(before, 3);
  // A write cut in the middle (power loss) must be tolerated as well, with a warning naming file and line.
  const std::string text = slurp(out / "results.jsonl");
  const std::string cut_at = (out / "results.jsonl").string() + ":" +
                             std::to_string(std::count(text.begin(), text.end(), '\n') + 1) + ": warning:";
  std::ofstream(out / "results.jsonl", std::ios::app) << R"({"key":"gen-000001/two_one_flat/3","scene":"gen-0)";

  const Result plain = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --no-timing", root_);
  EXPECT_EQ(plain.status, 2) << "an existing run needs --resume";
  EXPECT_NE(plain.err.find("--resume"), std::string::npos) << plain.err;

  const Result r = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --no-timing --resume", root_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("already done"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(cut_at), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "results.jsonl"), reference_);
}

TEST_F(ExperimentCli, InterruptKeepsFinishedScenesAndSaysHowToResume) {
  const fs::path out = root_ / "interrupted";
  const Signalled run = signal_after_first_scene(SIGINT, out, root_);
  ASSERT_TRUE(run.started) << slurp(root_ / "spawn_stderr.txt");
  ASSERT_NE(run.status, -1) << "killed by a signal";
  const std::string err = slurp(root_ / "spawn_stderr.txt");
  if (run.status == 0) GTEST_SKIP() << "the run finished before the interrupt";
  EXPECT_EQ(run.status, 130) << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  const Result r = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --no-timing --resume", root_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(out / "results.jsonl"), reference_);
}

TEST_F(ExperimentCli, ShardsMergeIntoTheFullRun) {
  for (int i = 0; i < 2; ++i) {
    const Result r = run_graspcell("experiment " + kSmoke + " --out " + (root_ / ("shard-" + std::to_string(i))).string() +
                                       " --no-timing --shard " + std::to_string(i) + "/2",
                                   root_);
    ASSERT_EQ(r.status, 0) << r.err;
  }
  // Shard 0 holds scenes 0 and 2, shard 1 scene 1.
  EXPECT_EQ(scene_rows(root_ / "shard-0/results.jsonl"), 2);
  EXPECT_EQ(scene_rows(root_ / "shard-1/results.jsonl"), 1);
  const Result m = run_graspcell("merge " + (root_ / "shard-1").string() + " " + (root_ / "shard-0").string() +
                                     " --out " + (root_ / "merged").string(),
                                 root_);
  ASSERT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(slurp(root_ / "merged/results.jsonl"), reference_);
  // Merging a run with itself drops the identical duplicates.
  const Result again = run_graspcell("merge " + (root_ / "merged").string() + " " + (root_ / "ref").string() +
                                         " --out " + (root_ / "merged2").string(),
                                     root_);
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(root_ / "merged2/results.jsonl"), reference_);
}

TEST_F(ExperimentCli, MergeRejectsConflictingRows) {
  fs::create_directories(root_ / "conflict");
  std::vector<json> rows = rows_of(reference_);
  for (json& r : rows)
    if (r["type"] == "trial") {
      r["score"] = -1.0;
      break;
    }
  std::string text;
  for (const json& r : rows) text += r.dump() + "\n";
  std::ofstream(root_ / "conflict/results.jsonl") << text;
  fs::copy_file(root_ / "ref/experiment.json", root_ / "conflict/experiment.json");
  const Result m = run_graspcell("merge " + (root_ / "ref").string() + " " + (root_ / "conflict").string() +
                                     " --out " + (root_ / "merged_conflict").string(),
                                 root_);
  EXPECT_EQ(m.status, 2);
  EXPECT_NE(m.err.find("conflict/results.jsonl:"), std::string::npos) << m.err;
  EXPECT_NE(m.err.find("conflicts with the row of the same key"), std::string::npos) << m.err;
  EXPECT_FALSE(fs::exists(root_ / "merged_conflict"));
}

TEST_F(ExperimentCli, BadExperimentExitsTwoNamingFileLineKeyAndWritesNothing) {
  const fs::path bad = root_ / "bad.yaml";
  std::ofstream(bad) << "name: bad\nscenes: [" << GRASPCELL_SOURCE_DIR << "/scenes/demo.yaml]\nexecute:\n  top: 2\n  sampel: 3\n";
  const fs::path out = root_ / "bad_out";
  const Result r = run_graspcell("experiment " + bad.string() + " --out " + out.string(), root_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad.yaml:5: execute.sampel: unknown key 'sampel'; did you mean 'sample'?"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out));

  const Result shard = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --shard 2/2", root_);
  EXPECT_EQ(shard.status, 2) << shard.err;
  EXPECT_NE(shard.err.find("--shard"), std::string::npos) << shard.err;
  EXPECT_FALSE(fs::exists(out));
}

// sensing_truth: each scene row gets `sensing`, the figures `graspcell sense`
// writes for the same scene file, and the trials are those of the run
// without it; the final line gives their means.
TEST_F(ExperimentCli, SensingTruthRecordsWhatSenseReportsAndChangesNoTrial) {
  const std::string body = "seed: 3\ngenerated: {count: 2, objects: [3, 3]}\nexecute: {top: 1, sample: 1}\n";
  std::ofstream(root_ / "plain.yaml") << body;
  std::ofstream(root_ / "truth.yaml") << body << "sensing_truth: true\n";
  const Result plain = run_graspcell(
      "experiment " + (root_ / "plain.yaml").string() + " --out " + (root_ / "plain_run").string() + " --no-timing",
      root_);
  ASSERT_EQ(plain.status, 0) << plain.err;
  const Result truth = run_graspcell(
      "experiment " + (root_ / "truth.yaml").string() + " --out " + (root_ / "truth_run").string() + " --no-timing",
      root_);
  ASSERT_EQ(truth.status, 0) << truth.err;
  EXPECT_NE(truth.out.find("sensing over 2 scenes"), std::string::npos) << truth.out;
  EXPECT_EQ(plain.out.find("sensing over"), std::string::npos) << plain.out;

  const std::vector<json> without = rows_of(slurp(root_ / "plain_run/results.jsonl"));
  const std::vector<json> with = rows_of(slurp(root_ / "truth_run/results.jsonl"));
  ASSERT_EQ(with.size(), without.size());
  int scenes = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    if (with[i]["type"] == "trial") {
      EXPECT_EQ(with[i], without[i]);
      continue;
    }
    EXPECT_FALSE(without[i].contains("sensing"));
    ASSERT_TRUE(with[i].contains("sensing")) << with[i].dump();
    const json& sensing = with[i]["sensing"];
    const fs::path sensed = root_ / ("sensed_" + std::to_string(scenes++));
    const Result sense = run_graspcell(
        "sense " + (root_ / "truth_run" / with[i]["scene_file"].get<std::string>()).string() + " --out " + sensed.string(),
        root_);
    ASSERT_EQ(sense.status, 0) << sense.err;
    const json depth = json::parse(slurp(sensed / "depth_error.json"));
    const json segmentation = json::parse(slurp(sensed / "segmentation.json"));
    EXPECT_EQ(sensing["objects"]["median_abs_mm"], depth["objects"]["median_abs_mm"]);
    EXPECT_EQ(sensing["objects"]["valid_fraction"], depth["objects"]["valid_fraction"]);
    EXPECT_EQ(sensing["platform"]["median_abs_mm"], depth["platform"]["median_abs_mm"]);
    EXPECT_EQ(sensing["mean_iou"], segmentation["mean_iou"]);
    EXPECT_EQ(sensing["mean_model_iou"], segmentation["mean_model_iou"]);
    EXPECT_EQ(sensing["ground_truth_objects"], segmentation["ground_truth_objects"]);
  }
  EXPECT_EQ(scenes, 2);
  const json recorded = json::parse(slurp(root_ / "truth_run/experiment.json"));
  EXPECT_EQ(recorded["spec"]["sensing_truth"], true);
  EXPECT_FALSE(json::parse(slurp(root_ / "plain_run/experiment.json"))["spec"].contains("sensing_truth"));
}

// generated.focal_length and .baseline reach every generated scene's rig,
// with the disparity range generate gives that rig.
TEST_F(ExperimentCli, GeneratedRigReachesEveryScene) {
  const fs::path file = root_ / "rig.yaml";
  std::ofstream(file) << "generated: {count: 1, objects: [2, 2], focal_length: 700, baseline: 0.08}\n"
                         "execute: {top: 1, sample: 0}\n";
  const fs::path out = root_ / "rig_run";
  const Result r = run_graspcell("experiment " + file.string() + " --out " + out.string() + " --no-timing", root_);
  ASSERT_EQ(r.status, 0) << r.err;
  const Scene scene = load_scene(out / "scenes/gen-000000.yaml");
  EXPECT_DOUBLE_EQ(scene.rig.fx, 700.0);
  EXPECT_DOUBLE_EQ(scene.rig.baseline, 0.08);
  const DisparityRange range = generated_disparity_range(700.0, 0.08);
  EXPECT_EQ(scene.sensor.min_disparity, range.min_disparity);
  EXPECT_EQ(scene.sensor.num_disparities, range.num_disparities);
  const json recorded = json::parse(slurp(out / "experiment.json"));
  EXPECT_EQ(recorded["spec"]["generated"]["baseline"].get<double>(), 0.08);
}

/// The scene row of scene `id` in a results.jsonl's text.
json scene_row(const std::string& text, const std::string& id) {
  for (const json& row : rows_of(text))
    if (row["type"] == "scene" && row["scene"] == id) return row;
  return json();
}

// Seed 1's gen-000000 with 11 L-brackets does not fit apart at its first draw
// and does at its second; gen-000001 fits at its first. The redrawn scene's
// row records 2 draws and the kept draw's seed, its file is that draw's, the
// other scene is the one it always was, and two jobs give the same rows.
TEST_F(ExperimentCli, AGeneratedSceneThatDoesNotFitIsDrawnAgainFromItsNextDrawSeed) {
  const fs::path flat = fs::path(GRASPCELL_SOURCE_DIR) / "grippers/two_one_flat.yaml";
  const fs::path file = root_ / "crowded.yaml";
  std::ofstream(file) << "seed: 1\ngenerated: {count: 2, objects: [11, 11], kinds: [l_bracket]}\n"
                         "grippers: [" + flat.string() + "]\nexecute: {top: 1, sample: 0}\n";
  const fs::path one = root_ / "crowded_1", two = root_ / "crowded_2";
  const Result r1 = run_graspcell("experiment " + file.string() + " --out " + one.string() + " --no-timing", root_);
  ASSERT_EQ(r1.status, 0) << r1.err;
  const Result r2 = run_graspcell(
      "experiment " + file.string() + " --out " + two.string() + " --no-timing --jobs 2", root_);
  ASSERT_EQ(r2.status, 0) << r2.err;
  const std::string text = slurp(one / "results.jsonl");
  EXPECT_EQ(text, slurp(two / "results.jsonl"));

  const std::vector<SceneJob> jobs = experiment_scenes(load_experiment(file), one);
  ASSERT_EQ(jobs.size(), 2u);
  GenerateOptions options;
  options.objects = 11;
  options.kinds = {"l_bracket"};
  options.grippers = {flat};
  options.seed = jobs[0].seed;
  EXPECT_THROW(generate_scene_yaml(options), LayoutDoesNotFit);
  const json redrawn = scene_row(text, "gen-000000");
  EXPECT_EQ(redrawn["draws"], 2);
  EXPECT_TRUE(redrawn["error"].is_null()) << redrawn.dump();
  EXPECT_EQ(redrawn["seed"].get<std::uint64_t>(), scene_draw_seed(jobs[0].seed, 1));
  options.seed = scene_draw_seed(jobs[0].seed, 1);
  EXPECT_EQ(slurp(one / "scenes/gen-000000.yaml"), generate_scene_yaml(options));
  const json first = scene_row(text, "gen-000001");
  EXPECT_EQ(first["draws"], 1);
  EXPECT_EQ(first["seed"].get<std::uint64_t>(), jobs[1].seed);
  options.seed = jobs[1].seed;
  EXPECT_EQ(slurp(one / "scenes/gen-000001.yaml"), generate_scene_yaml(options));
  EXPECT_GT(first["executed"].get<int>() + redrawn["executed"].get<int>(), 0);
}

// calibration.yaml's gen-000010 as it was before the calibration/validation
// split (seed 1995, every kind, every YCB mesh of $GRASPCELL_REAL_DATA/ycb) loses its shattered cylinder off the platform at
// its first draw: the experiment draws it again (2 draws, no error), while
// that first draw as a listed scene file is its scene row's error naming the
// object, and the run exits 1.
TEST_F(ExperimentCli, AGeneratedSceneWhoseSettleLosesAnObjectIsDrawnAgainAListedOneIsAnError) {
  const char* data = std::getenv("GRASPCELL_REAL_DATA");
  const fs::path ycb = data ? fs::path(data) / "ycb" : fs::path();
  if (ycb.empty() || !fs::is_directory(ycb)) GTEST_SKIP() << "GRASPCELL_REAL_DATA/ycb not found";
  const fs::path flat = fs::path(GRASPCELL_SOURCE_DIR) / "grippers/two_one_flat.yaml";
  const fs::path file = root_ / "lost.yaml";
  std::ofstream(file) << "seed: 1995\ngenerated: {seeds: [10, 10], objects: [1, 4], pile_fraction: 0.4, "
                         "bagged_fraction: 0.2, mesh_dirs: [\"" + ycb.string() + "\"], mesh_fraction: 0.3}\n"
                         "grippers: [" + flat.string() + "]\nexecute: {top: 1, sample: 0}\n";
  const fs::path out = root_ / "lost_run";
  const Result r = run_graspcell("experiment " + file.string() + " --out " + out.string() + " --no-timing", root_);
  ASSERT_EQ(r.status, 0) << r.err;
  const json row = scene_row(slurp(out / "results.jsonl"), "gen-000010");
  EXPECT_EQ(row["draws"], 2);
  EXPECT_TRUE(row["error"].is_null()) << row.dump();

  const SceneJob job = experiment_scenes(load_experiment(file), out).at(0);
  GenerateOptions first;
  first.seed = job.seed;
  first.objects = job.objects;
  first.pile = job.pile;
  first.bagged_fraction = 0.2;
  first.mesh_dir = job.mesh_dir;
  first.mesh_fraction = 0.3;
  first.grippers = {flat};
  std::ofstream(root_ / "first_draw.yaml") << generate_scene_yaml(first);
  const fs::path listed = root_ / "listed.yaml";
  std::ofstream(listed) << "scenes: [first_draw.yaml]\nexecute: {top: 1, sample: 0}\n";
  const Result l = run_graspcell("experiment " + listed.string() + " --out " + (root_ / "listed_run").string(), root_);
  EXPECT_EQ(l.status, 1) << l.err;
  const json error = scene_row(slurp(root_ / "listed_run/results.jsonl"), "first_draw")["error"];
  ASSERT_TRUE(error.is_string()) << error.dump();
  EXPECT_NE(error.get<std::string>().find("first_draw.yaml: objects: settling lost object 'shattered_cylinder_0' "
                                          "(index 0): its centre of mass ended at ("),
            std::string::npos)
      << error;
}

// 15 L-brackets never fit apart: after the last draw the scene row holds the
// error and the draws, and the run exits 1 as for any failed scene.
TEST_F(ExperimentCli, AGeneratedSceneWithNoDrawThatFitsIsAFailedScene) {
  const fs::path file = root_ / "overfull.yaml";
  std::ofstream(file) << "seed: 1\ngenerated: {count: 1, objects: [15, 15], kinds: [l_bracket]}\n"
                         "execute: {top: 1, sample: 0}\n";
  const fs::path out = root_ / "overfull_run";
  const Result r = run_graspcell("experiment " + file.string() + " --out " + out.string() + " --no-timing", root_);
  EXPECT_EQ(r.status, 1) << r.err;
  const json row = scene_row(slurp(out / "results.jsonl"), "gen-000000");
  EXPECT_EQ(row["draws"], ExperimentLimits::max_scene_draws);
  EXPECT_NE(row["error"].get<std::string>().find("no draw of 10 gave a scene; the last: --objects: 15 objects do not "
                                                 "fit apart"),
            std::string::npos)
      << row.dump();
}

// --protocol: the trial protocol changes, the settle and so every plan stay
// (the shipped reference protocol keeps the default settle), so compare sees
// every executed trial of both runs; experiment.json records the override,
// a resume without it is refused, and a bad protocol file exits 2.
TEST_F(ExperimentCli, ProtocolOverrideKeepsThePlansForCompare) {
  const std::string defaults = slurp(fs::path(GRASPCELL_SOURCE_DIR) / "scenes/config/lift_protocol.yaml");
  std::string text = defaults;
  const std::string iterations = "solver_iterations: 20 ";
  ASSERT_NE(text.find(iterations), std::string::npos);
  text.replace(text.find(iterations), iterations.size(), "solver_iterations: 12 ");
  const fs::path protocol = root_ / "protocol_12.yaml";
  std::ofstream(protocol) << text;
  const fs::path out = root_ / "protocol_run";
  const Result r = run_graspcell(
      "experiment " + kSmoke + " --out " + out.string() + " --no-timing --protocol " + protocol.string(), root_);
  ASSERT_EQ(r.status, 0) << r.err;
  const json recorded = json::parse(slurp(out / "experiment.json"));
  EXPECT_EQ(recorded["spec"]["protocol"].get<std::string>(), protocol.string());

  int executed = 0;
  for (const json& row : rows_of(reference_)) executed += row.contains("lift") && !row["lift"].is_null() ? 1 : 0;
  ASSERT_GT(executed, 0);
  const Result c = run_graspcell("compare " + (root_ / "ref").string() + " " + out.string() + " --out " +
                                     (root_ / "agreement.json").string(),
                                 root_);
  ASSERT_EQ(c.status, 0) << c.err;
  const json agreement = json::parse(slurp(root_ / "agreement.json"));
  EXPECT_EQ(agreement["trials"].get<int>(), executed);
  EXPECT_EQ(agreement["mismatched"].get<int>(), 0);
  EXPECT_EQ(agreement["only_in_a"].get<int>(), 0);
  EXPECT_EQ(agreement["only_in_b"].get<int>(), 0);

  const Result resume = run_graspcell("experiment " + kSmoke + " --out " + out.string() + " --no-timing --resume", root_);
  EXPECT_EQ(resume.status, 2) << resume.err;

  std::ofstream(root_ / "protocol_bad.yaml") << defaults << "solver_iteration: 10\n";
  const int bad_line = static_cast<int>(std::count(defaults.begin(), defaults.end(), '\n')) + 1;
  const Result bad = run_graspcell("experiment " + kSmoke + " --out " + (root_ / "protocol_bad_run").string() +
                                       " --protocol " + (root_ / "protocol_bad.yaml").string(),
                                   root_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("protocol_bad.yaml:" + std::to_string(bad_line) + ": solver_iteration"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(root_ / "protocol_bad_run"));
}

}  // namespace
}  // namespace graspcell::testing
