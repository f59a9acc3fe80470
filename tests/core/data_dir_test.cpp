/// data_dir(): the override, and the build tree's marker (the install layout
/// is covered by tests/install_test.sh, which needs an installed prefix).
#include "core/data_dir.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace graspcell {
namespace {

namespace fs = std::filesystem;

/// Sets GRASPCELL_DATA_DIR for one test and restores the caller's value.
class DataDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* v = std::getenv("GRASPCELL_DATA_DIR")) saved_ = v;
    unsetenv("GRASPCELL_DATA_DIR");
  }
  void TearDown() override {
    if (saved_.empty())
      unsetenv("GRASPCELL_DATA_DIR");
    else
      setenv("GRASPCELL_DATA_DIR", saved_.c_str(), 1);
  }

 private:
  std::string saved_;
};

TEST_F(DataDirTest, BuildTreeBinaryFindsTheSourceFolder) {
  EXPECT_EQ(data_dir(), fs::path(GRASPCELL_SOURCE_DIR));
}

TEST_F(DataDirTest, EmptyOverrideCountsAsUnset) {
  setenv("GRASPCELL_DATA_DIR", "", 1);
  EXPECT_EQ(data_dir(), fs::path(GRASPCELL_SOURCE_DIR));
}

TEST_F(DataDirTest, OverrideNamingADataFolderWins) {
  const fs::path dir = fs::temp_directory_path() / ("graspcell_data_dir_test_" + std::to_string(getpid()));
  fs::create_directories(dir / "grippers");
  fs::create_directories(dir / "scenes");
  setenv("GRASPCELL_DATA_DIR", dir.c_str(), 1);
  EXPECT_EQ(data_dir(), dir);
  fs::remove_all(dir);
}

TEST_F(DataDirTest, OverrideNamingAnythingElseThrowsWithoutFallingBack) {
  const std::string missing = (fs::temp_directory_path() / "graspcell_no_such_folder").string();
  setenv("GRASPCELL_DATA_DIR", missing.c_str(), 1);
  try {
    data_dir();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()),
              "GRASPCELL_DATA_DIR=" + missing + " is not a graspcell data folder (one holding grippers/ and scenes/)");
  }
  // A folder that exists but holds no grippers/ and scenes/ is not one either.
  setenv("GRASPCELL_DATA_DIR", (fs::path(GRASPCELL_SOURCE_DIR) / "scenes").c_str(), 1);
  EXPECT_THROW(data_dir(), std::runtime_error);
}

}  // namespace
}  // namespace graspcell
