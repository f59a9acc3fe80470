// `graspcell generate` end to end: same seed same bytes, bad options exit 2
// and write nothing, the written scene renders.
#include <stdlib.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cli_harness.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;
using testing::run_graspcell;
using testing::slurp;

fs::path fresh_dir() { return testing::make_temp_dir("generate"); }

TEST(GenerateCli, SameSeedSameBytesAndTheSceneRenders) {
  const fs::path dir = fresh_dir();
  const auto a = run_graspcell("generate --seed 9 --objects 4 --bagged 0.25 --out " + (dir / "a.yaml").string(), dir);
  ASSERT_EQ(a.status, 0) << a.err;
  const auto b = run_graspcell("generate --seed 9 --objects 4 --bagged 0.25 --out " + (dir / "b.yaml").string(), dir);
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_EQ(slurp(dir / "a.yaml"), slurp(dir / "b.yaml"));
  EXPECT_NE(slurp(dir / "a.yaml").find("bag: {seed: "), std::string::npos);
  const auto c = run_graspcell("generate --seed 10 --objects 4 --out " + (dir / "c.yaml").string(), dir);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(slurp(dir / "a.yaml"), slurp(dir / "c.yaml"));
  const auto r = run_graspcell("render " + (dir / "c.yaml").string() + " --out " + (dir / "render").string(), dir);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::is_regular_file(dir / "render" / "left.png"));
  fs::remove_all(dir);
}

TEST(GenerateCli, BadOptionsExitTwoAndWriteNothing) {
  const fs::path dir = fresh_dir();
  for (const std::string& bad : {std::string("--objects 0"), std::string("--kinds teapot"),
                                 std::string("--bagged 2"), std::string("--mesh-dir /nonexistent")}) {
    SCOPED_TRACE(bad);
    const auto r = run_graspcell("generate " + bad + " --out " + (dir / "x.yaml").string(), dir);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "x.yaml"));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace graspcell
