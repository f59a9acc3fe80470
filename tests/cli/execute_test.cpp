// `graspcell execute SCENE --grasps FILE`: the grasp-file reader and the
// batch of lift trials, end to end on real files.
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "core/errors.hpp"
#include "io/grasp_file.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kSource = GRASPCELL_SOURCE_DIR;
const fs::path kDemo = kSource / "scenes/demo.yaml";
const fs::path kDemoGrasps = kSource / "scenes/examples/demo_grasps.csv";

using testing::slurp;

/// A temporary directory, removed with its contents on destruction.
class TempDir {
 public:
  TempDir() {
    char pattern[] = "/tmp/graspcell_execute_XXXXXX";
    if (::mkdtemp(pattern) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name, std::ios::binary) << text;
    return path_ / name;
  }

 private:
  fs::path path_;
};

/// Runs graspcell with `args`; returns the exit status, stderr in `err`.
int graspcell(const std::string& args, const fs::path& dir, std::string* err = nullptr) {
  const testing::Result r = testing::run_graspcell(args, dir);
  if (err != nullptr) *err = r.err;
  return r.status;
}

std::vector<json> rows(const fs::path& file) {
  std::vector<json> out;
  std::istringstream in(slurp(file));
  for (std::string line; std::getline(in, line);) out.push_back(json::parse(line));
  return out;
}

/// InputError's file, line and key of reading `text` as a CSV.
InputError csv_error(const TempDir& dir, const std::string& text) {
  try {
    read_grasp_file(dir.write("bad.csv", text), "g", std::nullopt);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no InputError for:\n" << text;
  return InputError("", 0, "", "");
}

TEST(GraspFile, AxesAndQuaternionFormsGiveTheSamePose) {
  TempDir dir;
  // A tilted grasp: approach a, closing b (not orthogonal to a, so its
  // a-component is removed).
  const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.2, -1.0).normalized();
  const Eigen::Vector3d b(0.1, 1.0, 0.2);
  const auto axes = read_grasp_file(
      dir.write("a.csv", "px,py,pz,ax,ay,az,bx,by,bz,width\n0.1,0.2,0.3," + std::to_string(a.x()) + "," +
                             std::to_string(a.y()) + "," + std::to_string(a.z()) + ",0.1,1.0,0.2,0.05\n"),
      "two_one_flat", std::nullopt);
  ASSERT_EQ(axes.size(), 1u);
  const Eigen::Matrix3d R = axes[0].X_WG.linear();
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((R.col(2) - a).norm(), 0.0, 1e-6);                        // z_G = a
  EXPECT_NEAR(R.col(1).dot(R.col(2)), 0.0, 1e-12);                       // y_G orthogonal to z_G
  EXPECT_GT(R.col(1).dot(b), 0.0);                                       // ... on b's side
  EXPECT_NEAR((R.col(0) - R.col(1).cross(R.col(2))).norm(), 0.0, 1e-12); // x_G = y_G x z_G
  EXPECT_EQ(axes[0].gripper, "two_one_flat");  // the default
  EXPECT_EQ(axes[0].line, 2);
  EXPECT_EQ(axes[0].width, 0.05);

  const Eigen::Quaterniond q(R);
  std::ostringstream quat;
  quat.precision(17);
  quat << "gripper,px,py,pz,qx,qy,qz,qw,width\nmine,0.1,0.2,0.3," << q.x() << "," << q.y() << "," << q.z() << ","
       << q.w() << ",0.05\n";
  const auto quaternion = read_grasp_file(dir.write("q.csv", quat.str()), "two_one_flat", std::nullopt);
  ASSERT_EQ(quaternion.size(), 1u);
  EXPECT_EQ(quaternion[0].gripper, "mine");
  EXPECT_NEAR((quaternion[0].X_WG.matrix() - axes[0].X_WG.matrix()).norm(), 0.0, 1e-12);
}

TEST(GraspFile, BadCsvNamesLineAndColumn) {
  TempDir dir;
  const std::string header = "px,py,pz,ax,ay,az,bx,by,bz,width\n";
  InputError e = csv_error(dir, header + "0,0,0,0,0,-1,0,1,0,0.05\n0,0,zero,0,0,-1,0,1,0,0.05\n");
  EXPECT_EQ(e.line(), 3);
  EXPECT_EQ(e.key(), "pz");
  EXPECT_EQ(e.file(), dir.path() / "bad.csv");
  e = csv_error(dir, header + "0,0,0,0,0,-1,0,0,2,0.05\n");  // closing parallel to approach
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.key(), "bx");
  e = csv_error(dir, header + "0,0,0,0,0,0,0,1,0,0.05\n");  // zero approach
  EXPECT_EQ(e.key(), "ax");
  e = csv_error(dir, header + "0,0,0,0,0,-1,0,1,0\n");  // a field short
  EXPECT_EQ(e.line(), 2);
  e = csv_error(dir, header + "0,0,0,0,0,-1,0,1,0,-0.01\n");
  EXPECT_EQ(e.key(), "width");
  e = csv_error(dir, "px,py,pz,qx,qy,qz,qw,ax,ay,az,bx,by,bz,width\n");  // both orientation forms
  EXPECT_EQ(e.line(), 1);
  e = csv_error(dir, "px,py,pz,qx,qy,qz,qw,wdth\n");
  EXPECT_EQ(e.key(), "wdth");
  e = csv_error(dir, "px,py,qx,qy,qz,qw,width\n");
  EXPECT_EQ(e.key(), "pz");
  e = csv_error(dir, "# only a comment\n");
  EXPECT_NE(std::string(e.what()).find("header"), std::string::npos);
}

TEST(Execute, DemoGraspsLiftTheBoxAndMissTheAir) {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  std::string err;
  ASSERT_EQ(graspcell("execute " + kDemo.string() + " --grasps " + kDemoGrasps.string() + " --out " + out.string(),
                      dir.path(), &err),
            0)
      << err;
  const std::vector<json> r = rows(out / "trials.jsonl");
  ASSERT_EQ(r.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r[i]["index"], i);
    EXPECT_EQ(r[i]["gripper"], "two_one_flat");
    EXPECT_EQ(r[i]["width"], 0.06);
    for (const char* key : {"pose", "success", "failure", "object", "lift_height", "slip_mm", "tilt_deg",
                            "min_contacts", "disturbance_mm", "score", "sim_s", "wall_ms"}) {
      EXPECT_TRUE(r[i].contains(key)) << key;
    }
  }
  EXPECT_EQ(r[0]["success"], true);
  EXPECT_EQ(r[0]["object"], 0);
  EXPECT_LT(r[0]["slip_mm"].get<double>(), 2.0);
  EXPECT_EQ(r[1]["success"], false);
  EXPECT_EQ(r[1]["failure"], "missed");
  // The approach + closing row (0, 0, -1), (0, 1, 0) is the quaternion [0, 1, 0, 0].
  const json q = r[0]["pose"]["orientation"];
  EXPECT_NEAR(std::abs(q[1].get<double>()), 1.0, 1e-12);
  EXPECT_TRUE(fs::is_regular_file(out / "settled.json"));
}

TEST(Execute, RowsAreIdenticalForOneAndTwoJobsAndForBothOrientationForms) {
  TempDir dir;
  // Three grasps on the demo box (centred, off-centre, rotated 90 deg about
  // z_W with the wider opening) and one on the cylinder, in both forms.
  const std::string axes =
      "px,py,pz,ax,ay,az,bx,by,bz,width\n"
      "-0.1,0.05,0.04,0,0,-1,0,1,0,0.06\n"
      "-0.115,0.05,0.04,0,0,-1,0,1,0,0.06\n"
      "-0.1,0.05,0.04,0,0,-1,1,0,0,0.08\n"
      "0.1,-0.05,0.07,0,0,-1,0,1,0,0.08\n";
  // Frame G of each: columns x_G = y_G x z_G, y_G = b, z_G = a.
  const std::string quaternions =
      "px,py,pz,qx,qy,qz,qw,width\n"
      "-0.1,0.05,0.04,0,1,0,0,0.06\n"
      "-0.115,0.05,0.04,0,1,0,0,0.06\n"
      "-0.1,0.05,0.04,0.7071067811865476,0.7071067811865476,0,0,0.08\n"
      "0.1,-0.05,0.07,0,1,0,0,0.08\n";
  const fs::path a = dir.write("axes.csv", axes);
  const fs::path q = dir.write("quaternions.csv", quaternions);
  const std::string scene = "execute " + kDemo.string() + " --no-timing --grasps ";
  std::string err;
  ASSERT_EQ(graspcell(scene + a.string() + " --jobs 1 --out " + (dir.path() / "j1").string(), dir.path(), &err), 0)
      << err;
  ASSERT_EQ(graspcell(scene + a.string() + " --jobs 2 --out " + (dir.path() / "j2").string(), dir.path(), &err), 0)
      << err;
  ASSERT_EQ(graspcell(scene + q.string() + " --jobs 2 --from " + (dir.path() / "j1").string() + " --out " +
                          (dir.path() / "q").string(),
                      dir.path(), &err),
            0)
      << err;
  const std::string j1 = slurp(dir.path() / "j1/trials.jsonl");
  EXPECT_EQ(j1, slurp(dir.path() / "j2/trials.jsonl"));
  EXPECT_EQ(j1.find("wall_ms"), std::string::npos);
  const std::vector<json> ra = rows(dir.path() / "j1/trials.jsonl");
  const std::vector<json> rq = rows(dir.path() / "q/trials.jsonl");
  ASSERT_EQ(ra.size(), 4u);
  ASSERT_EQ(rq.size(), 4u);
  for (std::size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i]["success"], true) << i << ": " << ra[i].dump();
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(ra[i]["pose"]["orientation"][k].get<double>(), rq[i]["pose"]["orientation"][k].get<double>(), 1e-12);
    }
    EXPECT_EQ(ra[i]["failure"], rq[i]["failure"]);
    EXPECT_EQ(ra[i]["object"], rq[i]["object"]);
    // The 90 deg row's two forms differ in the last bits of the rotation, so
    // the trajectories may differ by round-off; the others are bit-identical.
    EXPECT_NEAR(ra[i]["slip_mm"].get<double>(), rq[i]["slip_mm"].get<double>(), 0.05);
    EXPECT_NEAR(ra[i]["lift_height"].get<double>(), rq[i]["lift_height"].get<double>(), 1e-4);
  }
  EXPECT_EQ(ra[0].dump(), rq[0].dump());
}

TEST(Execute, BadGraspFileIsExitTwoAndWritesNothing) {
  TempDir dir;
  const fs::path bad = dir.write("bad.csv", "px,py,pz,ax,ay,az,bx,by,bz,width\n-0.1,0.05,0.04,0,0,-1,0,1,0,0.5\n");
  const fs::path out = dir.path() / "out";
  std::string err;
  EXPECT_EQ(graspcell("execute " + kDemo.string() + " --grasps " + bad.string() + " --out " + out.string(),
                      dir.path(), &err),
            2);
  EXPECT_NE(err.find("bad.csv:2: width"), std::string::npos) << err;  // opening beyond the gripper's 0.1 m
  EXPECT_FALSE(fs::exists(out));
  const fs::path unknown = dir.write("g.csv", "gripper,px,py,pz,qx,qy,qz,qw,width\nnope,0,0,0.04,0,1,0,0,0.06\n");
  EXPECT_EQ(graspcell("execute " + kDemo.string() + " --grasps " + unknown.string() + " --out " + out.string(),
                      dir.path(), &err),
            2);
  EXPECT_NE(err.find("g.csv:2: gripper"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace graspcell
