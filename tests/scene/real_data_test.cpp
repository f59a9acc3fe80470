// Real-data checks on the YCB scans in $GRASPCELL_REAL_DATA/ycb (tools/test
// points it at ../shared/data): every scan loads through assimp with its
// documented size, closed, and its convex decompositions (the shipped one
// and decompose_mesh) give positive mass and positive-definite inertia. Skipped,
// saying so, when the directory is absent.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "parsing/load.hpp"
#include "physics/mass_properties.hpp"
#include "shapes/convex.hpp"
#include "shapes/mesh.hpp"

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
    // The shipped decomposition (one piece per connected component) and our
    // own (decompose_mesh) both give a physical body.
    const std::vector<ConvexPiece> shipped = pieces_from_components(hulls);
    const std::vector<ConvexPiece> own = decompose_mesh(mesh);
    EXPECT_GE(shipped.size(), 1u);
    EXPECT_GE(own.size(), 1u);
    EXPECT_LE(own.size(), 16u);
    for (const auto* pieces : {&shipped, &own}) {
      const TriangleMesh solid = pieces_mesh(*pieces);
      const MassProperties mp = mesh_mass_properties(solid, 0.3);
      EXPECT_GT(mp.mass, 0.0);
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(mp.I_Cm_O).eigenvalues().minCoeff(), 0.0);
      // Pieces cover the scan: their volume is within 30 % of the scan's for
      // ours, 60 % for V-HACD's (its hulls of the thin scissors bulge by 48 %).
      const double tolerance = pieces == &own ? 0.3 : 0.6;
      EXPECT_NEAR(mp.volume, mesh_volume(mesh), tolerance * mesh_volume(mesh))
          << pieces->size() << " pieces, " << (pieces == &own ? "decompose_mesh" : "collision_vhacd.obj");
    }
  }
}

TEST(RealDataYcb, ScenesWithYcbMeshesLoadIntoPieces) {
  const char* env = std::getenv("GRASPCELL_REAL_DATA");
  if (env == nullptr || !fs::is_directory(fs::path(env) / "ycb"))
    GTEST_SKIP() << "GRASPCELL_REAL_DATA/ycb not found: YCB real-data check skipped";
  const fs::path ycb = fs::absolute(fs::path(env) / "ycb");
  const fs::path dir = fs::temp_directory_path() / ("graspcell_real_data_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string yaml =
      "platform: {size: [0.6, 0.6]}\n"
      "camera: {width: 64, height: 48, focal_length: 60, baseline: 0.06, pose: {position: [0, 0, 0.7], "
      "quaternion: [1, 0, 0, 0]}}\nobjects:\n";
  for (const Scan& scan : kScans) {
    const fs::path d = ycb / scan.name;
    yaml += "  - shape: {type: mesh, file: " + (d / "textured_simple_reoriented.obj").string() +
            ", collision: " + (d / "collision_vhacd.obj").string() + "}\n    pose: {position: [0, 0, 0.1]}\n"
            "    density: 500\n";
  }
  std::ofstream(dir / "ycb.yaml") << yaml;
  const Scene scene = load_scene(dir / "ycb.yaml");
  fs::remove_all(dir);
  ASSERT_EQ(scene.objects.size(), std::size(kScans));
  for (const ObjectSpec& o : scene.objects) {
    EXPECT_GE(o.shape.pieces.size(), 1u);
    EXPECT_GT(o.mass, 0.0);
  }
}

}  // namespace
}  // namespace graspcell
