#include "io/io.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>

#include <gtest/gtest.h>

#include "core/errors.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;

class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char pattern[] = "/tmp/graspcell_io_XXXXXX";
    ASSERT_NE(::mkdtemp(pattern), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }
  /// Files in dir_ other than `keep` (temporary leftovers).
  int file_count() const {
    int n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++n;
    return n;
  }
  fs::path dir_;
};

TEST_F(IoTest, PfmRoundTripKeepsValuesOrientationAndInfinity) {
  cv::Mat image(3, 4, CV_32FC1);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) image.at<float>(r, c) = static_cast<float>(10 * r + c) + 0.25f;
  image.at<float>(0, 1) = std::numeric_limits<float>::infinity();
  write_pfm(dir_ / "d.pfm", image);
  const cv::Mat back = read_pfm(dir_ / "d.pfm");
  ASSERT_EQ(back.size(), image.size());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_EQ(back.at<float>(r, c), image.at<float>(r, c)) << r << "," << c;
  // Middlebury rows run bottom to top: the first stored row is the image's last.
  std::ifstream in(dir_ / "d.pfm", std::ios::binary);
  std::string header(std::string("Pf\n4 3\n-1\n").size(), '\0');
  in.read(header.data(), static_cast<std::streamsize>(header.size()));
  EXPECT_EQ(header, "Pf\n4 3\n-1\n");
  float first;
  in.read(reinterpret_cast<char*>(&first), 4);
  EXPECT_EQ(first, 20.25f);
  EXPECT_EQ(file_count(), 1) << "no temporary file left behind";
}

TEST_F(IoTest, TruncatedPfmIsAnInputErrorNamingTheFile) {
  std::ofstream(dir_ / "t.pfm", std::ios::binary) << "Pf\n4 3\n-1\n" << std::string(20, '\0');
  try {
    read_pfm(dir_ / "t.pfm");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), dir_ / "t.pfm");
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "g.pfm", std::ios::binary) << "P6\n";
  EXPECT_THROW(read_pfm(dir_ / "g.pfm"), InputError);
  EXPECT_THROW(read_pfm(dir_ / "missing.pfm"), InputError);
}

TEST_F(IoTest, PlyRoundTripWithColours) {
  PointCloud cloud;
  cloud.points_W = {{0.1f, -0.2f, 0.3f}, {1.5f, 2.5f, -3.5f}};
  cloud.rgb = {{1, 2, 3}, {250, 128, 0}};
  write_ply(dir_ / "c.ply", cloud);
  const PointCloud back = read_ply(dir_ / "c.ply");
  ASSERT_EQ(back.points_W.size(), 2u);
  ASSERT_EQ(back.rgb.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.points_W[i], cloud.points_W[i]);
    EXPECT_EQ(back.rgb[i], cloud.rgb[i]);
  }
}

TEST_F(IoTest, AsciiPlyWithDoublesIsRead) {
  std::ofstream(dir_ / "a.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\n"
                                   "property double y\nproperty double z\nend_header\n1 2 3\n-1 0.5 7\n";
  const PointCloud back = read_ply(dir_ / "a.ply");
  ASSERT_EQ(back.points_W.size(), 2u);
  EXPECT_FLOAT_EQ(back.points_W[1].y(), 0.5f);
  EXPECT_TRUE(back.rgb.empty());
}

TEST_F(IoTest, PcdAsciiAndBinaryAreReadSkippingOtherFieldsAndNaNs) {
  const std::string header = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F U\n"
                             "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n";
  std::ofstream(dir_ / "a.pcd") << header << "DATA ascii\n1 2 3 255\nnan nan nan 0\n-1 0.5 7 9\n";
  const PointCloud ascii = read_pcd(dir_ / "a.pcd");
  ASSERT_EQ(ascii.points_W.size(), 2u);  // the NaN point (an organised cloud's hole) is dropped
  EXPECT_FLOAT_EQ(ascii.points_W[1].x(), -1.0f);
  EXPECT_FLOAT_EQ(ascii.points_W[1].z(), 7.0f);
  {
    std::ofstream out(dir_ / "b.pcd", std::ios::binary);
    out << header << "DATA binary\n";
    const float points[3][3] = {{1, 2, 3}, {4, 5, 6}, {-1, 0.5f, 7}};
    for (const auto& p : points) {
      const std::uint32_t rgb = 0x00ff00;
      out.write(reinterpret_cast<const char*>(p), sizeof(p));
      out.write(reinterpret_cast<const char*>(&rgb), sizeof(rgb));
    }
  }
  const PointCloud binary = read_pcd(dir_ / "b.pcd");
  ASSERT_EQ(binary.points_W.size(), 3u);
  EXPECT_FLOAT_EQ(binary.points_W[1].y(), 5.0f);
  EXPECT_FLOAT_EQ(binary.points_W[2].y(), 0.5f);
  std::ofstream(dir_ / "c.pcd") << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nPOINTS 2\n"
                                   "DATA binary_compressed\n";
  EXPECT_THROW(read_pcd(dir_ / "c.pcd"), InputError);
  std::ofstream(dir_ / "d.pcd", std::ios::binary) << header << "DATA binary\nabc";
  EXPECT_THROW(read_pcd(dir_ / "d.pcd"), InputError);
}

TEST_F(IoTest, MalformedPlyIsAnInputError) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"no_magic.ply", "plx\n"},
      {"no_end.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"},
      {"big_endian.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 0\nend_header\n"},
      {"no_z.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n"},
      {"short.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\nabc"},
      {"nan.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                  "property float z\nend_header\nnan 0 0\n"},
  };
  for (const auto& [name, text] : cases) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    EXPECT_THROW(read_ply(dir_ / name), InputError) << name;
  }
}

/// A rig with distinct, non-round values in every field.
CameraRig sample_rig() {
  CameraRig rig;
  rig.width = 320;
  rig.height = 200;
  rig.fx = 410.5;
  rig.fy = 411.5;
  rig.cx = 160.25;
  rig.cy = 99.75;
  rig.baseline = 0.075;
  rig.X_WL = make_pose({0.1, -0.2, 0.9}, {1, 0, 0, 0});
  return rig;
}

TEST_F(IoTest, CameraRoundTripThroughOpenCvFileStorage) {
  const CameraRig rig = sample_rig();
  write_camera(dir_ / "camera.yaml", rig);
  const CameraRig back = read_camera(dir_ / "camera.yaml");
  EXPECT_EQ(back.width, 320);
  EXPECT_EQ(back.height, 200);
  EXPECT_DOUBLE_EQ(back.fx, 410.5);
  EXPECT_DOUBLE_EQ(back.cy, 99.75);
  EXPECT_DOUBLE_EQ(back.baseline, 0.075);
  EXPECT_TRUE(back.X_WL.isApprox(rig.X_WL, 1e-12));
  // The right projection matrix carries -fx * baseline, as cv::stereoRectify writes it.
  cv::FileStorage fs_in((dir_ / "camera.yaml").string(), cv::FileStorage::READ);
  cv::Mat P2;
  fs_in["projection_right"] >> P2;
  EXPECT_DOUBLE_EQ(P2.at<double>(0, 3), -410.5 * 0.075);
}

TEST_F(IoTest, CameraFromTextIsTheCameraFromItsFile) {
  const CameraRig rig = sample_rig();
  write_camera(dir_ / "camera.yaml", rig);
  std::ifstream in(dir_ / "camera.yaml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const CameraRig from_file = read_camera(dir_ / "camera.yaml");
  const CameraRig from_text = parse_camera(text, "posted.yaml");
  EXPECT_EQ(from_text.width, from_file.width);
  EXPECT_EQ(from_text.height, from_file.height);
  EXPECT_EQ(from_text.fx, from_file.fx);
  EXPECT_EQ(from_text.cy, from_file.cy);
  EXPECT_EQ(from_text.baseline, from_file.baseline);
  EXPECT_TRUE(from_text.X_WL.isApprox(from_file.X_WL, 0.0));
  for (const std::string& bad : {std::string(), std::string("not: [a camera"), std::string("%YAML:1.0\nimage_width: 3\n"),
                                 text.substr(0, text.find("baseline"))}) {
    try {
      parse_camera(bad, "posted.yaml");
      ADD_FAILURE() << "taken: " << bad;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), fs::path("posted.yaml")) << bad;
    }
  }
}

TEST_F(IoTest, FailedWriteLeavesThePreviousFileAndNoTemporary) {
  write_text(dir_ / "out.json", "old\n");
  EXPECT_THROW(write_atomically(dir_ / "out.json",
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw std::runtime_error("killed mid-write");
                                }),
               std::runtime_error);
  std::ifstream in(dir_ / "out.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "old\n");
  EXPECT_EQ(file_count(), 1);
}

TEST_F(IoTest, JsonSyntaxErrorNamesTheLine) {
  std::ofstream(dir_ / "bad.json") << "{\n  \"a\": 1,\n  \"b\": ]\n}\n";
  try {
    read_json(dir_ / "bad.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
  }
}

}  // namespace
}  // namespace graspcell

namespace graspcell {
namespace {

// fuzz_pfm: width * height overflowed a long before the size check.
TEST_F(IoTest, PfmWithHugeDimensionsIsAnInputError) {
  std::ofstream(dir_ / "huge.pfm", std::ios::binary) << "Pf\n9223372036854775807 9223372036854775807\n-1\n";
  EXPECT_THROW(read_pfm(dir_ / "huge.pfm"), InputError);
  std::ofstream(dir_ / "wide.pfm", std::ios::binary) << "Pf\n5000000 5000000\n-1\n";
  EXPECT_THROW(read_pfm(dir_ / "wide.pfm"), InputError);
}

}  // namespace
}  // namespace graspcell
