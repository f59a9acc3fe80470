// End-to-end tests of the graspcell executable: the real loop on real files.
#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "io/io.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = GRASPCELL_SOURCE_DIR;
const fs::path kDemo = kSource / "scenes/demo.yaml";

using testing::Result;
using testing::slurp;

Result graspcell(const std::string& args, const fs::path& dir) { return testing::run_graspcell(args, dir); }

fs::path make_temp_dir() { return testing::make_temp_dir("cli"); }

/// One demo run shared by the tests that only read its files.
class DemoRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(make_temp_dir());
    result_ = new Result(graspcell("run " + kDemo.string() + " --out " + (*dir_ / "run").string(), *dir_));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete result_;
  }
  static fs::path run() { return *dir_ / "run"; }
  static fs::path* dir_;
  static Result* result_;
};
fs::path* DemoRun::dir_ = nullptr;
Result* DemoRun::result_ = nullptr;

TEST_F(DemoRun, WritesEveryStageFile) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  for (const char* name : {"settled.json", "left.png", "right.png", "camera.yaml", "depth_gt.pfm", "mask_gt.png",
                           "disparity.pfm", "cloud.ply", "depth_error.json", "segmentation.json", "segmentation.png", "model.json",
                           "grasps.json",
                           "overlay.png", "trial.json", "summary.json"})
    EXPECT_TRUE(fs::is_regular_file(run() / name)) << name;
  const json summary = read_json(run() / "summary.json");
  for (const char* stage : {"render", "stereo", "model", "plan", "execute"})
    EXPECT_TRUE(summary["timing_ms"].contains(stage)) << stage;
  std::set<std::string> leftovers;
  for (const auto& e : fs::directory_iterator(run()))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) leftovers.insert(e.path().string());
  EXPECT_TRUE(leftovers.empty()) << *leftovers.begin();
}

TEST_F(DemoRun, SegmentationMaskIsTheSegmentationTheReportScores) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const cv::Mat segmented = read_image(run() / "segmentation.png"), truth = read_image(run() / "mask_gt.png");
  ASSERT_EQ(segmented.type(), CV_16U);
  ASSERT_EQ(segmented.size(), truth.size());
  const json report = read_json(run() / "segmentation.json");
  ASSERT_EQ(report["ground_truth"].size(), 2u);
  for (const json& g : report["ground_truth"]) {
    const int object = g["model_object"].get<int>();
    ASSERT_GE(object, 0) << g.dump();
    const cv::Mat mine = segmented == 2 + object, theirs = truth == g["instance_id"].get<int>();
    const double inter = cv::countNonZero(mine & theirs), uni = cv::countNonZero(mine | theirs);
    EXPECT_NEAR(inter / uni, g["iou"].get<double>(), 1e-9) << g["name"];
  }
  EXPECT_GT(cv::countNonZero(segmented == 1), cv::countNonZero(segmented >= 2));  // the platform
}

TEST_F(DemoRun, ChosenGraspLiftsItsObject) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const json grasps = read_json(run() / "grasps.json");
  ASSERT_FALSE(grasps["best"].is_null());
  const json trial = read_json(run() / "trial.json");
  EXPECT_TRUE(trial["success"].get<bool>()) << trial.dump(2);
  EXPECT_EQ(trial["grasp"], grasps["best"]);
  EXPECT_NE(result_->out.find("chosen grasp"), std::string::npos) << result_->out;
  EXPECT_NE(result_->out.find("lifted"), std::string::npos) << result_->out;
}

TEST_F(DemoRun, EveryCandidateCarriesTheSevenCriteria) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const json grasps = read_json(run() / "grasps.json");
  ASSERT_FALSE(grasps["candidates"].empty());
  std::set<std::string> kinds;
  for (const json& c : grasps["candidates"]) {
    for (const char* key : {"collision", "clearance", "centroid_distance", "height", "angle_stddev",
                            "clearance_deviation", "surface_contact"})
      ASSERT_TRUE(c["criteria"].contains(key)) << key;
    for (const char* key : {"id", "gripper", "kind", "object", "pose", "opening", "score", "eliminated"})
      ASSERT_TRUE(c.contains(key)) << key;
    kinds.insert(c["kind"].get<std::string>());
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"side", "top"}));
}

TEST_F(DemoRun, StereoDepthOnObjectsMatchesGroundTruth) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  // Tolerance: at 0.7 m with f = 600 px and b = 0.06 m, a quarter-pixel
  // disparity error is about 3.4 mm of depth.
  const json report = read_json(run() / "depth_error.json");
  EXPECT_GT(report["objects"]["density"].get<double>(), 0.8) << report.dump(2);
  EXPECT_LT(report["objects"]["median_abs_error_m"].get<double>(), 0.004) << report.dump(2);
  EXPECT_GT(report["objects"]["within_5mm"].get<double>(), 0.8) << report.dump(2);
}

TEST_F(DemoRun, SegmentationMatchesBothDemoObjects) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const json seg = read_json(run() / "segmentation.json");
  EXPECT_EQ(seg["ground_truth_objects"], 2) << seg.dump(2);
  EXPECT_EQ(seg["matched"], 2) << seg.dump(2);
  EXPECT_GT(seg["mean_iou"].get<double>(), 0.85) << seg.dump(2);
  EXPECT_EQ(seg["model_matched"], 2) << seg.dump(2);
  EXPECT_GT(seg["mean_model_iou"].get<double>(), 0.9) << seg.dump(2);
  const json summary = read_json(run() / "summary.json");
  EXPECT_EQ(summary["segmentation"]["mean_iou"], seg["mean_iou"]);
}

TEST_F(DemoRun, PlanOnTheSensedCloudFindsBothObjects) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const fs::path out = run().parent_path() / "cloud_plan";
  const Result r = graspcell("plan " + kDemo.string() + " --cloud " + (run() / "cloud.ply").string() + " --out " +
                                 out.string(),
                             run().parent_path());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(read_json(out / "model.json")["objects"].size(), 2u);
  EXPECT_FALSE(read_json(out / "grasps.json")["best"].is_null());
}

TEST_F(DemoRun, ModelOfTheDemoBoxMatchesItsFootprint) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  // The demo box: 0.06 x 0.04 x 0.05 m resting at (-0.1, 0.05) axis-aligned.
  const json model = read_json(run() / "model.json");
  ASSERT_EQ(model["objects"].size(), 2u) << model.dump(1);
  const json* box = nullptr;
  for (const json& o : model["objects"])
    if (o["centroid"][0].get<double>() < 0) box = &o;
  ASSERT_NE(box, nullptr);
  ASSERT_EQ((*box)["extrusions"].size(), 1u) << box->dump(1);
  const json& e = (*box)["extrusions"][0];
  EXPECT_NEAR(e["z_top"].get<double>(), 0.05, 0.004);
  EXPECT_NEAR(e["z_bottom"].get<double>(), 0.0, 0.004);
  double min_x = 1, max_x = -1, min_y = 1, max_y = -1;
  for (const json& v : e["polygon"]) {
    min_x = std::min(min_x, v[0].get<double>());
    max_x = std::max(max_x, v[0].get<double>());
    min_y = std::min(min_y, v[1].get<double>());
    max_y = std::max(max_y, v[1].get<double>());
  }
  // Footprint within 5 mm per edge: stereo edges fatten by about a block.
  EXPECT_NEAR(min_x, -0.13, 0.005);
  EXPECT_NEAR(max_x, -0.07, 0.005);
  EXPECT_NEAR(min_y, 0.03, 0.005);
  EXPECT_NEAR(max_y, 0.07, 0.005);
}

TEST_F(DemoRun, FromReusesTheModelAndPlansTheSameGrasps) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const fs::path again = *dir_ / "again";
  const Result r = graspcell("plan " + kDemo.string() + " --from " + run().string() + " --out " + again.string(),
                             *dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(again / "model.json"), slurp(run() / "model.json"));
  // Identical but for the planner's own timing section and the executed
  // grasp's epsilon, which only the run that executes it fills in.
  json first = read_json(run() / "grasps.json"), second = read_json(again / "grasps.json");
  first.erase("timing");
  second.erase("timing");
  const auto best = first["best"].get<std::size_t>();
  EXPECT_TRUE(first["candidates"][best]["criteria"]["wrench_quality"].is_number());
  EXPECT_TRUE(second["candidates"][best]["criteria"]["wrench_quality"].is_null());
  for (json* g : {&first, &second}) {
    (*g)["candidates"][best]["criteria"].erase("wrench_quality");
    (*g)["candidates"][best]["normalised"].erase("wrench_quality");
  }
  EXPECT_EQ(first, second);
  EXPECT_FALSE(fs::exists(again / "trial.json"));
}

TEST_F(DemoRun, StereoCommandMatchesTheRenderersGroundTruth) {
  ASSERT_EQ(result_->status, 0) << result_->err;
  const fs::path out = *dir_ / "stereo";
  const Result r = graspcell("stereo --left " + (run() / "left.png").string() + " --right " +
                                 (run() / "right.png").string() + " --num-disparities 64 --min-disparity 16" +
                                 " --camera " + (run() / "camera.yaml").string() + " --out " + out.string(),
                             *dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  const cv::Mat disparity = read_pfm(out / "disparity.pfm");
  const cv::Mat depth = read_pfm(run() / "depth_gt.pfm");
  const CameraRig rig = read_camera(run() / "camera.yaml");
  // Ground-truth disparity fx * b / z; count pixels within half a pixel.
  long known = 0, close = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (!std::isfinite(z)) continue;
      ++known;
      const double expected = rig.fx * rig.baseline / z;
      if (std::abs(disparity.at<float>(v, u) - expected) < 0.5) ++close;
    }
  ASSERT_GT(known, 100000);
  EXPECT_GT(static_cast<double>(close) / static_cast<double>(known), 0.95);
  EXPECT_TRUE(fs::is_regular_file(out / "cloud.ply"));
  EXPECT_GT(read_ply(out / "cloud.ply").points_W.size(), 100000u);
}

class CliInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = make_temp_dir(); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(CliInput, MalformedSceneExitsTwoNamingFileLineKeyAndWritesNothing) {
  std::string scene = slurp(kDemo);
  const size_t at = scene.find("\nobjects:");
  ASSERT_NE(at, std::string::npos);
  scene.insert(at + 1, "colour_of_sky: blue\n");
  std::ofstream(dir_ / "bad.yaml") << scene;
  const int line = 1 + static_cast<int>(std::count(scene.begin(), scene.begin() + static_cast<long>(at) + 1, '\n'));
  const Result r = graspcell("run " + (dir_ / "bad.yaml").string() + " --out " + (dir_ / "out").string(), dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find((dir_ / "bad.yaml").string() + ":" + std::to_string(line) + ": colour_of_sky"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
}

TEST_F(CliInput, MissingSceneAndBadOptionsExitTwo) {
  EXPECT_EQ(graspcell("run " + (dir_ / "nope.yaml").string() + " --out " + (dir_ / "o").string(), dir_).status, 2);
  EXPECT_EQ(graspcell("run " + kDemo.string(), dir_).status, 2) << "--out is required";
  EXPECT_EQ(graspcell("fly " + kDemo.string(), dir_).status, 2);
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(CliInput, FromADirectoryWithoutTheFilesExitsTwo) {
  fs::create_directories(dir_ / "empty");
  const Result r = graspcell("plan " + kDemo.string() + " --from " + (dir_ / "empty").string() + " --out " +
                                 (dir_ / "o").string(),
                             dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("settled.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(CliInput, StereoPairOfDifferentSizesExitsTwoAndWritesNothing) {
  cv::Mat left(40, 64, CV_8UC1, cv::Scalar(10)), right(40, 80, CV_8UC1, cv::Scalar(10));
  write_image(dir_ / "l.png", left);
  write_image(dir_ / "r.png", right);
  const Result r = graspcell("stereo --left " + (dir_ / "l.png").string() + " --right " + (dir_ / "r.png").string() +
                                 " --num-disparities 16 --out " + (dir_ / "o").string(),
                             dir_);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("r.png: --right: size 80x40 differs"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o"));
  const Result bad = graspcell("stereo --left " + (dir_ / "l.png").string() + " --right " +
                                   (dir_ / "l.png").string() + " --num-disparities 20 --out " + (dir_ / "o").string(),
                               dir_);
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--num-disparities: 20 is not a positive multiple of 16"), std::string::npos) << bad.err;
}

/// The demo scene with its objects replaced by `objects_yaml` (a YAML list body).
std::string demo_with_objects(const std::string& objects_yaml) {
  std::string scene = slurp(kDemo);
  const size_t begin = scene.find("\nobjects:");
  const size_t end = scene.find("\ngrippers:");
  scene.replace(begin + 1, end - begin, "objects:" + objects_yaml + "\n");
  const size_t grippers = scene.find("grippers: [");
  scene.replace(grippers, std::string("grippers: [").size(), "grippers: [" + (kSource / "scenes").string() + "/");
  return scene;
}

TEST_F(CliInput, EmptySceneIsANormalResultWithNoGrasp) {
  std::ofstream(dir_ / "empty.yaml") << demo_with_objects(" []");
  const Result r = graspcell("run " + (dir_ / "empty.yaml").string() + " --out " + (dir_ / "o").string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no grasp"), std::string::npos) << r.out;
  EXPECT_TRUE(read_json(dir_ / "o/grasps.json")["best"].is_null());
  const json trial = read_json(dir_ / "o/trial.json");
  EXPECT_FALSE(trial["success"].get<bool>());
  EXPECT_EQ(trial["failure"], "no grasp");
}

TEST_F(CliInput, ObjectThatFallsOffThePlatformExitsTwoNamingIt) {
  // The second object is dropped beyond the 0.6 m platform's -y edge.
  std::ofstream(dir_ / "off.yaml") << demo_with_objects(
      "\n  - name: stays\n    shape: {type: box, size: [0.04, 0.04, 0.04]}\n    pose: {position: [0, 0, 0.025]}\n"
      "    mass: 0.1\n  - name: faller\n    shape: {type: box, size: [0.04, 0.04, 0.04]}\n"
      "    pose: {position: [0.05, -0.36, 0.025]}\n    mass: 0.1");
  const Result r = graspcell("run " + (dir_ / "off.yaml").string() + " --out " + (dir_ / "o").string(), dir_);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find((dir_ / "off.yaml").string() + ": objects: settling lost object 'faller' (index 1)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("its centre of mass ended at (0.050, -0.360, "), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "o/trial.json"));
}

TEST_F(CliInput, ObjectTooWideForTheGripperGivesNoGrasp) {
  // A 0.16 m wide drum: every chord through it is wider than the 0.10 m opening.
  std::ofstream(dir_ / "wide.yaml") << demo_with_objects(
      "\n  - shape: {type: cylinder, radius: 0.08, height: 0.05}\n    pose: {position: [0, 0, 0.03]}\n"
      "    mass: 1.0");
  const Result r = graspcell("run " + (dir_ / "wide.yaml").string() + " --out " + (dir_ / "o").string(), dir_);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("no grasp"), std::string::npos) << r.out;
  const json grasps = read_json(dir_ / "o/grasps.json");
  EXPECT_FALSE(grasps["candidates"].empty());
  for (const json& c : grasps["candidates"]) EXPECT_FALSE(c["eliminated"].is_null()) << c.dump();
}

TEST_F(CliInput, FiftyObjectPileRunsEndToEndUnderOneGigabyte) {
  std::mt19937_64 rng(50);
  std::uniform_real_distribution<double> xy(-0.12, 0.12), size(0.02, 0.06), angle(0.0, 3.14);
  std::ostringstream objects;
  for (int i = 0; i < 50; ++i) {
    // Boxes: cylinders on their side roll off the platform, and a settle that
    // loses an object is an error.
    objects << "\n  - shape: {type: box, size: [" << size(rng) << ", " << size(rng) << ", " << size(rng) << "]}";
    // Layers of a 4 x 4 grid 0.105 m apart (about two objects' bounding
    // radii, jittered by 6 mm): the pile does not burst apart at the start.
    const int cell = i % 16;
    objects << "\n    pose: {position: [" << -0.1575 + 0.105 * (cell % 4) + 0.05 * xy(rng) << ", "
            << -0.1575 + 0.105 * (cell / 4) + 0.05 * xy(rng) << ", " << 0.05 + 0.105 * (i / 16) << "], rpy: ["
            << angle(rng) << ", " << angle(rng) << ", " << angle(rng) << "]}\n    mass: 0.1";
  }
  std::ofstream(dir_ / "pile.yaml") << demo_with_objects(objects.str());
  struct rusage usage {};
  const int status =
      testing::spawn_graspcell({"run", (dir_ / "pile.yaml").string(), "--out", (dir_ / "o").string()}, "/dev/null",
                               dir_ / "stderr.txt")
          .wait(&usage);
  EXPECT_EQ(status, 0) << slurp(dir_ / "stderr.txt");
  EXPECT_LT(usage.ru_maxrss, 1024L * 1024L) << "peak RSS in kB";
  EXPECT_TRUE(fs::is_regular_file(dir_ / "o/trial.json"));
}

TEST_F(CliInput, HelpListsEverySubcommand) {
  const Result r = graspcell("--help", dir_);
  EXPECT_EQ(r.status, 0);
  for (const char* sub : {"run", "render", "sense", "plan", "execute", "stereo"})
    EXPECT_NE(r.out.find(sub), std::string::npos) << sub;
}

TEST_F(CliInput, KilledRunsNeverLeaveATornFile) {
  // Kill a run at several points; every output file present must be whole.
  const fs::path out = dir_ / "out";
  for (int delay_ms : {150, 400, 700, 1000, 1500}) {
    testing::Child child =
        testing::spawn_graspcell({"run", kDemo.string(), "--out", out.string()}, "/dev/null", "/dev/null");
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    child.kill(SIGKILL);
    child.wait();
    if (!fs::exists(out)) continue;
    for (const auto& e : fs::directory_iterator(out)) {
      const fs::path p = e.path();
      if (p.filename().string().find(".tmp-") != std::string::npos) continue;  // never renamed: not an output
      const std::string ext = p.extension().string();
      if (ext == ".json") {
        EXPECT_NO_THROW(read_json(p)) << p << " after " << delay_ms << " ms";
      } else if (ext == ".png") {
        EXPECT_NO_THROW(read_image(p)) << p << " after " << delay_ms << " ms";
      } else if (ext == ".pfm") {
        EXPECT_NO_THROW(read_pfm(p)) << p << " after " << delay_ms << " ms";
      } else if (ext == ".ply") {
        EXPECT_NO_THROW(read_ply(p)) << p << " after " << delay_ms << " ms";
      }
    }
  }
}

}  // namespace
}  // namespace graspcell
