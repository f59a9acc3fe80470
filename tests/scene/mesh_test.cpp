// load_mesh over the formats graspcell reads, and the volume / closedness
// helpers, on a cube whose volume is known by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.hpp"
#include "shapes/mesh.hpp"
#include "test_files.hpp"

namespace graspcell {
namespace {

using testing::TempDir;

// Cube of side 0.1 m centred at the origin, vertex i at (bit0, bit1, bit2) * 0.1 - 0.05.
constexpr double kSide = 0.1;
const int kTriangles[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                               {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};

Eigen::Vector3d vertex(int i) {
  const double h = kSide / 2;
  return {i & 1 ? h : -h, i & 2 ? h : -h, i & 4 ? h : -h};
}

std::string xyz(const Eigen::Vector3d& v) {
  return std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z());
}

std::string off_cube() {
  std::string s = "OFF\n8 12 0\n";
  for (int i = 0; i < 8; ++i) s += xyz(vertex(i)) + "\n";
  for (const auto& t : kTriangles) s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

std::string ply_cube() {
  std::string s =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < 8; ++i) s += xyz(vertex(i)) + "\n";
  for (const auto& t : kTriangles) s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

// STL repeats every vertex per facet: the loader must weld them.
std::string stl_cube() {
  std::string s = "solid cube\n";
  for (const auto& t : kTriangles) {
    s += "facet normal 0 0 0\nouter loop\n";
    for (int k = 0; k < 3; ++k) s += "vertex " + xyz(vertex(t[k])) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid cube\n";
}

// COLLADA with a node translation of (1, 2, 3), which must be applied.
std::string dae_cube() {
  std::string positions, indices;
  for (int i = 0; i < 8; ++i) positions += xyz(vertex(i)) + " ";
  for (const auto& t : kTriangles) indices += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="cube" name="cube">
      <mesh>
        <source id="cube-pos">
          <float_array id="cube-pos-array" count="24">)" + positions + R"(</float_array>
          <technique_common>
            <accessor source="#cube-pos-array" count="8" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="cube-vtx"><input semantic="POSITION" source="#cube-pos"/></vertices>
        <triangles count="12">
          <input semantic="VERTEX" source="#cube-vtx" offset="0"/>
          <p>)" + indices + R"(</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="n" name="n"><translate>1 2 3</translate><instance_geometry url="#cube"/></node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)";
}

Eigen::Vector3d centre(const TriangleMesh& mesh) {
  Eigen::Vector3d lo = mesh.vertices.at(0), hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (lo + hi) / 2;
}

struct FormatCase {
  const char* file;
  std::string (*text)();
  Eigen::Vector3d centre;
};

TEST(LoadMesh, EveryFormatGivesTheSameClosedCube) {
  TempDir dir;
  const FormatCase cases[] = {{"cube.obj", [] { return testing::cube_obj(kSide); }, {0, 0, 0}},
                              {"cube.off", off_cube, {0, 0, 0}},
                              {"cube.ply", ply_cube, {0, 0, 0}},
                              {"cube.stl", stl_cube, {0, 0, 0}},
                              {"cube.dae", dae_cube, {1, 2, 3}}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const TriangleMesh mesh = load_mesh(dir.write(c.file, c.text()), 1.0);
    EXPECT_EQ(mesh.vertices.size(), 8u);
    EXPECT_EQ(mesh.triangles.size(), 12u);
    EXPECT_EQ(mesh_open_edges(mesh), 0);
    // 0.1^3 m^3, positive: outward winding kept. Tolerance: assimp stores
    // float32 vertices (relative error ~1e-7 each, ~3e-7 on a volume).
    EXPECT_NEAR(mesh_volume(mesh), 1e-3, 1e-3 * 1e-5);
    EXPECT_LT((centre(mesh) - c.centre).norm(), 1e-6);
  }
}

TEST(LoadMesh, ScaleMultipliesVertices) {
  TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write("cube.obj", testing::cube_obj(kSide)), 0.5);
  EXPECT_NEAR(mesh_volume(mesh), 1e-3 * 0.125, 1e-3 * 0.125 * 1e-5);  // float32 vertices
  for (const auto& v : mesh.vertices) EXPECT_NEAR(v.cwiseAbs().maxCoeff(), 0.025, 1e-9);
}

TEST(MeshTopology, OpenCubeHasFourBoundaryEdges) {
  TempDir dir;
  const TriangleMesh mesh = load_mesh(dir.write("open.obj", testing::cube_obj(kSide, true)), 1.0);
  EXPECT_EQ(mesh.triangles.size(), 10u);
  EXPECT_EQ(mesh_open_edges(mesh), 4);  // the rim of the missing face
}

TEST(MeshVolume, TetrahedronAndReversedWinding) {
  TriangleMesh tet;
  tet.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_NEAR(mesh_volume(tet), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(mesh_open_edges(tet), 0);
  for (auto& t : tet.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(mesh_volume(tet), -1.0 / 6.0, 1e-15);
  ShapeSpec shape;
  shape.kind = ShapeKind::Mesh;
  shape.mesh = tet;
  EXPECT_NEAR(shape_volume(shape), 1.0 / 6.0, 1e-15);
}

TEST(MeshTopology, EdgeSharedByThreeTrianglesIsNonManifold) {
  TriangleMesh fin;
  fin.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  fin.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 1, 4}};
  // Edge 0-1 is used 3 times; the six rim edges once each.
  EXPECT_EQ(mesh_open_edges(fin), 7);
}

}  // namespace
}  // namespace graspcell

namespace graspcell {
namespace {

// Fuzzing regressions: inputs that once crashed the loaders.
TEST(LoadMeshFuzzRegression, OffFaceIndexOutOfRangeIsAnInputError) {
  // fuzz_mesh_off: a face naming vertex 30 of 4 made assimp abort in post-processing.
  testing::TempDir dir;
  const std::string off = "OFF\n4 4 6\n0 0 0\n0.05 0 0\n0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 30 2 11 2 3\n";
  EXPECT_THROW(load_mesh(dir.write("crash.off", off), 1.0), InputError);
  // fuzz_mesh_off: one vertex, faces naming vertices 1..3, and garbage; assimp
  // crashed re-reading it unvalidated to look for faces.
  const std::string garbled = "OFF\n1 2 6\n0 0 0\n0>05 0 0\n0 0.05 0\n0 0 0$mat.shadingm 0 1 3\n3 0 3 2\n3 1 2 3\n";
  EXPECT_THROW(load_mesh(dir.write("crash2.off", garbled), 1.0), InputError);
}

TEST(LoadMeshFuzzRegression, DeclaredCountsBeyondTheFileAreRejectedBeforeAllocating) {
  // fuzz_mesh_off: a tiny OFF declaring a billion vertices made assimp allocate them.
  testing::TempDir dir;
  try {
    load_mesh(dir.write("bomb.off", "OFF\n1000000000 1 0\n0 0 0\n3 0 0 0\n"), 1.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("over the limit"), std::string::npos) << e.what();
  }
  // fuzz_mesh_off: counts glued to the keyword, "OFF888...8", read by assimp as
  // a 95-digit vertex count.
  EXPECT_THROW(load_mesh(dir.write("glued.off", "OFF" + std::string(95, '8') + "\n4 4 6\n0 0 0\n0.05 0 0\n"
                                                "0 0.05 0\n0 0 0.05\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"),
                         1.0),
               InputError);
  try {
    load_mesh(dir.write("short.ply", "ply\nformat ascii 1.0\nelement vertex 100000\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n0 0 0\n"),
              1.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(e.message().find("truncated"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace graspcell
