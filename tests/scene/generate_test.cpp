// Scene generation (scenegen/generate.hpp): deterministic bytes, loadable
// scenes, objects apart that stay apart after settling, piles that touch.
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>
#include <btBulletCollisionCommon.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/errors.hpp"
#include "parsing/load.hpp"
#include "physics/physics.hpp"
#include "scenegen/generate.hpp"
#include "test_files.hpp"

namespace graspcell {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Convex pieces (frame O) of any shape, primitives as corner points.
std::vector<std::vector<Eigen::Vector3d>> convex_parts(const ShapeSpec& s) {
  std::vector<std::vector<Eigen::Vector3d>> parts;
  if (s.kind == ShapeKind::Box) {
    parts.emplace_back();
    for (int i = 0; i < 8; ++i)
      parts.back().emplace_back((i & 1 ? 0.5 : -0.5) * s.size.x(), (i & 2 ? 0.5 : -0.5) * s.size.y(),
                                (i & 4 ? 0.5 : -0.5) * s.size.z());
  } else if (s.kind == ShapeKind::Cylinder) {
    parts.emplace_back();
    for (int k = 0; k < 64; ++k) {
      for (const double z : {-s.height / 2, s.height / 2})
        parts.back().emplace_back(s.radius * std::cos(2 * kPi * k / 64), s.radius * std::sin(2 * kPi * k / 64), z);
    }
  } else {
    for (const ConvexPiece& p : s.pieces) parts.push_back(p.points);
  }
  return parts;
}

btTransform bt(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()),
                     btVector3(X.translation().x(), X.translation().y(), X.translation().z()));
}

/// Smallest distance between two objects at their poses (m, < 0 if they
/// overlap), by GJK over their convex parts.
double distance(const ObjectSpec& a, const Eigen::Isometry3d& X_WA, const ObjectSpec& b,
                const Eigen::Isometry3d& X_WB) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& pa : convex_parts(a.shape)) {
    btConvexHullShape ha;
    for (const auto& p : pa) ha.addPoint(btVector3(p.x(), p.y(), p.z()), false);
    ha.recalcLocalAabb();
    ha.setMargin(0);
    for (const auto& pb : convex_parts(b.shape)) {
      btConvexHullShape hb;
      for (const auto& p : pb) hb.addPoint(btVector3(p.x(), p.y(), p.z()), false);
      hb.recalcLocalAabb();
      hb.setMargin(0);
      btVoronoiSimplexSolver simplex;
      btGjkEpaPenetrationDepthSolver epa;
      btGjkPairDetector gjk(&ha, &hb, &simplex, &epa);
      btDiscreteCollisionDetectorInterface::ClosestPointInput input;
      input.m_transformA = bt(X_WA);
      input.m_transformB = bt(X_WB);
      btPointCollector out;
      gjk.getClosestPoints(input, out, nullptr);
      if (out.m_hasResult) best = std::min(best, static_cast<double>(out.m_distance));
    }
  }
  return best;
}

Scene load_generated(const GenerateOptions& o, const testing::TempDir& dir, const std::string& name) {
  return load_scene(dir.write(name, generate_scene_yaml(o)));
}

TEST(Generate, SameSeedSameBytesOtherSeedOtherBytes) {
  GenerateOptions o;
  o.seed = 42;
  o.objects = 6;
  const std::string a = generate_scene_yaml(o), b = generate_scene_yaml(o);
  EXPECT_EQ(a, b);
  o.seed = 43;
  EXPECT_NE(generate_scene_yaml(o), a);
  o.pile = true;
  EXPECT_EQ(generate_scene_yaml(o), generate_scene_yaml(o));
}

TEST(Generate, EveryGeneratedSceneLoadsWithItsObjectsKindsAndBags) {
  const testing::TempDir dir;
  for (const bool pile : {false, true}) {
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      GenerateOptions o;
      o.seed = seed;
      o.objects = 5;
      o.pile = pile;
      o.bagged_fraction = 0.4;
      SCOPED_TRACE("seed " + std::to_string(seed) + (pile ? " pile" : ""));
      const Scene s = load_generated(o, dir, "s.yaml");
      ASSERT_EQ(s.objects.size(), 5u);
      EXPECT_EQ(s.grippers.size(), 3u);
      EXPECT_EQ(s.seed, seed);
      int bagged = 0;
      for (const ObjectSpec& ob : s.objects) {
        bagged += ob.bag ? 1 : 0;
        EXPECT_GT(ob.mass, 0.0);
        EXPECT_NE(std::find(generator_kinds().begin(), generator_kinds().end(), ob.shape.generator),
                  generator_kinds().end());
      }
      EXPECT_EQ(bagged, 2);
    }
  }
  GenerateOptions only;
  only.objects = 4;
  only.kinds = {"tube", "l_bracket"};
  for (const ObjectSpec& ob : load_generated(only, dir, "k.yaml").objects)
    EXPECT_TRUE(ob.shape.generator == "tube" || ob.shape.generator == "l_bracket") << ob.shape.generator;
}

// scale and thin_fraction: drawn only when asked for (the defaults keep every
// draw), scaled boxes stay within the scaled ranges, thin ones are plates.
TEST(Generate, ScaledAndThinPartsAreDrawnOnlyWhenAskedFor) {
  const testing::TempDir dir;
  GenerateOptions o;
  o.seed = 7;
  o.objects = 4;
  o.kinds = {"box"};
  const std::string plain = generate_scene_yaml(o);
  o.scale_min = o.scale_max = 1.0;
  o.thin_fraction = 0.0;
  EXPECT_EQ(generate_scene_yaml(o), plain);
  o.scale_min = 0.4;
  o.scale_max = 0.5;
  o.thin_fraction = 1.0;
  const std::string text = generate_scene_yaml(o);
  EXPECT_NE(text, plain);
  EXPECT_NE(text.find("--scale 0.4,0.5 --thin 1.0"), std::string::npos) << text.substr(0, 200);
  for (const ObjectSpec& ob : load_generated(o, dir, "thin.yaml").objects) {
    ASSERT_EQ(ob.shape.kind, ShapeKind::Box);
    // Plates: 2-6 mm thick; 30-60 x 30-90 mm across; all x 0.4 .. 0.5 (and rounded to 10 um).
    EXPECT_GE(ob.shape.size.z(), 0.4 * 0.002 - 1e-5);
    EXPECT_LE(ob.shape.size.z(), 0.5 * 0.006 + 1e-5);
    EXPECT_GE(ob.shape.size.x(), 0.4 * 0.03 - 1e-5);
    EXPECT_LE(ob.shape.size.y(), 0.5 * 0.09 + 1e-5);
  }
  GenerateOptions hollow;
  hollow.objects = 3;
  hollow.kinds = {"tube", "shattered_cylinder"};
  hollow.thin_fraction = 1.0;
  const std::string walls = generate_scene_yaml(hollow);
  EXPECT_EQ(walls.find("wall: 0.0,"), std::string::npos) << "a thin shattered cylinder is hollow";
}

// --projector writes the default projector, which loads at half the baseline
// with a seed of its own; the objects are the passive scene's.
TEST(Generate, ProjectorOptionWritesTheDefaultProjector) {
  const testing::TempDir dir;
  GenerateOptions o;
  o.seed = 5;
  o.objects = 3;
  const Scene passive = load_generated(o, dir, "passive.yaml");
  EXPECT_FALSE(passive.projector.has_value());
  o.projector = true;
  const Scene active = load_generated(o, dir, "active.yaml");
  ASSERT_TRUE(active.projector.has_value());
  EXPECT_FALSE(active.projector->offset.has_value());
  EXPECT_DOUBLE_EQ(active.projector->offset_in(active.rig).x(), 0.5 * active.rig.baseline);
  EXPECT_DOUBLE_EQ(active.projector->offset_in(active.rig).y(), 0.0);
  EXPECT_DOUBLE_EQ(active.projector->dot_pitch, Projector{}.dot_pitch);
  EXPECT_NE(active.projector->seed, 0u);
  ASSERT_EQ(active.objects.size(), passive.objects.size());
  for (std::size_t i = 0; i < active.objects.size(); ++i) {
    EXPECT_TRUE(active.objects[i].X_WO.isApprox(passive.objects[i].X_WO));
    EXPECT_EQ(active.objects[i].texture.seed, passive.objects[i].texture.seed);
  }
}

// The rig options set the camera and a disparity range that holds the
// platform and everything up to 0.3 m above it (hand-computed: f B / 2.25 m
// and f B / 0.45 m, widened to multiples of 16); two rigs that see the whole
// placement rectangle place the same objects alike.
TEST(Generate, RigOptionsSetTheCameraAndADisparityRangeThatCoversTheWorkspace) {
  EXPECT_EQ(generated_disparity_range(600, 0.06).min_disparity, 16);  // 16 .. 80 exactly
  EXPECT_EQ(generated_disparity_range(600, 0.06).num_disparities, 64);
  EXPECT_EQ(generated_disparity_range(800, 0.07).min_disparity, 16);  // 24.9 .. 124.4
  EXPECT_EQ(generated_disparity_range(800, 0.07).num_disparities, 112);
  EXPECT_EQ(generated_disparity_range(600, 0.1).min_disparity, 16);   // 26.7 .. 133.3
  EXPECT_EQ(generated_disparity_range(600, 0.1).num_disparities, 128);
  EXPECT_EQ(generated_disparity_range(1200, 0.12).min_disparity, 64);  // 64 .. 320 exactly
  EXPECT_EQ(generated_disparity_range(1200, 0.12).num_disparities, 256);

  const testing::TempDir dir;
  GenerateOptions o;
  o.seed = 3;
  o.objects = 4;
  EXPECT_EQ(generate_scene_yaml(o).find("--focal-length"), std::string::npos);
  EXPECT_DOUBLE_EQ(load_generated(o, dir, "default.yaml").rig.fx, 925.0);
  o.focal_length = 600;  // the demo's rig, which sees the whole placement rectangle
  EXPECT_NE(generate_scene_yaml(o).find("--focal-length 600 --baseline 0.06"), std::string::npos);
  const Scene standard = load_generated(o, dir, "standard.yaml");
  o.focal_length = 650;  // both cameras still see it
  o.baseline = 0.08;
  const std::string text = generate_scene_yaml(o);
  EXPECT_NE(text.find("--focal-length 650 --baseline 0.08"), std::string::npos);
  const Scene wide = load_generated(o, dir, "wide.yaml");
  EXPECT_DOUBLE_EQ(wide.rig.fx, 650.0);
  EXPECT_DOUBLE_EQ(wide.rig.baseline, 0.08);
  const double camera_height = wide.rig.X_WL.translation().z();
  const double platform = 650.0 * 0.08 / camera_height;      // 69.3 px
  const double top = 650.0 * 0.08 / (camera_height - 0.3);   // 115.6 px
  EXPECT_LE(wide.sensor.min_disparity, platform);
  EXPECT_GE(wide.sensor.min_disparity + wide.sensor.num_disparities, top);
  EXPECT_EQ(wide.sensor.num_disparities % 16, 0);
  ASSERT_EQ(wide.objects.size(), standard.objects.size());
  for (std::size_t i = 0; i < wide.objects.size(); ++i) {
    EXPECT_TRUE(wide.objects[i].X_WO.isApprox(standard.objects[i].X_WO));
  }
}

// A rig that does not see the whole default placement rectangle (f = 850 px:
// at 0.15 m above the platform both cameras see x in [-0.166, 0.226] m, y in
// +-0.169 m) gets objects placed where both see them.
TEST(Generate, ObjectsApartStayWhereBothCamerasOfANarrowRigSeeThem) {
  const testing::TempDir dir;
  const double z = 0.75 - 0.15, f = 850.0, b = 0.06;
  const double lo = b - 320.0 * z / f, hi = 320.0 * z / f, half_y = 240.0 * z / f;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    GenerateOptions o;
    o.seed = seed;
    o.objects = 5;
    o.focal_length = f;
    o.baseline = b;
    for (const ObjectSpec& ob : load_generated(o, dir, "narrow.yaml").objects) {
      const Eigen::Vector3d p = ob.X_WO.translation();
      EXPECT_GE(p.x(), lo) << "seed " << seed << " " << ob.name;
      EXPECT_LE(p.x(), hi) << "seed " << seed << " " << ob.name;
      EXPECT_LE(std::abs(p.y()), half_y) << "seed " << seed << " " << ob.name;
    }
  }
  // At 2000 px both cameras see only 0.13 x 0.14 m 0.15 m above the
  // platform (0.18 x 0.18 m at the platform): six objects are laid out in the
  // default 0.40 x 0.32 m instead.
  GenerateOptions o;
  o.objects = 6;
  o.focal_length = 2000;
  double widest = 0.0;
  for (const ObjectSpec& ob : load_generated(o, dir, "tele.yaml").objects) {
    EXPECT_LE(std::abs(ob.X_WO.translation().x()), 0.2) << ob.name;
    EXPECT_LE(std::abs(ob.X_WO.translation().y()), 0.16) << ob.name;
    widest = std::max(widest, std::abs(ob.X_WO.translation().x()));
  }
  EXPECT_GT(widest, 0.12);  // beyond what the left camera sees at the platform
}

/// The option an InputError from generating `o` names ("" if none is thrown).
std::string option_named(const GenerateOptions& o) {
  try {
    generate_scene_yaml(o);
  } catch (const InputError& e) {
    return e.key();
  }
  return "";
}

TEST(Generate, BadOptionsAreInputErrorsNamingTheOption) {
  GenerateOptions o;
  o.objects = 0;
  EXPECT_EQ(option_named(o), "--objects");
  o.objects = 2;
  o.kinds = {"teapot"};
  EXPECT_EQ(option_named(o), "--kinds");
  o.kinds.clear();
  o.bagged_fraction = 1.5;
  EXPECT_EQ(option_named(o), "--bagged");
  o.bagged_fraction = 0;
  o.mesh_dir = "/nonexistent/meshes";
  EXPECT_THROW(generate_scene_yaml(o), InputError);
  o.mesh_dir.clear();
  o.objects = 60;  // cannot be placed apart in view
  EXPECT_EQ(option_named(o), "--objects");
  EXPECT_THROW(generate_scene_yaml(o), LayoutDoesNotFit);  // a draw an experiment takes again
  o.objects = 2;
  for (const auto& [lo, hi] : {std::pair{0.1, 1.0}, std::pair{1.0, 2.5}, std::pair{1.2, 0.8}}) {
    o.scale_min = lo;
    o.scale_max = hi;
    EXPECT_EQ(option_named(o), "--scale") << lo << "," << hi;
  }
  o.scale_min = o.scale_max = 1.0;
  o.thin_fraction = -0.1;
  EXPECT_EQ(option_named(o), "--thin");
  o.thin_fraction = 0.0;
  for (const double baseline : {0.0, 1.5, 0.5}) {  // 0.5 m: disparities up to 672 px in a 640 px image
    o.baseline = baseline;
    EXPECT_EQ(option_named(o), "--baseline") << baseline;
  }
  o.baseline = 0.06;
  for (const double focal_length : {-600.0, 3000.0}) {  // 3000 px: both cameras see 0.07 x 0.10 m
    o.focal_length = focal_length;
    EXPECT_EQ(option_named(o), "--focal-length") << focal_length;
  }
}

/// A closed 0.04 m cube centred on its origin (OBJ text, metres).
const std::string kCubeObj =
    "v -0.02 -0.02 -0.02\nv 0.02 -0.02 -0.02\nv 0.02 0.02 -0.02\nv -0.02 0.02 -0.02\n"
    "v -0.02 -0.02 0.02\nv 0.02 -0.02 0.02\nv 0.02 0.02 0.02\nv -0.02 0.02 0.02\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";

TEST(Generate, MeshDirectoryMeshesAreDrawnWithTheirCollisionFiles) {
  const testing::TempDir dir;
  std::filesystem::create_directories(dir.path() / "meshes" / "cube");
  dir.write("meshes/cube/textured.obj", kCubeObj);
  dir.write("meshes/cube/collision_vhacd.obj", kCubeObj);
  dir.write("meshes/notes.txt", "not a mesh");
  GenerateOptions o;
  o.seed = 3;
  o.objects = 3;
  o.mesh_dir = dir.path() / "meshes";
  const std::string yaml = generate_scene_yaml(o);
  EXPECT_NE(yaml.find("collision: "), std::string::npos);
  const Scene s = load_scene(dir.write("m.yaml", yaml));
  ASSERT_EQ(s.objects.size(), 3u);
  for (const ObjectSpec& ob : s.objects) {
    EXPECT_EQ(ob.shape.kind, ShapeKind::Mesh);
    EXPECT_EQ(ob.shape.mesh_path.filename(), "textured.obj");  // never collision_vhacd.obj itself
    EXPECT_EQ(ob.shape.pieces.size(), 1u);
    EXPECT_NEAR(ob.mass, 500.0 * 0.04 * 0.04 * 0.04, 1e-6 * ob.mass);  // assimp stores floats
  }
}

/// The mesh folder for the mesh_names tests: $GRASPCELL_REAL_DATA/ycb when
/// set, else `tmp`/meshes with three small cubes of their own folders
/// (CubeA, CubeB, CubeC) and a loose one named by its stem (loose.obj).
std::filesystem::path names_mesh_dir(const testing::TempDir& tmp) {
  if (const char* data = std::getenv("GRASPCELL_REAL_DATA")) {
    const std::filesystem::path ycb = std::filesystem::path(data) / "ycb";
    if (std::filesystem::is_directory(ycb)) return ycb;
  }
  for (const char* name : {"CubeA", "CubeB", "CubeC"}) {
    std::filesystem::create_directories(tmp.path() / "meshes" / name);
    tmp.write(std::string("meshes/") + name + "/textured_simple_reoriented.obj", kCubeObj);
  }
  tmp.write("meshes/loose.obj", kCubeObj);
  return tmp.path() / "meshes";
}

/// The mesh names of a generated scene's objects (folder name, or stem for
/// a file directly in `dir`), one per mesh object.
std::vector<std::string> drawn_mesh_names(const std::string& yaml, const std::filesystem::path& dir) {
  std::vector<std::string> names;
  const std::string tag = "type: mesh, file: \"";
  for (std::size_t at = yaml.find(tag); at != std::string::npos; at = yaml.find(tag, at + 1)) {
    const std::size_t begin = at + tag.size();
    const std::filesystem::path file = yaml.substr(begin, yaml.find('"', begin) - begin);
    names.push_back(file.parent_path() == std::filesystem::absolute(dir).lexically_normal()
                        ? file.stem().string()
                        : file.parent_path().filename().string());
  }
  return names;
}

TEST(Generate, MeshNamesDrawOnlyTheListedMeshesFromTheDirectory) {
  const testing::TempDir tmp;
  const std::filesystem::path dir = names_mesh_dir(tmp);
  const std::vector<std::string> all = mesh_names_in(dir);
  ASSERT_GE(all.size(), 3u);
  GenerateOptions o;
  o.objects = 2;
  o.pile = true;  // a pile always fits, whatever the meshes' size
  o.mesh_dir = dir;
  o.mesh_names = {all.front(), all.back()};  // with the cubes: CubeA and loose (a stem)
  std::set<std::string> seen;
  for (std::uint64_t seed = 0; seed < 30; ++seed) {
    o.seed = seed;
    const std::vector<std::string> drawn = drawn_mesh_names(generate_scene_yaml(o), dir);
    EXPECT_EQ(drawn.size(), 2u) << seed;  // mesh_fraction 1: every object a mesh
    seen.insert(drawn.begin(), drawn.end());
  }
  EXPECT_EQ(seen, std::set<std::string>(o.mesh_names.begin(), o.mesh_names.end()));

  // Every name listed draws exactly what no list draws (the header aside).
  const auto body = [](const std::string& yaml) { return yaml.substr(yaml.find('\n')); };
  GenerateOptions every = o;
  every.mesh_fraction = 0.5;
  every.mesh_names.clear();
  GenerateOptions listed = every;
  listed.mesh_names = all;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    every.seed = listed.seed = seed;
    EXPECT_EQ(body(generate_scene_yaml(every)), body(generate_scene_yaml(listed))) << seed;
  }
  EXPECT_EQ(generate_scene_yaml(every).find("--mesh-names"), std::string::npos);
  EXPECT_NE(generate_scene_yaml(o).find("--mesh-names " + all.front() + "," + all.back()), std::string::npos);
}

TEST(Generate, AMeshNameThatNamesNoMeshIsAnErrorOnMeshNames) {
  const testing::TempDir tmp;
  GenerateOptions o;
  o.mesh_dir = names_mesh_dir(tmp);
  o.mesh_names = {mesh_names_in(o.mesh_dir).front(), "NoSuchMesh"};
  try {
    generate_scene_yaml(o);
    ADD_FAILURE() << "an unknown mesh name was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "--mesh-names");
    EXPECT_NE(std::string(e.what()).find("no mesh named 'NoSuchMesh' in " + o.mesh_dir.string()), std::string::npos)
        << e.what();
  }
  o.mesh_dir.clear();
  o.mesh_names = {"CubeA"};
  EXPECT_EQ(option_named(o), "--mesh-names");  // nothing to choose from
}

TEST(Generate, ObjectsPlacedApartDoNotTouchAfterSettling) {
  const testing::TempDir dir;
  for (const std::uint64_t seed : {1u, 2u}) {
    GenerateOptions o;
    o.seed = seed;
    o.objects = 6;
    const Scene s = load_generated(o, dir, "apart.yaml");
    const SettledScene settled = settle(s, SettleParams{});
    for (size_t i = 0; i < s.objects.size(); ++i) {
      EXPECT_GT(settled.X_WO[i].translation().z(), 0.0);
      for (size_t j = i + 1; j < s.objects.size(); ++j) {
        EXPECT_GT(distance(s.objects[i], settled.X_WO[i], s.objects[j], settled.X_WO[j]), 0.005)
            << "seed " << seed << ": " << s.objects[i].name << " and " << s.objects[j].name;
      }
    }
  }
}

// Bullet's hull surfaces lie one 1 mm margin outside the pieces, so objects
// resting on each other have their pieces ~2 mm apart: "touching" is within
// 2 mm between those collision surfaces.
constexpr double kTouch = 0.002 + 2 * 0.001;

// Settling is chaotic (objects falling at random orientations bounce and
// slide), so this asks for what a pile is in most seeds: objects in contact.
TEST(Generate, PiledObjectsTouchAfterSettling) {
  const testing::TempDir dir;
  int piles_touching = 0;
  for (const std::uint64_t seed : {5u, 6u, 7u, 8u}) {
    GenerateOptions o;
    o.seed = seed;
    o.objects = 6;
    o.pile = true;
    const Scene s = load_generated(o, dir, "pile.yaml");
    const SettledScene settled = settle(s, SettleParams{});
    int touching = 0;
    for (size_t i = 0; i < s.objects.size(); ++i) {
      for (size_t j = i + 1; j < s.objects.size(); ++j)
        touching += distance(s.objects[i], settled.X_WO[i], s.objects[j], settled.X_WO[j]) < kTouch ? 1 : 0;
    }
    piles_touching += touching > 0 ? 1 : 0;
  }
  EXPECT_GE(piles_touching, 3) << "of 4 piles";
}

}  // namespace
}  // namespace graspcell
