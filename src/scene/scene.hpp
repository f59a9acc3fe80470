#pragma once
/// The workcell as loaded from a scene file: platform, stereo rig, objects,
/// obstacles. Loaded once, then const (each stage reads it, none changes it).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/params.hpp"
#include "geometry/geometry.hpp"

namespace graspcell {

/// Procedural surface texture, a seeded solid (3D) noise in the body's own
/// frame so that stereo can match on any shape without UV coordinates.
struct TextureSpec {
  Eigen::Vector3d colour{0.6, 0.6, 0.6};  ///< mean albedo, RGB in [0, 1]
  double contrast = 0.6;                   ///< noise amplitude relative to colour, [0, 1]
  double feature_size = 0.004;             ///< noise feature size (m), > 0
  std::uint64_t seed = 0;                  ///< noise seed (derived from the scene seed if not given)
};

/// The shape of a body, in the body's frame O.
enum class ShapeKind { Box, Cylinder, Mesh, Compound };

/// One convex piece of a compound shape: the vertices of its hull (m, frame O).
struct ConvexPiece {
  std::vector<Eigen::Vector3d> points;
};

/// A rigid body's shape. Box: `size` full extents (m) centred at O. Cylinder:
/// `radius`, `height` (m), axis along O's z, centred at O. Mesh: `mesh` in O
/// (already scaled), loaded from `mesh_path`; `pieces` is its convex
/// decomposition for physics. Compound (a procedural generator's output):
/// `pieces` for physics and `mesh`, the closed surface the camera sees.
struct ShapeSpec {
  ShapeKind kind = ShapeKind::Box;
  std::string generator;  ///< the scene file's shape kind: box, cylinder, mesh, or a generator's name
  Eigen::Vector3d size{0.05, 0.05, 0.05};
  double radius = 0.03;
  double height = 0.06;
  std::filesystem::path mesh_path;
  double mesh_scale = 1.0;
  TriangleMesh mesh;
  std::vector<ConvexPiece> pieces;
};

/// Plastic-bag wrapping of an object (`bag:` in a scene file): a thin,
/// wrinkled, loosely fitting shell around the item.
struct BagSpec {
  double clearance = 0.006;   ///< m, mean gap between the item's hull and the bag, >= 0
  double wrinkle = 0.003;     ///< m, amplitude of the folds, >= 0
  double mass = 0.005;        ///< kg, > 0
  double friction = 0.3;      ///< Coulomb coefficient of the film, >= 0
  std::uint64_t seed = 0;     ///< fold pattern seed (derived from the scene seed if not given)
  TriangleMesh shell;         ///< derived at load: the bag's closed surface in the item's frame O (m)
  std::vector<ConvexPiece> pieces; ///< derived at load: the shell's convex pieces for physics (frame O)
};

/// An object to be grasped (a waste item of unknown shape to the planner).
struct ObjectSpec {
  std::string name;
  ShapeSpec shape;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< initial pose (before settling)
  double mass = 0.1;       ///< kg, > 0 (from `mass`, or `density` × volume)
  double friction = 0.6;   ///< Coulomb coefficient, >= 0
  TextureSpec texture;
  std::optional<BagSpec> bag;  ///< wrapped in a plastic bag, if set
};

/// A static interference object of the workcell (known to the planner).
struct ObstacleSpec {
  std::string name;
  ShapeSpec shape;  ///< box or cylinder
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double friction = 0.6;
  TextureSpec texture;
};

/// The platform: a slab whose top face is the world's z = 0 plane, centred at
/// the world origin.
struct Platform {
  Eigen::Vector2d size{0.6, 0.6};  ///< extents along world x, y (m), > 0
  double thickness = 0.02;         ///< m, > 0
  double friction = 0.6;
  TextureSpec texture;
};

/// A rectified stereo rig: two identical pinhole cameras, the right one
/// displaced by `baseline` along the left camera's x axis.
struct CameraRig {
  int width = 640;    ///< pixels
  int height = 480;   ///< pixels
  double fx = 600.0;  ///< focal length, pixels
  double fy = 600.0;
  double cx = 319.5;  ///< principal point, pixels
  double cy = 239.5;
  double baseline = 0.06;  ///< m, > 0
  double near = 0.05;      ///< clip planes of the renderer (m)
  double far = 3.0;
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();  ///< left camera pose (OpenCV frame)

  /// Pose of the right camera in world.
  Eigen::Isometry3d X_WR() const {
    Eigen::Isometry3d X_LR = Eigen::Isometry3d::Identity();
    X_LR.translation() = Eigen::Vector3d(baseline, 0.0, 0.0);
    return X_WL * X_LR;
  }
};

/// Active-stereo projector: a seeded random-dot pattern cast from a point
/// beside the left camera, along the left camera's axes (its image plane is
/// the left camera's, shifted by `offset`), onto every surface it lights
/// directly (what it cannot see lies in its shadow). The dots are fixed on
/// the surfaces, so both cameras see the same pattern: texture for stereo
/// where the surface has none.
struct Projector {
  /// Its centre in the left camera frame (m); unset: mid-baseline,
  /// (baseline / 2, 0, 0) of the rig it lights (offset_in).
  std::optional<Eigen::Vector3d> offset;
  double dot_pitch = 0.003;  ///< angular pitch of the dot grid (rad, on the projector's unit-depth plane), (0, 0.1]
  double density = 0.5;      ///< share of the grid's cells lit, (0, 1)
  double power = 0.25;       ///< diffuse factor a lit cell adds to a surface facing it at 1 m (falls off as 1/d^2), [0, 10]
  std::uint64_t seed = 0;    ///< dot pattern seed (derived from the scene seed if not given)

  /// `offset`, or mid-baseline of `rig` if it is unset (m, left camera frame).
  Eigen::Vector3d offset_in(const CameraRig& rig) const {
    return offset.value_or(Eigen::Vector3d(0.5 * rig.baseline, 0.0, 0.0));
  }
};

/// A whole scene file, validated.
struct Scene {
  std::string name;
  std::filesystem::path source;  ///< the file it was loaded from
  std::uint64_t seed = 0;
  Platform platform;
  CameraRig rig;
  SensorParams sensor;
  std::optional<Projector> projector;  ///< active stereo, if set
  ModelParams model;
  std::vector<ObjectSpec> objects;
  std::vector<ObstacleSpec> obstacles;
  std::vector<std::filesystem::path> grippers;  ///< gripper files (absolute), may be empty
};

}  // namespace graspcell
