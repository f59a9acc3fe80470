// Candidate selection, the experiment file's validation and results.jsonl
// reading, without running scenes (those are in experiment_cli_test.cpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "experiment/experiment.hpp"
#include "rank/success_model.hpp"
#include "scenegen/generate.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

/// A plan of `n` candidates with score = id / n (so id n-1 is best); ids in
/// `eliminated` get that reason.
PlanResult fake_plan(int n, const std::vector<std::pair<int, Elimination>>& eliminated = {}) {
  PlanResult p;
  for (int i = 0; i < n; ++i) {
    Candidate c;
    c.id = i;
    c.score = static_cast<double>(i) / n;
    p.candidates.push_back(c);
  }
  for (const auto& [id, reason] : eliminated) p.candidates[static_cast<std::size_t>(id)].eliminated = reason;
  return p;
}

TEST(SelectCandidates, TopInRankOrderThenOnePerStratum) {
  const PlanResult plan = fake_plan(20);
  ExecuteSelection sel;
  sel.top = 3;
  sel.sample = 4;
  const auto chosen = select_candidates(plan, sel, 42);
  ASSERT_EQ(chosen.size(), 7u);
  EXPECT_EQ(chosen[0], std::make_pair(19, std::string("top")));
  EXPECT_EQ(chosen[1], std::make_pair(18, std::string("top")));
  EXPECT_EQ(chosen[2], std::make_pair(17, std::string("top")));
  // The rest is ids 16..0 best first (17 of them): strata of positions
  // [0,4) [4,8) [8,12) [12,17), i.e. ids 16..13, 12..9, 8..5, 4..0.
  const int hi[4] = {16, 12, 8, 4}, lo[4] = {13, 9, 5, 0};
  for (int s = 0; s < 4; ++s) {
    EXPECT_EQ(chosen[3 + s].second, "sample");
    EXPECT_LE(chosen[3 + s].first, hi[s]);
    EXPECT_GE(chosen[3 + s].first, lo[s]);
  }
  EXPECT_EQ(select_candidates(plan, sel, 42), chosen);  // deterministic in the seed
}

TEST(SelectCandidates, DifferentSeedsSampleDifferently) {
  const PlanResult plan = fake_plan(200);
  ExecuteSelection sel;
  sel.top = 1;
  sel.sample = 5;
  std::set<std::vector<std::pair<int, std::string>>> seen;
  for (std::uint64_t seed = 0; seed < 8; ++seed) seen.insert(select_candidates(plan, sel, seed));
  EXPECT_GT(seen.size(), 4u);
}

TEST(SelectCandidates, SmallPoolTakesEverything) {
  ExecuteSelection sel;
  sel.top = 2;
  sel.sample = 10;
  const auto chosen = select_candidates(fake_plan(5), sel, 1);
  ASSERT_EQ(chosen.size(), 5u);
  EXPECT_EQ(chosen[2], std::make_pair(2, std::string("sample")));
  EXPECT_EQ(chosen[4], std::make_pair(0, std::string("sample")));
}

TEST(SelectCandidates, EliminatedOnlyWhenAskedAndNeverDegenerateOrPruned) {
  const PlanResult plan = fake_plan(6, {{5, Elimination::Collision},
                                        {4, Elimination::DegenerateSegment},
                                        {3, Elimination::Pruned},
                                        {2, Elimination::Clearance}});
  ExecuteSelection sel;
  sel.top = 5;
  sel.sample = 5;
  auto ids = [](const std::vector<std::pair<int, std::string>>& v) {
    std::set<int> s;
    for (const auto& [id, why] : v) s.insert(id);
    return s;
  };
  // Top never holds an eliminated candidate; accepted ones are 1 and 0.
  const auto accepted_only = select_candidates(plan, sel, 3);
  EXPECT_EQ(ids(accepted_only), (std::set<int>{0, 1}));
  EXPECT_EQ(accepted_only[0], std::make_pair(1, std::string("top")));
  sel.include_eliminated = true;
  EXPECT_EQ(ids(select_candidates(plan, sel, 3)), (std::set<int>{0, 1, 2, 5}));
}

class ExperimentFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("graspcell_experiment_spec_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& text) {
    const fs::path f = dir_ / "exp.yaml";
    std::ofstream(f) << text;
    return f;
  }
  /// The InputError message of loading `text` ("" if it loads).
  std::string error_of(const std::string& text) {
    try {
      load_experiment(write(text));
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
  const std::string demo_ = std::string(GRASPCELL_SOURCE_DIR) + "/scenes/demo.yaml";
};

TEST_F(ExperimentFile, DefaultsAndRelativePaths) {
  const ExperimentSpec spec = load_experiment(
      write("scenes: [" + demo_ + "]\ngenerated: {count: 3, objects: [2, 4]}\n"
            "grippers: [" + std::string(GRASPCELL_SOURCE_DIR) + "/grippers/two_one_flat.yaml]\n"));
  EXPECT_EQ(spec.name, "exp");
  EXPECT_EQ(spec.execute.top, 5);
  EXPECT_EQ(spec.execute.sample, 5);
  EXPECT_FALSE(spec.execute.include_eliminated);
  ASSERT_TRUE(spec.generated);
  EXPECT_EQ(spec.generated->count, 3u);
  const auto scenes = experiment_scenes(spec, dir_ / "out");
  ASSERT_EQ(scenes.size(), 4u);
  EXPECT_EQ(scenes[0].id, "demo");
  EXPECT_EQ(scenes[1].id, "gen-000000");
  EXPECT_EQ(scenes[3].file, dir_ / "out/scenes/gen-000002.yaml");
  for (std::size_t i = 1; i < 4; ++i) {
    EXPECT_GE(scenes[i].objects, 2);
    EXPECT_LE(scenes[i].objects, 4);
  }
  // The same experiment seed and index give the same scene.
  EXPECT_EQ(experiment_scenes(spec, dir_).at(2).seed, scenes[2].seed);
  EXPECT_NE(scenes[1].seed, scenes[2].seed);
  EXPECT_FALSE(spec.generated->projector);
  EXPECT_FALSE(spec_to_json(spec)["generated"].contains("projector"));
  const ExperimentSpec active = load_experiment(write("generated: {count: 1, projector: true}\n"));
  EXPECT_TRUE(active.generated->projector);
  EXPECT_EQ(spec_to_json(active)["generated"]["projector"], true);
  EXPECT_DOUBLE_EQ(spec.generated->baseline, GenerateOptions{}.baseline);
  EXPECT_FALSE(spec_to_json(spec)["generated"].contains("baseline"));
  const ExperimentSpec wide = load_experiment(write("generated: {count: 1, focal_length: 800, baseline: 0.1}\n"));
  EXPECT_DOUBLE_EQ(wide.generated->focal_length, 800.0);
  EXPECT_DOUBLE_EQ(wide.generated->baseline, 0.1);
  EXPECT_EQ(spec_to_json(wide)["generated"]["focal_length"], 800.0);
}

TEST_F(ExperimentFile, ScaleAndThinFractionReachTheGeneratedScenesOnlyWhenSet) {
  const ExperimentSpec plain = load_experiment(write("generated: {count: 1}\n"));
  EXPECT_DOUBLE_EQ(plain.generated->scale_min, 1.0);
  EXPECT_DOUBLE_EQ(plain.generated->scale_max, 1.0);
  EXPECT_DOUBLE_EQ(plain.generated->thin_fraction, 0.0);
  EXPECT_FALSE(spec_to_json(plain)["generated"].contains("scale"));
  EXPECT_FALSE(spec_to_json(plain)["generated"].contains("thin_fraction"));
  const ExperimentSpec stress = load_experiment(write("generated: {count: 1, scale: [0.4, 1.2], thin_fraction: 0.3}\n"));
  EXPECT_DOUBLE_EQ(stress.generated->scale_min, 0.4);
  EXPECT_DOUBLE_EQ(stress.generated->scale_max, 1.2);
  EXPECT_DOUBLE_EQ(stress.generated->thin_fraction, 0.3);
  EXPECT_EQ(spec_to_json(stress)["generated"]["scale"], json({0.4, 1.2}));
  EXPECT_EQ(spec_to_json(stress)["generated"]["thin_fraction"], 0.3);
}

// Draw 0 of a generated scene is the scene seed itself (the scene as it was
// always drawn); later draws are their own 53-bit seeds, the same every time.
TEST(SceneDraws, DrawZeroIsTheSceneSeedAndLaterDrawsAreDistinctAndRepeatable) {
  const std::uint64_t scene_seed = derive_seed(1995, 10) >> 11;
  EXPECT_EQ(scene_draw_seed(scene_seed, 0), scene_seed);
  std::set<std::uint64_t> seen{scene_seed};
  for (int d = 1; d < ExperimentLimits::max_scene_draws; ++d) {
    const std::uint64_t s = scene_draw_seed(scene_seed, d);
    EXPECT_EQ(s, scene_draw_seed(scene_seed, d));
    EXPECT_LT(s, std::uint64_t{1} << 53);
    EXPECT_TRUE(seen.insert(s).second) << "draw " << d;
  }
  EXPECT_EQ(scene_draw_seed(scene_seed, 1), derive_seed(derive_seed(scene_seed, 4), 1) >> 11);
}

TEST_F(ExperimentFile, EnvironmentExpansionWithDefault) {
  ::setenv("GRASPCELL_TEST_MESHES", dir_.c_str(), 1);
  ExperimentSpec spec = load_experiment(write("generated: {count: 1, mesh_dirs: [\"${GRASPCELL_TEST_MESHES}\"]}\n"));
  ASSERT_EQ(spec.generated->mesh_dirs.size(), 1u);
  EXPECT_EQ(spec.generated->mesh_dirs[0], dir_.lexically_normal());
  ::unsetenv("GRASPCELL_TEST_MESHES");
  spec = load_experiment(write("generated: {count: 1, mesh_dirs: [\"${GRASPCELL_TEST_MESHES:-.}\"]}\n"));
  EXPECT_EQ(spec.generated->mesh_dirs[0], dir_.lexically_normal());
  EXPECT_NE(error_of("generated: {count: 1, mesh_dirs: [\"${GRASPCELL_TEST_MESHES}/x\"]}\n")
                .find("exp.yaml:1: generated.mesh_dirs[0]: environment variable GRASPCELL_TEST_MESHES is not set"),
            std::string::npos);
}

TEST_F(ExperimentFile, MeshNamesAreCheckedAtLoadAgainstTheMeshDirectoriesOrTheOverride) {
  const std::string cube = "v 0 0 0\nv 0.03 0 0\nv 0 0.03 0\nv 0 0 0.03\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  for (const char* name : {"CubeA", "CubeB"}) {
    fs::create_directories(dir_ / "meshes" / name);
    std::ofstream(dir_ / "meshes" / name / "textured_simple_reoriented.obj") << cube;
  }
  fs::create_directories(dir_ / "other");
  std::ofstream(dir_ / "other" / "wedge.obj") << cube;
  const std::string head = "generated:\n  count: 1\n  mesh_dirs: [meshes]\n";
  const ExperimentSpec spec = load_experiment(write(head + "  mesh_names: [CubeB]\n"));
  EXPECT_EQ(spec.generated->mesh_names, std::vector<std::string>{"CubeB"});
  EXPECT_EQ(spec_to_json(spec)["generated"]["mesh_names"], json::array({"CubeB"}));
  // No key: every mesh, and experiment.json as it was.
  const ExperimentSpec every = load_experiment(write(head));
  EXPECT_TRUE(every.generated->mesh_names.empty());
  EXPECT_FALSE(spec_to_json(every)["generated"].contains("mesh_names"));

  const std::string unknown = error_of(head + "  mesh_names: [CubeA, CubeZ]\n");
  EXPECT_NE(unknown.find("exp.yaml:4: generated.mesh_names[1]: no mesh named 'CubeZ'"), std::string::npos) << unknown;
  EXPECT_NE(error_of("generated: {count: 1, mesh_names: [CubeA]}\n").find("exp.yaml:1: generated.mesh_names"),
            std::string::npos);
  EXPECT_NE(error_of(head + "  mesh_names: []\n").find("exp.yaml:4: generated.mesh_names"), std::string::npos);

  // --mesh-dir replaces the folder and the names are checked against it.
  const fs::path file = write(head + "  mesh_names: [wedge]\n");
  EXPECT_EQ(load_experiment(file, {dir_ / "other", std::nullopt, std::nullopt, std::nullopt}).generated->mesh_dirs.at(0),
            (dir_ / "other").lexically_normal());
  try {
    load_experiment(write(head + "  mesh_names: [CubeA]\n"), {dir_ / "other", std::nullopt, std::nullopt, std::nullopt});
    ADD_FAILURE() << "a name missing from the --mesh-dir folder was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("exp.yaml:4: generated.mesh_names[0]: no mesh named 'CubeA'"),
              std::string::npos)
        << e.what();
  }
}

// The shipped calibration and validation experiments draw from disjoint
// seeds, indices, kinds and meshes.
TEST(ShippedExperiments, CalibrationAndValidationShareNoSeedIndexMeshOrHeldOutKind) {
  const char* data = std::getenv("GRASPCELL_REAL_DATA");
  const fs::path ycb = data ? fs::path(data) / "ycb" : fs::path();
  if (ycb.empty() || !fs::is_directory(ycb)) GTEST_SKIP() << "GRASPCELL_REAL_DATA/ycb not found";
  const fs::path dir = fs::path(GRASPCELL_SOURCE_DIR) / "scenes/experiments";
  const ExperimentSpec cal = load_experiment(dir / "calibration.yaml");
  const ExperimentSpec val = load_experiment(dir / "validation.yaml");
  EXPECT_NE(cal.seed, val.seed);
  const GeneratedScenes& c = *cal.generated;
  const GeneratedScenes& v = *val.generated;
  EXPECT_TRUE(c.first + c.count <= v.first || v.first + v.count <= c.first);
  for (const std::string& name : v.mesh_names)
    EXPECT_EQ(std::count(c.mesh_names.begin(), c.mesh_names.end(), name), 0) << name;
  EXPECT_EQ(c.mesh_names.size() + v.mesh_names.size(), mesh_names_in(ycb).size());
  EXPECT_TRUE(v.kinds.empty());  // all seven
  for (const char* held_out : {"l_bracket", "bottle"})
    EXPECT_EQ(std::count(c.kinds.begin(), c.kinds.end(), held_out), 0) << held_out;
  EXPECT_TRUE(val.scenes.empty());
  EXPECT_EQ(c.objects_min, v.objects_min);
  EXPECT_EQ(c.objects_max, v.objects_max);
  EXPECT_EQ(c.pile_fraction, v.pile_fraction);
  EXPECT_EQ(c.bagged_fraction, v.bagged_fraction);
  EXPECT_EQ(c.mesh_fraction, v.mesh_fraction);
  EXPECT_EQ(cal.grippers, val.grippers);
  EXPECT_EQ(cal.weights, val.weights);
  EXPECT_EQ(cal.protocol, val.protocol);
}

TEST_F(ExperimentFile, ProtocolOverrideReplacesTheFilesEntryUnread) {
  const std::string missing = "generated: {count: 1}\nprotocol: no_such_protocol.yaml\n";
  EXPECT_NE(error_of(missing).find("exp.yaml:2: protocol:"), std::string::npos) << error_of(missing);
  const fs::path reference = fs::path(GRASPCELL_SOURCE_DIR) / "scenes/config/lift_protocol_reference.yaml";
  const ExperimentSpec spec = load_experiment(write(missing), {std::nullopt, reference, std::nullopt, std::nullopt});
  EXPECT_EQ(spec.protocol, reference.lexically_normal());
  EXPECT_EQ(spec_to_json(spec)["protocol"], reference.lexically_normal().string());
  std::ofstream(dir_ / "bad_protocol.yaml") << "time_step: 0.004\nsolver_iteration: 20\n";
  try {
    load_experiment(write(missing), {std::nullopt, dir_ / "bad_protocol.yaml", std::nullopt, std::nullopt});
    ADD_FAILURE() << "a misspelt key in the override was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_protocol.yaml:2"), std::string::npos) << e.what();
  }
}

TEST_F(ExperimentFile, WeightsAndRankerOverridesAreReadAndRecorded) {
  const std::string missing = "generated: {count: 1}\nweights: no_such_weights.yaml\n";
  EXPECT_NE(error_of(missing).find("exp.yaml:2: weights:"), std::string::npos) << error_of(missing);
  const fs::path weights = fs::path(GRASPCELL_SOURCE_DIR) / "scenes/config/weights.yaml";
  const ExperimentSpec spec = load_experiment(write(missing), {std::nullopt, std::nullopt, weights, std::nullopt});
  EXPECT_EQ(spec.weights, weights.lexically_normal());
  EXPECT_FALSE(spec.ranker);
  EXPECT_FALSE(spec_to_json(spec).contains("ranker"));  // runs without one keep their experiment.json

  std::vector<SuccessFeatures> features(4, SuccessFeatures{});
  features[1][0] = features[3][0] = 1.0;
  const fs::path model = dir_ / "ranker.yaml";
  SuccessModel::fit(SuccessModelKind::Logistic, features, {0.0, 1.0, 0.0, 1.0}, {}).save(model);
  const ExperimentSpec ranked = load_experiment(write(missing), {std::nullopt, std::nullopt, weights, model});
  ASSERT_TRUE(ranked.ranker);
  EXPECT_EQ(spec_to_json(ranked)["ranker"], model.lexically_normal().string());
  std::ofstream(dir_ / "not_a_model.yaml") << "%YAML:1.0\nformat: something\n";
  try {
    load_experiment(write(missing), {std::nullopt, std::nullopt, weights, dir_ / "not_a_model.yaml"});
    ADD_FAILURE() << "a file that is not a success model was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not_a_model.yaml"), std::string::npos) << e.what();
    EXPECT_EQ(e.key(), "format");
  }
}

TEST_F(ExperimentFile, BadInputNamesFileLineAndKey) {
  const struct {
    std::string text, expected;
  } cases[] = {
      {"generated: {count: 1}\nexecut: {top: 1}\n", "exp.yaml:2: execut: unknown key"},
      {"generated: {count: 1}\nexecute: {top: -1}\n", "exp.yaml:2: execute.top:"},
      {"generated: {count: 1}\nexecute: {top: 0, sample: 0}\n", "exp.yaml:2: execute: top and sample are both 0"},
      {"generated:\n  count: 2\n  seeds: [0, 1]\n", "exp.yaml:3: generated.seeds: give either count or seeds"},
      {"generated:\n  seeds: [5, 1]\n", "exp.yaml:2: generated.seeds: last 1 < first 5"},
      {"generated:\n  count: 1\n  objects: [3, 2]\n", "exp.yaml:3: generated.objects: max 2 < min 3"},
      {"generated:\n  count: 1\n  kinds: [box, teapot]\n", "exp.yaml:3: generated.kinds[1]: unknown generator kind 'teapot'"},
      {"generated:\n  count: 1\n  pile_fraction: 1.5\n", "exp.yaml:3: generated.pile_fraction:"},
      {"generated:\n  count: 1\n  projector: yes please\n", "exp.yaml:3: generated.projector: expected true or false"},
      {"generated:\n  count: 1\n  baseline: 0\n", "exp.yaml:3: generated.baseline:"},
      {"generated:\n  count: 1\n  baseline: 0.5\n", "exp.yaml:3: generated.baseline: the disparity range"},
      {"generated:\n  count: 1\n  focal_length: 3000\n", "exp.yaml:3: generated.focal_length: both cameras"},
      {"generated:\n  count: 1\n  scale: [0.1, 1]\n", "exp.yaml:3: generated.scale[0]:"},
      {"generated:\n  count: 1\n  scale: [1.2, 0.5]\n", "exp.yaml:3: generated.scale: max 0.5 < min 1.2"},
      {"generated:\n  count: 1\n  scale: [1]\n", "exp.yaml:3: generated.scale: expected [min, max]"},
      {"generated:\n  count: 1\n  thin_fraction: 2\n", "exp.yaml:3: generated.thin_fraction:"},
      {"generated: {count: 1}\nsensing_truth: maybe\n", "exp.yaml:2: sensing_truth: expected true or false"},
      {"scenes: [missing.yaml]\n", "exp.yaml:1: scenes[0]: file not found"},
      {"name: x\n", "no scenes"},
      {"generated: {count: 1}\nweights: nowhere.yaml\n", "exp.yaml:2: weights: file not found"},
  };
  for (const auto& c : cases) {
    const std::string what = error_of(c.text);
    EXPECT_NE(what.find(c.expected), std::string::npos) << "input:\n" << c.text << "got: " << what;
  }
}

TEST(Results, TruncatedLastLineIsDroppedAndUnfinishedScenesLeftOut) {
  const fs::path f = fs::temp_directory_path() / ("graspcell_results_" + std::to_string(::getpid()) + ".jsonl");
  std::ofstream(f) << R"({"key":"a/g/1","scene":"a","type":"trial"})" "\n"
                   << R"({"key":"a/scene","scene":"a","type":"scene"})" "\n"
                   << R"({"key":"b/g/1","scene":"b","type":"trial"})" "\n"
                   << R"({"key":"b/g/2","scene":"b","ty)";
  bool truncated = false;
  std::ostringstream warn;
  const auto rows = read_result_rows(f, warn, &truncated);
  EXPECT_TRUE(truncated);
  EXPECT_NE(warn.str().find(f.string() + ":4: warning:"), std::string::npos) << warn.str();
  ASSERT_EQ(rows.size(), 3u);
  int dropped = 0;
  const auto kept = complete_scenes(rows, &dropped);
  EXPECT_EQ(dropped, 1);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].row["key"], "a/g/1");

  std::ofstream(f) << R"({"key":"a/g/1","scene":"a","type":"trial"})" "\n" << "garbage\n";
  try {
    read_result_rows(f, warn);
    ADD_FAILURE() << "a bad line inside the file must be an error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 2);
  }
  fs::remove(f);
}

TEST(Results, SortedBySceneThenSceneRowThenCandidateNumerically) {
  std::vector<nlohmann::json> rows = {
      {{"key", "b/g/10"}, {"scene", "b"}, {"type", "trial"}, {"gripper", "g"}, {"candidate", 10}},
      {{"key", "b/g/9"}, {"scene", "b"}, {"type", "trial"}, {"gripper", "g"}, {"candidate", 9}},
      {{"key", "b/scene"}, {"scene", "b"}, {"type", "scene"}},
      {{"key", "a/scene"}, {"scene", "a"}, {"type", "scene"}},
  };
  sort_rows(rows);
  EXPECT_EQ(rows[0]["key"], "a/scene");
  EXPECT_EQ(rows[1]["key"], "b/scene");
  EXPECT_EQ(rows[2]["key"], "b/g/9");
  EXPECT_EQ(rows[3]["key"], "b/g/10");
}

TEST(Results, WithoutTimingDropsOnlyTimingFields) {
  const nlohmann::json row = {{"key", "a/g/1"}, {"timing_ms", {{"plan", 3}}}, {"lift", {{"wall_ms", 2}, {"score", 1}}}};
  const nlohmann::json expected = {{"key", "a/g/1"}, {"lift", {{"score", 1}}}};
  EXPECT_EQ(without_timing(row), expected);
}

}  // namespace
}  // namespace graspcell
