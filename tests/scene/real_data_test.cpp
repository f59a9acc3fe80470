// Real-data checks on the YCB scans in $GRASPCELL_REAL_DATA/ycb (tools/test
// points it at ../shared/data): every scan loads through assimp with its
// documented size, closed, and its convex decomposition loads too. Skipped,
// saying so, when the directory is absent.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "scene/load.hpp"

namespace graspcell {
namespace {
namespace fs = std::filesystem;

struct Scan {
  const char* name;
  Eigen::Vector3d size_cm;  ///< from the data set's README table
};

const Scan kScans[] = {
    {"YcbTomatoSoupCan", {6.8, 6.8, 10.2}}, {"YcbPottedMeatCan", {10.1, 9.0, 8.4}},
    {"YcbGelatinBox", {7.2, 6.7, 8.9}},     {"YcbFoamBrick", {7.5, 9.0, 5.4}},
    {"YcbMasterChefCan", {10.2, 10.2, 14.0}}, {"YcbMustardBottle", {9.6, 5.8, 19.2}},
    {"YcbBanana", {19.6, 7.9, 3.8}},        {"YcbPowerDrill", {16.3, 12.3, 18.7}},
    {"YcbScissors", {20.4, 8.7, 2.0}},
};

TEST(RealDataYcb, ScansLoadWithTheirDocumentedSizeClosedAndWithTheirDecomposition) {
  const char* env = std::getenv("GRASPCELL_REAL_DATA");
  if (env == nullptr || !fs::is_directory(fs::path(env) / "ycb"))
    GTEST_SKIP() << "GRASPCELL_REAL_DATA/ycb not found: YCB real-data check skipped";
  const fs::path ycb = fs::path(env) / "ycb";
  for (const Scan& scan : kScans) {
    SCOPED_TRACE(scan.name);
    const TriangleMesh mesh = load_mesh(ycb / scan.name / "textured_simple_reoriented.obj", 1.0);
    EXPECT_EQ(mesh.triangles.size(), 15728u);  // the README's count
    Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
    for (const auto& v : mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    // The table rounds to 1 mm; 1.5 mm allows for that rounding.
    EXPECT_LT(((hi - lo) * 100.0 - scan.size_cm).cwiseAbs().maxCoeff(), 0.15) << (hi - lo).transpose();
    EXPECT_EQ(mesh_open_edges(mesh), 0) << "the README calls the scans watertight";
    EXPECT_GT(mesh_volume(mesh), 0.0);
    const TriangleMesh hulls = load_mesh(ycb / scan.name / "collision_vhacd.obj", 1.0);
    EXPECT_GT(hulls.triangles.size(), 0u);
  }
}

}  // namespace
}  // namespace graspcell
