// Plastic-bag geometry (shapes/bag.hpp) and the `bag:` key of scene files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/errors.hpp"
#include "parsing/load.hpp"
#include "shapes/bag.hpp"
#include "shapes/mesh.hpp"
#include "test_files.hpp"

namespace graspcell {
namespace {

using testing::TempDir;

constexpr double kPi = 3.14159265358979323846;

ShapeSpec box_shape(const Eigen::Vector3d& size) {
  ShapeSpec s;
  s.kind = ShapeKind::Box;
  s.size = size;
  return s;
}

ShapeSpec cylinder_shape(double r, double h) {
  ShapeSpec s;
  s.kind = ShapeKind::Cylinder;
  s.radius = r;
  s.height = h;
  return s;
}

/// A regular octahedron of circumradius r as a mesh shape.
ShapeSpec octahedron_shape(double r) {
  ShapeSpec s;
  s.kind = ShapeKind::Mesh;
  s.mesh.vertices = {{r, 0, 0}, {-r, 0, 0}, {0, r, 0}, {0, -r, 0}, {0, 0, r}, {0, 0, -r}};
  s.mesh.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return s;
}

/// 500 seeded points on a sphere of radius r as a mesh shape (vertices only:
/// more than BagGeometry::max_item_vertices hull vertices, like a scan).
ShapeSpec sphere_points_shape(double r) {
  ShapeSpec s;
  s.kind = ShapeKind::Mesh;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int i = 0; i < 500; ++i) s.mesh.vertices.push_back(r * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized());
  return s;
}

BagSpec bag_around(const ShapeSpec& item, std::uint64_t seed, double clearance = 0.006, double wrinkle = 0.003) {
  BagSpec b;
  b.seed = seed;
  b.clearance = clearance;
  b.wrinkle = wrinkle;
  build_bag(item, b);
  return b;
}

/// Distance from p to triangle abc (Ericson, Real-Time Collision Detection 5.1.5).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

/// Generalised winding number of a closed mesh around p (1 inside, 0 outside;
/// Van Oosterom and Strackee's solid angle per triangle).
double winding_number(const TriangleMesh& m, const Eigen::Vector3d& p) {
  double sum = 0.0;
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3d a = m.vertices[t[0]] - p, b = m.vertices[t[1]] - p, c = m.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * kPi);
}

/// Smallest distance from any item surface point to the shell.
double min_gap(const TriangleMesh& shell, const std::vector<Eigen::Vector3d>& points) {
  double gap = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) {
    for (const Eigen::Vector3i& t : shell.triangles) {
      gap = std::min(gap, point_triangle_distance(p, shell.vertices[t[0]], shell.vertices[t[1]], shell.vertices[t[2]]));
    }
  }
  return gap;
}

/// Item surface points: the hull points, for a box points on its faces, for
/// a cylinder 90 points on each (true, round) rim.
std::vector<Eigen::Vector3d> item_points(const ShapeSpec& s) {
  std::vector<Eigen::Vector3d> pts;
  if (s.kind != ShapeKind::Cylinder) pts = shape_surface_points(s);
  if (s.kind == ShapeKind::Cylinder) {
    for (int i = 0; i < 90; ++i) {
      const double a = 2.0 * kPi * i / 90;
      for (const double z : {-s.height / 2, s.height / 2}) pts.emplace_back(s.radius * std::cos(a), s.radius * std::sin(a), z);
    }
  }
  if (s.kind == ShapeKind::Box) {
    const Eigen::Vector3d h = s.size / 2;
    for (int a = 0; a < 3; ++a) {
      for (const double sign : {-1.0, 1.0}) {
        for (const double u : {-0.5, 0.0, 0.5}) {
          for (const double v : {-0.5, 0.0, 0.5}) {
            Eigen::Vector3d p;
            p[a] = sign * h[a];
            p[(a + 1) % 3] = u * h[(a + 1) % 3];
            p[(a + 2) % 3] = v * h[(a + 2) % 3];
            pts.push_back(p);
          }
        }
      }
    }
  }
  return pts;
}

class BagEnclosure : public ::testing::TestWithParam<int> {};

TEST_P(BagEnclosure, ShellEnclosesTheItemWithAtLeastClearanceMinusWrinkle) {
  const ShapeSpec shapes[] = {box_shape({0.06, 0.04, 0.05}), cylinder_shape(0.03, 0.08), octahedron_shape(0.03),
                              box_shape({0.2, 0.03, 0.02}), sphere_points_shape(0.03)};
  const ShapeSpec& item = shapes[GetParam()];
  for (const std::uint64_t seed : {1ULL, 7ULL}) {
    const BagSpec bag = bag_around(item, seed);
    const std::vector<Eigen::Vector3d> pts = item_points(item);
    for (const Eigen::Vector3d& p : pts) {
      ASSERT_NEAR(winding_number(bag.shell, p), 1.0, 1e-6) << p.transpose();
    }
    // Chords of the ~2.5 mm triangles across rounded edges cut in by well
    // under 0.2 mm.
    EXPECT_GE(min_gap(bag.shell, pts), bag.clearance - bag.wrinkle - 2e-4) << "seed " << seed;
    // The physics hull contains the clearance ball around every item point
    // (to the hull computer's integer rounding, a few um).
    const PlaneHull hull = plane_hull(bag.pieces.at(0).points);
    for (const Eigen::Vector3d& p : pts) EXPECT_LE(hull_plane_distance(hull, p), -bag.clearance + 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, BagEnclosure, ::testing::Values(0, 1, 2, 3, 4));

TEST(Bag, ShellIsClosedWithPositiveVolumeLargerThanTheItem) {
  const ShapeSpec item = box_shape({0.06, 0.04, 0.05});
  const BagSpec bag = bag_around(item, 3);
  EXPECT_EQ(mesh_open_edges(bag.shell), 0);
  const double v = mesh_volume(bag.shell);
  EXPECT_GT(v, shape_volume(item));
  // Inflated by 6 mm all round: (0.072 x 0.052 x 0.062) less rounded edges,
  // plus folds, tuft and flaps.
  EXPECT_LT(v, 0.075 * 0.055 * 0.065);
  EXPECT_GT(bag.shell.triangles.size(), 2000u);
}

TEST(Bag, ZeroClearanceAndWrinkleIsATightWrap) {
  const ShapeSpec item = box_shape({0.05, 0.05, 0.05});
  const BagSpec bag = bag_around(item, 3, 0.0, 0.0);
  EXPECT_EQ(mesh_open_edges(bag.shell), 0);
  // The item's points lie on the shell (within float rounding of the hull).
  EXPECT_LT(min_gap(bag.shell, item_points(item)), 1e-6);
  EXPECT_NEAR(mesh_volume(bag.shell), shape_volume(item), 0.05 * shape_volume(item));
}

TEST(Bag, FlapsExtendBeyondTheItemAndTheTuftAboveIt) {
  const ShapeSpec item = box_shape({0.06, 0.04, 0.05});
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    const BagSpec bag = bag_around(item, seed);
    double beyond = 0.0;  // horizontal reach past the item's sides (m)
    double top = -1.0;
    for (const Eigen::Vector3d& v : bag.shell.vertices) {
      beyond = std::max(beyond, std::max(std::abs(v.x()) - 0.03, std::abs(v.y()) - 0.02));
      top = std::max(top, v.z());
    }
    EXPECT_GT(beyond, bag.clearance + bag.wrinkle + BagGeometry::flap_length_min * 0.7) << "seed " << seed;
    EXPECT_GT(top, 0.025 + bag.clearance + 0.5 * BagGeometry::neck_height) << "seed " << seed;
    ASSERT_GE(bag.pieces.size(), 2u);
    ASSERT_LE(bag.pieces.size(), 3u);
    // Flaps are thin and lie at the bottom of the bag.
    for (std::size_t k = 1; k < bag.pieces.size(); ++k) {
      double z_lo = 1.0, z_hi = -1.0, reach = 0.0;
      for (const Eigen::Vector3d& p : bag.pieces[k].points) {
        z_lo = std::min(z_lo, p.z());
        z_hi = std::max(z_hi, p.z());
        reach = std::max(reach, p.head<2>().norm());
      }
      EXPECT_NEAR(z_lo, -0.025 - 0.5 * bag.clearance, 1e-3);
      EXPECT_LT(z_hi, -0.025 + BagGeometry::flap_thickness + 1e-6);
      EXPECT_GT(reach, 0.036 + BagGeometry::flap_length_min * 0.7);
    }
  }
}

TEST(Bag, SameSeedSameShellDifferentSeedDifferentShell) {
  const ShapeSpec item = cylinder_shape(0.03, 0.08);
  const BagSpec a = bag_around(item, 11), b = bag_around(item, 11), c = bag_around(item, 12);
  ASSERT_EQ(a.shell.vertices.size(), b.shell.vertices.size());
  EXPECT_EQ(a.shell.triangles, b.shell.triangles);
  for (std::size_t i = 0; i < a.shell.vertices.size(); ++i) ASSERT_EQ(a.shell.vertices[i], b.shell.vertices[i]);
  double diff = 0.0;
  const std::size_t n = std::min(a.shell.vertices.size(), c.shell.vertices.size());
  for (std::size_t i = 0; i < n; ++i) diff = std::max(diff, (a.shell.vertices[i] - c.shell.vertices[i]).norm());
  EXPECT_GT(diff, 1e-3);
}

TEST(Bag, FoldsHaveTheWrinkleAmplitude) {
  // Radial spread of the shell's top face: the folds move it by up to
  // +-wrinkle around the inflated hull's top at z = 0.025 + clearance.
  const ShapeSpec item = box_shape({0.08, 0.08, 0.05});
  const BagSpec bag = bag_around(item, 5, 0.006, 0.003);
  double lo = 1.0, hi = -1.0;
  for (const Eigen::Vector3d& v : bag.shell.vertices) {
    if (std::abs(v.x()) < 0.03 && std::abs(v.y()) < 0.03 && v.head<2>().norm() > 0.025 && v.z() > 0.02) {
      lo = std::min(lo, v.z());
      hi = std::max(hi, v.z());
    }
  }
  EXPECT_GE(lo, 0.031 - 0.003 - 1e-6);
  EXPECT_GT(hi - lo, 0.6 * 0.003);  // rounded ridges rarely reach the full +-wrinkle
  EXPECT_LT(hi - lo, 0.0061);
}

TEST(BagLoad, OptionalKeysAndDefaults) {
  TempDir dir;
  const std::string head =
      "seed: 4\n"
      "platform: {size: [0.6, 0.6]}\n"
      "camera: {width: 64, height: 48, focal_length: 60, baseline: 0.06, pose: {position: [0, 0, 0.75], "
      "quaternion: [1, 0, 0, 0]}}\n"
      "objects:\n";
  const auto scene = load_scene(dir.write(
      "s.yaml", head +
                    "  - {shape: {type: box, size: [0.05, 0.05, 0.05]}, pose: {position: [0, 0, 0.03]}, mass: 0.1, bag: {}}\n"
                    "  - {shape: {type: cylinder, radius: 0.02, height: 0.05}, pose: {position: [0.1, 0, 0.03]}, "
                    "mass: 0.1, bag: {seed: 3}}\n"
                    "  - {shape: {type: box, size: [0.05, 0.05, 0.05]}, pose: {position: [-0.1, 0, 0.03]}, mass: 0.1, "
                    "bag: {clearance: 0.01, wrinkle: 0.002, mass: 0.02, friction: 0.1, seed: 9}}\n"
                    "  - {shape: {type: box, size: [0.05, 0.05, 0.05]}, pose: {position: [0, 0.1, 0.03]}, mass: 0.1}\n"));
  ASSERT_EQ(scene.objects.size(), 4u);
  ASSERT_TRUE(scene.objects[0].bag.has_value());
  const BagSpec& b0 = *scene.objects[0].bag;
  EXPECT_EQ(b0.clearance, 0.006);
  EXPECT_EQ(b0.wrinkle, 0.003);
  EXPECT_EQ(b0.mass, 0.005);
  EXPECT_EQ(b0.friction, 0.3);
  EXPECT_FALSE(b0.shell.triangles.empty());
  EXPECT_FALSE(b0.pieces.empty());
  EXPECT_EQ(scene.objects[1].bag->seed, 3u);
  EXPECT_NE(b0.seed, scene.objects[2].bag->seed);
  EXPECT_EQ(scene.objects[2].bag->clearance, 0.01);
  EXPECT_EQ(scene.objects[2].bag->friction, 0.1);
  EXPECT_EQ(scene.objects[2].bag->mass, 0.02);
  EXPECT_FALSE(scene.objects[3].bag.has_value());
}

TEST(BagLoad, BadValuesNameFileLineAndKey) {
  TempDir dir;
  const std::string head =
      "platform: {size: [0.6, 0.6]}\n"                                                    // 1
      "camera: {width: 64, height: 48, focal_length: 60, baseline: 0.06, pose: {position: [0, 0, 0.75], "
      "quaternion: [1, 0, 0, 0]}}\n"                                                      // 2
      "objects:\n"                                                                        // 3
      "  - shape: {type: box, size: [0.05, 0.05, 0.05]}\n"                                // 4
      "    pose: {position: [0, 0, 0.03]}\n"                                              // 5
      "    mass: 0.1\n";                                                                  // 6
  struct Case {
    std::string bag;
    std::string expect;
  };
  const Case cases[] = {
      {"    bag: {clearance: -0.01}\n", ":7: objects[0].bag.clearance: -0.01 is out of range"},
      {"    bag: {clearance: 0.002, wrinkle: 0.004}\n", ":7: objects[0].bag.wrinkle: wrinkle (0.004) must be <= clearance"},
      {"    bag: {mass: 0}\n", ":7: objects[0].bag.mass: 0 is out of range"},
      {"    bag: {friction: -1}\n", ":7: objects[0].bag.friction: -1 is out of range"},
      {"    bag: {clerance: 0.01}\n", "objects[0].bag.clerance: unknown key 'clerance'; did you mean 'clearance'?"},
      {"    bag: {seed: -3}\n", ":7: objects[0].bag.seed:"},
      {"    bag: 3\n", ":7: objects[0].bag: expected a mapping"},
  };
  for (const Case& c : cases) {
    const auto file = dir.write("bad.yaml", head + c.bag);
    try {
      load_scene(file);
      ADD_FAILURE() << "no error for " << c.bag;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.expect), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace graspcell
