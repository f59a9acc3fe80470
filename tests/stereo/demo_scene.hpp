#pragma once
/// The demo scene (scenes/demo.yaml) built in code for the sensing tests:
/// platform 0.6 x 0.6 m, rig at 0.75 m looking down, a 0.06 x 0.04 x 0.05 m
/// box at (-0.1, 0.05) and an r 0.03 m, h 0.08 m cylinder at (0.1, -0.05).
/// Also the scene `graspcell generate --seed S --objects N` writes.
#include <string>

#include "../scene/test_files.hpp"
#include "parsing/load.hpp"
#include "scene/scene.hpp"
#include "scenegen/generate.hpp"

namespace graspcell::testing {

inline Scene demo_scene() {
  Scene scene;
  scene.name = "demo";
  scene.seed = 1;
  scene.rig.X_WL = Eigen::Isometry3d::Identity();
  scene.rig.X_WL.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  scene.rig.X_WL.translation() = Eigen::Vector3d(0.0, 0.0, 0.75);
  scene.sensor.num_disparities = 64;
  scene.sensor.min_disparity = 16;
  scene.sensor.noise_stddev = 2.0;
  scene.platform.texture.seed = 11;

  ObjectSpec box;
  box.name = "box";
  box.shape.kind = ShapeKind::Box;
  box.shape.size = Eigen::Vector3d(0.06, 0.04, 0.05);
  box.X_WO.translation() = Eigen::Vector3d(-0.1, 0.05, 0.025);
  box.texture.seed = 12;
  ObjectSpec cylinder;
  cylinder.name = "cylinder";
  cylinder.shape.kind = ShapeKind::Cylinder;
  cylinder.shape.radius = 0.03;
  cylinder.shape.height = 0.08;
  cylinder.X_WO.translation() = Eigen::Vector3d(0.1, -0.05, 0.04);
  cylinder.texture.seed = 13;
  scene.objects = {box, cylinder};
  return scene;
}

/// The scene of `graspcell generate --seed seed --objects objects` (objects
/// apart, at their generated poses), loaded through a file in a temporary
/// directory of its own (tests run in parallel); a positive `focal_length`
/// (px) is `--focal-length`.
inline Scene generated_scene(std::uint64_t seed, int objects, double focal_length = 0.0) {
  GenerateOptions options;
  options.seed = seed;
  options.objects = objects;
  if (focal_length > 0.0) options.focal_length = focal_length;
  const TempDir dir;
  return load_scene(dir.write("generated_" + std::to_string(seed) + "_" + std::to_string(objects) + ".yaml",
                              generate_scene_yaml(options)));
}

}  // namespace graspcell::testing
