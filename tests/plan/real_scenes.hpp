#pragma once
/// Real surface models for the plan tests and benchmarks: seeded scene files
/// of boxes and upright cylinders resting on the platform (written here as
/// YAML text, loaded by load_scene), rendered, matched by SGBM and turned
/// into the extrusion model by the loop (loop/loop.hpp), as `graspcell sense`
/// does. The objects stand apart, at rest, so settling would not move them
/// and is skipped: the loop is given the scene's poses as settled.
#include <stdlib.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "loop/loop.hpp"
#include "model/model.hpp"
#include "parsing/load.hpp"
#include "render/render.hpp"
#include "stereo/stereo.hpp"

namespace graspcell::test {

/// Scene YAML text of `count` objects (boxes and upright cylinders, 3 to 9 cm
/// across, 3 to 12 cm tall, boxes turned about z) at seeded random, separated
/// places within 0.2 m of the platform centre, under the demo's rig
/// (640 x 480, 0.75 m above, looking down). Deterministic in `seed`.
inline std::string seeded_scene_yaml(std::uint64_t seed, int count = 5) {
  std::mt19937_64 rng(seed);
  auto u = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::ostringstream s;
  s << "name: plan_seeded_" << seed << "\nseed: " << seed << "\n"
    << "platform: {size: [0.6, 0.6], thickness: 0.02, friction: 0.6,\n"
    << "           texture: {colour: [0.35, 0.35, 0.38], contrast: 0.7, feature_size: 0.004}}\n"
    << "camera: {width: 640, height: 480, focal_length: 600, baseline: 0.06, near: 0.05, far: 3.0,\n"
    << "         pose: {position: [0, 0, 0.75], quaternion: [1, 0, 0, 0]}}\n"
    << "sensor: {num_disparities: 64, min_disparity: 16, noise_stddev: 2}\n"
    << "objects:\n";
  std::vector<Eigen::Vector3d> placed;  // x, y, bounding radius
  for (int k = 0; k < count; ++k) {
    const bool box = u(0.0, 1.0) < 0.6;
    const double sx = u(0.03, 0.09), sy = u(0.03, 0.09), r = u(0.018, 0.04), h = u(0.03, 0.12);
    const double radius = box ? 0.5 * std::hypot(sx, sy) : r;
    Eigen::Vector2d p;
    for (int attempt = 0;; ++attempt) {  // 4 cm apart at least, so SGBM and the fingers see the gaps
      p = Eigen::Vector2d(u(-0.2, 0.2), u(-0.2, 0.2));
      bool clear = true;
      for (const auto& q : placed) clear = clear && (p - q.head<2>()).norm() > radius + q.z() + 0.04;
      if (clear || attempt > 1000) break;
    }
    placed.emplace_back(p.x(), p.y(), radius);
    s << "  - name: object" << k << "\n";
    if (box) {
      s << "    shape: {type: box, size: [" << sx << ", " << sy << ", " << h << "]}\n"
        << "    pose: {position: [" << p.x() << ", " << p.y() << ", " << h / 2 << "], rpy: [0, 0, "
        << u(0.0, M_PI) << "]}\n";
    } else {
      s << "    shape: {type: cylinder, radius: " << r << ", height: " << h << "}\n"
        << "    pose: {position: [" << p.x() << ", " << p.y() << ", " << h / 2 << "]}\n";
    }
    s << "    mass: 0.2\n"
      << "    texture: {colour: [" << u(0.2, 0.9) << ", " << u(0.2, 0.9) << ", " << u(0.2, 0.9)
      << "], contrast: 0.6, feature_size: 0.004}\n";
  }
  return s.str();
}

/// Writes `yaml` to `stem`.yaml in a fresh temporary directory (mkdtemp: tests
/// run in parallel), loads it and removes the directory.
inline Scene load_scene_text(const std::string& yaml, const std::string& stem) {
  std::string dir = (std::filesystem::temp_directory_path() / ("graspcell_" + stem + "_XXXXXX")).string();
  if (mkdtemp(dir.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + dir);
  const std::filesystem::path file = std::filesystem::path(dir) / (stem + ".yaml");
  std::ofstream(file) << yaml;
  struct Remove {
    std::filesystem::path dir;
    ~Remove() {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
  } remove{dir};
  return load_scene(file);
}

/// A scene's surface model from its stereo pair, and the stereo stage's time.
struct SensedScene {
  Scene scene;
  StereoFrame frame;  ///< the rendered pair the model was built from
  SurfaceModel model;
  double stereo_ms = 0.0;  ///< compute_disparity + triangulate, as summary.json's timing_ms.stereo
};

/// Render (objects at their scene poses) -> SGBM -> triangulate -> model, in `loop`.
inline SensedScene sense_scene(const Scene& scene, Loop& loop) {
  SensedScene out;
  out.scene = scene;
  LoopInputs inputs;
  inputs.scene = scene;
  LoopGiven given;
  given.settled.emplace();
  for (const auto& o : scene.objects) given.settled->X_WO.push_back(o.X_WO);
  LoopRequest request;
  request.last = Stage::Model;
  LoopResult r = loop.run(inputs, request, std::move(given));
  out.frame = std::move(*r.frame);
  out.stereo_ms = r.timing_ms[Stage::Stereo];
  out.model = std::move(*r.model);
  return out;
}

/// The three shipped grippers, flat, grooved, padded.
inline std::vector<GripperSpec> shipped_grippers() {
  std::vector<GripperSpec> g;
  for (const char* name : {"two_one_flat", "two_one_grooved", "two_one_padded"})
    g.push_back(load_gripper(std::string(GRASPCELL_SOURCE_DIR) + "/grippers/" + name + ".yaml"));
  return g;
}

}  // namespace graspcell::test
