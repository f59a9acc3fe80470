// The bad-input catalogue: every malformed input must throw InputError naming
// the right file, 1-based line and dotted key, with a message that says what
// is wrong. Each row is a whole input written to a fresh temp dir.
#include <gtest/gtest.h>

#include <functional>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "parsing/load.hpp"
#include "shapes/mesh.hpp"
#include "test_files.hpp"

namespace graspcell {
namespace {

using testing::TempDir;

// Line numbers of kScene are referred to by the rows below.
const std::string kScene =
    "platform:\n"                                            // 1
    "  size: [0.6, 0.6]\n"                                   // 2
    "camera:\n"                                              // 3
    "  width: 640\n"                                         // 4
    "  height: 480\n"                                        // 5
    "  focal_length: 600\n"                                  // 6
    "  baseline: 0.06\n"                                     // 7
    "  pose:\n"                                              // 8
    "    position: [0, 0, 0.75]\n"                           // 9
    "    quaternion: [1, 0, 0, 0]\n"                         // 10
    "objects:\n"                                             // 11
    "  - shape: {type: box, size: [0.05, 0.05, 0.05]}\n"     // 12
    "    pose: {position: [0, 0, 0.03]}\n"                   // 13
    "    mass: 0.1\n";                                       // 14

const std::string kGripper =
    "interface: flat\n"                  // 1
    "finger:\n"                          // 2
    "  width: 0.02\n"                    // 3
    "  thickness: 0.008\n"               // 4
    "  length: 0.07\n"                   // 5
    "  spacing: 0.05\n"                  // 6
    "opening:\n"                         // 7
    "  min: 0.0\n"                       // 8
    "  max: 0.10\n"                      // 9
    "finger_force: 20\n"                 // 10
    "friction: 0.8\n"                    // 11
    "finger_mass: 0.05\n"                // 12
    "palm_size: [0.12, 0.14, 0.03]\n";   // 13

const std::string kWeights =
    "weights:\n"                   // 1
    "  clearance: 1\n"             // 2
    "  centroid_distance: 1\n"     // 3
    "  height: 1\n"                // 4
    "  angle_stddev: 1\n"          // 5
    "  clearance_deviation: 1\n"   // 6
    "  surface_contact: 1\n"       // 7
    "clearance_min: 0.003\n"       // 8
    "clearance_max: 0.03\n";       // 9

const std::string kProtocol =
    "time_step: 0.004\n"           // 1
    "lift_height: 0.1\n"           // 2
    "success_min_rise: 0.05\n"     // 3
    "settle:\n"                    // 4
    "  max_time: 4.0\n";           // 5

/// `base` with the first occurrence of `from` replaced by `to` (which must exist).
std::string sub(const std::string& base, const std::string& from, const std::string& to) {
  const auto at = base.find(from);
  if (at == std::string::npos) throw std::logic_error("test table: '" + from + "' not in base");
  std::string s = base;
  return s.replace(at, from.size(), to);
}

/// kScene without its objects (lines 11-14).
std::string scene_head() { return kScene.substr(0, kScene.find("objects:")); }

std::string many_objects(int n) {
  std::string s = scene_head() + "objects:\n";
  for (int i = 0; i < n; ++i) s += "  - {shape: {type: box, size: [0.01, 0.01, 0.01]}, pose: {position: [0, 0, 0.1]}, mass: 0.1}\n";
  return s;
}

enum class Loader { Scene, Gripper, Weights, Protocol, Mesh };

struct BadCase {
  std::string name;
  Loader loader;
  std::string text;  ///< content of the loaded file "main.yaml" (or "main.obj" for Mesh)
  std::vector<std::pair<std::string, std::string>> extra_files;
  int line;
  std::string key;
  std::string message;     ///< expected substring of InputError::message()
  std::string error_file;  ///< file the error names, relative to the temp dir; "" = the loaded file
  bool write_main = true;  ///< false: the loaded file is not created

  BadCase(std::string name_, Loader loader_, std::string text_,
          std::vector<std::pair<std::string, std::string>> extra_files_, int line_, std::string key_,
          std::string message_, std::string error_file_ = "", bool write_main_ = true)
      : name(std::move(name_)),
        loader(loader_),
        text(std::move(text_)),
        extra_files(std::move(extra_files_)),
        line(line_),
        key(std::move(key_)),
        message(std::move(message_)),
        error_file(std::move(error_file_)),
        write_main(write_main_) {}
};

const std::string kMissingCube = testing::cube_obj(0.1, true);

std::vector<BadCase> catalogue() {
  const std::string obj_mesh = "  - shape: {type: mesh, file: m.obj}\n    pose: {position: [0, 0, 0.1]}\n";
  return {
      // ---- files and syntax ----
      {"file not found", Loader::Scene, "", {}, 0, "", "file not found", "", false},
      {"directory", Loader::Scene, "", {}, 0, "", "not a regular file", "sub", false},
      {"empty file", Loader::Scene, "", {}, 0, "", "file is empty"},
      {"only comments", Loader::Scene, "# nothing here\n", {}, 0, "", "file is empty"},
      {"truncated flow list", Loader::Scene, "platform:\n  size: [0.6, 0.6\n", {}, 3, "", "YAML syntax error"},
      {"bad indentation", Loader::Scene, "platform:\n  size: [0.6, 0.6]\n thickness: 0.02\n", {}, 3, "",
       "YAML syntax error"},
      {"binary garbage", Loader::Scene, std::string("platform:\n\x7f" "ELF\x02\x01\x01\0\0\0\xff\xfe", 20), {}, 2,
       "", "binary data"},
      {"top level is a list", Loader::Scene, "- a\n- b\n", {}, 1, "", "top level must be a mapping"},
      {"top level is a scalar", Loader::Scene, "just text\n", {}, 1, "", "top level must be a mapping"},
      // ---- keys ----
      {"unknown top-level key", Loader::Scene, kScene + "colour: red\n", {}, 15, "colour", "unknown key 'colour'"},
      {"unknown top-level key suggests", Loader::Scene, kScene + "obstacle: []\n", {}, 15, "obstacle",
       "did you mean 'obstacles'?"},
      {"unknown nested key suggests", Loader::Scene, sub(kScene, "focal_length", "focal_lenght"), {}, 6,
       "camera.focal_lenght", "did you mean 'focal_length'?"},
      {"unknown key in an object", Loader::Scene, kScene + "    colour: [1, 0, 0]\n", {}, 15, "objects[0].colour",
       "unknown key 'colour'"},
      {"key of another shape type", Loader::Scene, sub(kScene, "0.05, 0.05]}", "0.05, 0.05], radius: 1}"), {}, 12,
       "objects[0].shape.radius", "unknown key 'radius'"},
      {"duplicate key", Loader::Scene, kScene + "platform:\n  size: [1, 1]\n", {}, 15, "platform", "duplicate key"},
      {"missing top-level key", Loader::Scene, sub(kScene, "platform:\n  size: [0.6, 0.6]\n", ""), {}, 1, "platform",
       "missing required key 'platform'"},
      {"missing nested key", Loader::Scene, sub(kScene, "  baseline: 0.06\n", ""), {}, 3, "camera.baseline",
       "missing required key 'baseline'"},
      {"missing object shape", Loader::Scene, sub(kScene, "  - shape: {type: box, size: [0.05, 0.05, 0.05]}\n    pose",
                                                 "  - pose"),
       {}, 12, "objects[0].shape", "missing required key 'shape'"},
      {"missing mass and density", Loader::Scene, sub(kScene, "    mass: 0.1\n", ""), {}, 12, "objects[0]",
       "missing mass or density"},
      {"both mass and density", Loader::Scene, kScene + "    density: 1000\n", {}, 15, "objects[0].density",
       "exactly one of mass or density"},
      {"missing camera pose", Loader::Scene, sub(kScene, "  pose:\n    position: [0, 0, 0.75]\n    quaternion: [1, 0, 0, 0]\n", ""),
       {}, 3, "camera", "missing pose or look_at"},
      // ---- types ----
      {"word for an integer", Loader::Scene, sub(kScene, "width: 640", "width: wide"), {}, 4, "camera.width",
       "expected an integer, got 'wide'"},
      {"fraction for an integer", Loader::Scene, sub(kScene, "width: 640", "width: 640.5"), {}, 4, "camera.width",
       "expected an integer"},
      {"word for a number", Loader::Scene, sub(kScene, "mass: 0.1", "mass: heavy"), {}, 14, "objects[0].mass",
       "expected a number, got 'heavy'"},
      {"quoted number", Loader::Scene, sub(kScene, "focal_length: 600", "focal_length: \"600\""), {}, 6,
       "camera.focal_length", "expected a number, got the string \"600\""},
      {"scalar for a list", Loader::Scene, sub(kScene, "size: [0.6, 0.6]", "size: 0.6"), {}, 2, "platform.size",
       "expected a list of 2 numbers, got '0.6'"},
      {"list of wrong length", Loader::Scene, sub(kScene, "position: [0, 0, 0.75]", "position: [0, 0.75]"), {}, 9,
       "camera.pose.position", "expected a list of 3 numbers, got 2"},
      {"mapping for a list", Loader::Scene, scene_head() + "objects: {a: 1}\n", {}, 11,
       "objects", "expected a list, got a mapping"},
      {"list for a mapping", Loader::Scene, sub(kScene, "pose: {position: [0, 0, 0.03]}", "pose: [0, 0, 0.03]"), {},
       13, "objects[0].pose", "expected a mapping"},
      {"null value", Loader::Scene, sub(kScene, "mass: 0.1", "mass:"), {}, 14, "objects[0].mass",
       "expected a number, got nothing"},
      // ---- numbers ----
      {"NaN", Loader::Scene, sub(kScene, "mass: 0.1", "mass: .nan"), {}, 14, "objects[0].mass",
       "expected a finite number, got .nan"},
      {"inf in a list", Loader::Scene, sub(kScene, "[0.05, 0.05, 0.05]", "[0.05, .inf, 0.05]"), {}, 12,
       "objects[0].shape.size[1]", "finite"},
      {"negative size", Loader::Scene, sub(kScene, "[0.05, 0.05, 0.05]", "[0.05, -0.05, 0.05]"), {}, 12,
       "objects[0].shape.size[1]", "-0.05 is out of range: must be in (0, 10]"},
      {"box 20 m long", Loader::Scene, sub(kScene, "[0.05, 0.05, 0.05]", "[20, 0.05, 0.05]"), {}, 12,
       "objects[0].shape.size[0]", "must be in (0, 10]"},
      {"zero mass", Loader::Scene, sub(kScene, "mass: 0.1", "mass: 0"), {}, 14, "objects[0].mass",
       "0 is out of range: must be > 0"},
      {"negative density", Loader::Scene, sub(kScene, "mass: 0.1", "density: -5"), {}, 14, "objects[0].density",
       "must be > 0"},
      {"negative friction", Loader::Scene, kScene + "    friction: -0.1\n", {}, 15, "objects[0].friction",
       "must be >= 0"},
      {"zero cylinder radius", Loader::Scene,
       sub(kScene, "{type: box, size: [0.05, 0.05, 0.05]}", "{type: cylinder, radius: 0, height: 0.1}"), {}, 12,
       "objects[0].shape.radius", "must be in (0, 5]"},
      {"colour above 1", Loader::Scene, kScene + "    texture: {colour: [1.5, 0, 0]}\n", {}, 15,
       "objects[0].texture.colour[0]", "must be in [0, 1]"},
      {"negative seed", Loader::Scene, kScene + "seed: -1\n", {}, 15, "seed", "expected a non-negative integer"},
      {"zero quaternion", Loader::Scene, sub(kScene, "quaternion: [1, 0, 0, 0]", "quaternion: [0, 0, 0, 0]"), {}, 10,
       "camera.pose.quaternion", "zero norm"},
      {"quaternion and rpy", Loader::Scene, sub(kScene, "[1, 0, 0, 0]\n", "[1, 0, 0, 0]\n    rpy: [3.14, 0, 0]\n"),
       {}, 11, "camera.pose.rpy", "not both"},
      {"bad shape type", Loader::Scene, sub(kScene, "type: box", "type: sphere"), {}, 12, "objects[0].shape.type",
       "unknown shape type 'sphere' (allowed: box, cylinder, mesh, shattered_cylinder, blob, l_bracket, tube, bottle)"},
      {"generated shape: tube wall not below radius", Loader::Scene,
       sub(kScene, "{type: box, size: [0.05, 0.05, 0.05]}", "{type: tube, radius: 0.02, height: 0.05, wall: 0.03}"),
       {}, 12, "objects[0].shape", "tube: wall 0.03 must be in (0, radius)"},
      {"generated shape: key of another kind", Loader::Scene,
       sub(kScene, "{type: box, size: [0.05, 0.05, 0.05]}", "{type: blob, size: [0.05, 0.05, 0.05], wall: 0.01}"),
       {}, 12, "objects[0].shape.wall", "unknown key 'wall'"},
      {"generated shape: missing dimension", Loader::Scene,
       sub(kScene, "{type: box, size: [0.05, 0.05, 0.05]}", "{type: shattered_cylinder, radius: 0.03}"), {}, 12,
       "objects[0].shape.height", "missing required key 'height'"},
      {"mesh collision file missing", Loader::Scene,
       sub(kScene, "{type: box, size: [0.05, 0.05, 0.05]}", "{type: mesh, file: cube.obj, collision: nope.obj}"),
       {{"cube.obj", testing::cube_obj(0.05)}}, 12, "objects[0].shape.collision", "file not found"},
      {"generated shape obstacle", Loader::Scene,
       kScene + "obstacles:\n  - shape: {type: tube, radius: 0.02, height: 0.05}\n    pose: {position: [0, 0, 0]}\n",
       {}, 16, "obstacles[0].shape.type", "(allowed: box, cylinder)"},
      // ---- camera ----
      {"camera looking up", Loader::Scene, sub(kScene, "quaternion: [1, 0, 0, 0]", "quaternion: [0, 0, 0, 1]"), {}, 8,
       "camera.pose", "does not see the platform"},
      {"camera axis misses the platform", Loader::Scene, sub(kScene, "position: [0, 0, 0.75]", "position: [2, 0, 0.75]"),
       {}, 8, "camera.pose", "outside the platform top"},
      {"camera below the platform", Loader::Scene, sub(kScene, "position: [0, 0, 0.75]", "position: [0, 0, -0.5]"), {},
       8, "camera.pose", "does not see the platform"},
      {"look_at away from the platform", Loader::Scene,
       sub(kScene, "  pose:\n    position: [0, 0, 0.75]\n    quaternion: [1, 0, 0, 0]\n",
           "  look_at: {eye: [0, 0, 0.5], target: [5, 0, 0.4]}\n"),
       {}, 8, "camera.look_at", "does not see the platform"},
      {"look_at target at eye", Loader::Scene,
       sub(kScene, "  pose:\n    position: [0, 0, 0.75]\n    quaternion: [1, 0, 0, 0]\n",
           "  look_at:\n    eye: [0, 0, 1]\n    target: [0, 0, 1]\n"),
       {}, 10, "camera.look_at.target", "coincides with eye"},
      {"zero width", Loader::Scene, sub(kScene, "width: 640", "width: 0"), {}, 4, "camera.width",
       "0 is out of range"},
      {"image over the pixel limit", Loader::Scene,
       sub(sub(kScene, "width: 640", "width: 8192"), "height: 480", "height: 4096"), {}, 5, "camera.height",
       "exceeds the limit of 16777216 px"},
      {"focal length and fov", Loader::Scene, sub(kScene, "  baseline", "  fov_deg: 60\n  baseline"), {}, 7,
       "camera.fov_deg", "exactly one of focal_length or fov_deg"},
      {"fov of 180 degrees", Loader::Scene, sub(kScene, "focal_length: 600", "fov_deg: 180"), {}, 6, "camera.fov_deg",
       "must be in (0, 180)"},
      {"far before near", Loader::Scene, sub(kScene, "  pose:", "  near: 1\n  far: 0.5\n  pose:"), {}, 9, "camera.far",
       "far (0.5) must be > near (1)"},
      {"principal point outside", Loader::Scene, sub(kScene, "  pose:", "  principal_point: [700, 240]\n  pose:"), {},
       8, "camera.principal_point", "outside the image"},
      // ---- sensor and model ----
      {"num_disparities not a multiple of 16", Loader::Scene, kScene + "sensor:\n  num_disparities: 50\n", {}, 16,
       "sensor.num_disparities", "50 must be a positive multiple of 16"},
      {"num_disparities zero", Loader::Scene, kScene + "sensor: {num_disparities: 0}\n", {}, 15,
       "sensor.num_disparities", "positive multiple of 16"},
      {"even block size", Loader::Scene, kScene + "sensor:\n  block_size: 4\n", {}, 16, "sensor.block_size",
       "4 must be odd"},
      {"P2 not above P1", Loader::Scene, kScene + "sensor:\n  p1_per_channel: 40\n  p2_per_channel: 32\n", {}, 17,
       "sensor.p2_per_channel", "P2 must be > P1"},
      {"disparity range wider than the image", Loader::Scene,
       sub(kScene, "width: 640", "width: 100") + "sensor: {num_disparities: 96, min_disparity: 16}\n", {}, 15,
       "sensor.num_disparities", "must be < camera.width (100)"},
      {"pre_filter_cap above 63", Loader::Scene, kScene + "sensor: {pre_filter_cap: 64}\n", {}, 15,
       "sensor.pre_filter_cap", "64 is out of range: must be in [1, 63]"},
      {"even sub-pixel window", Loader::Scene, kScene + "sensor: {subpixel_window: 8}\n", {}, 15,
       "sensor.subpixel_window", "8 must be 0 (off) or odd"},
      {"negative hole fill", Loader::Scene, kScene + "sensor: {max_hole_fill: -1}\n", {}, 15,
       "sensor.max_hole_fill", "must be in [0, 1000]"},
      {"edge trim too wide", Loader::Scene, kScene + "sensor: {edge_trim: 17}\n", {}, 15,
       "sensor.edge_trim", "must be in [0, 16]"},
      {"negative workspace height", Loader::Scene, kScene + "sensor: {workspace_height: -0.1}\n", {}, 15,
       "sensor.workspace_height", "must be in [0, 10]"},
      {"workspace below not a number", Loader::Scene, kScene + "sensor: {workspace_below: low}\n", {}, 15,
       "sensor.workspace_below", "number"},
      {"detail height negative", Loader::Scene, kScene + "sensor: {detail_height: -0.001}\n", {}, 15,
       "sensor.detail_height", "must be in [0, 1]"},
      {"detail margin fractional", Loader::Scene, kScene + "sensor: {detail_margin: 2.5}\n", {}, 15,
       "sensor.detail_margin", "integer"},
      {"projector density of one", Loader::Scene, kScene + "projector: {density: 1}\n", {}, 15,
       "projector.density", "must be in (0, 1)"},
      {"projector pitch zero", Loader::Scene, kScene + "projector: {dot_pitch: 0}\n", {}, 15,
       "projector.dot_pitch", "must be in (0, 0.1]"},
      {"projector offset of two numbers", Loader::Scene, kScene + "projector: {offset: [0.03, 0]}\n", {}, 15,
       "projector.offset", "3"},
      {"projector unknown key", Loader::Scene, kScene + "projector: {brightness: 2}\n", {}, 15,
       "projector.brightness", "unknown key"},
      {"colour band too wide", Loader::Scene, kScene + "model: {colour_band: 17}\n", {}, 15,
       "model.colour_band", "must be in [0, 16]"},
      {"unseen space not a bool", Loader::Scene, kScene + "model: {unseen_space: 2}\n", {}, 15,
       "model.unseen_space", "true or false"},
      {"zero RANSAC iterations", Loader::Scene, kScene + "model: {ransac_iterations: 0}\n", {}, 15,
       "model.ransac_iterations", "must be in [1, 1000000]"},
      {"negative cell size", Loader::Scene, kScene + "model:\n  cell_size: -0.002\n", {}, 16, "model.cell_size",
       "must be in (0, 1]"},
      {"unknown model key", Loader::Scene, kScene + "model:\n  layer_hight: 0.01\n", {}, 16, "model.layer_hight",
       "did you mean 'layer_height'?"},
      // ---- objects, obstacles, grippers ----
      {"10000 objects", Loader::Scene, many_objects(10000), {}, 11, "objects",
       "10000 objects exceed the limit of 200"},
      {"duplicate object names", Loader::Scene,
       scene_head() + "objects:\n"
                      "  - {name: cup, shape: {type: box, size: [0.1, 0.1, 0.1]}, pose: {position: [0, 0, 0.1]}, mass: 1}\n"
                      "  - {name: cup, shape: {type: box, size: [0.1, 0.1, 0.1]}, pose: {position: [0, 0, 0.3]}, mass: 1}\n",
       {}, 13, "objects[1].name", "duplicate name 'cup' (also objects[0])"},
      {"mesh obstacle", Loader::Scene,
       kScene + "obstacles:\n  - shape: {type: mesh, file: m.obj}\n    pose: {position: [0, 0, 0]}\n", {}, 16,
       "obstacles[0].shape.type", "allowed: box, cylinder)"},
      {"gripper file that does not exist", Loader::Scene, kScene + "grippers: [nothere.yaml]\n", {}, 15, "grippers[0]",
       "gripper file not found"},
      {"grippers not a list of strings", Loader::Scene, kScene + "grippers: [{a: 1}]\n", {}, 15, "grippers[0]",
       "expected a string, got a mapping"},
      {"bad gripper named by its own file", Loader::Scene, kScene + "grippers: [g.yaml]\n",
       {{"g.yaml", sub(kGripper, "interface: flat", "interface: soft")}}, 1, "interface", "unknown interface 'soft'",
       "g.yaml"},
      // ---- meshes (reported at the scene's file key) ----
      {"mesh file not found", Loader::Scene, scene_head() + "objects:\n" + obj_mesh + "    mass: 1\n", {}, 12,
       "objects[0].shape.file", "file not found"},
      {"mesh with no faces", Loader::Scene, scene_head() + "objects:\n" + obj_mesh + "    mass: 1\n",
       {{"m.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\n"}}, 12, "objects[0].shape.file", "mesh has no triangles"},
      {"mesh assimp cannot read", Loader::Scene,
       sub(scene_head() + "objects:\n" + obj_mesh + "    mass: 1\n", "m.obj", "m.off"), {{"m.off", "not an off file\n"}},
       12, "objects[0].shape.file", "assimp cannot read the mesh"},
      {"mesh 100 m wide", Loader::Scene, scene_head() + "objects:\n" + obj_mesh + "    mass: 1\n",
       {{"m.obj", testing::cube_obj(100.0)}}, 12, "objects[0].shape.file", "exceeds the limit of 10 m"},
      {"mesh scaled to 20 m", Loader::Scene,
       sub(scene_head() + "objects:\n" + obj_mesh + "    mass: 1\n", "file: m.obj", "file: m.obj, scale: 200"),
       {{"m.obj", testing::cube_obj(0.1)}}, 12, "objects[0].shape.file", "exceeds the limit of 10 m"},
      {"negative mesh scale", Loader::Scene,
       sub(scene_head() + "objects:\n" + obj_mesh + "    mass: 1\n", "file: m.obj", "file: m.obj, scale: -1"),
       {{"m.obj", testing::cube_obj(0.1)}}, 12, "objects[0].shape.scale", "must be > 0"},
      {"open mesh with density", Loader::Scene, scene_head() + "objects:\n" + obj_mesh + "    density: 1000\n",
       {{"m.obj", kMissingCube}}, 14, "objects[0].density", "open or non-manifold (4 edges"},
      {"load_mesh of a missing file", Loader::Mesh, "", {}, 0, "", "file not found", "", false},
      // ---- gripper files ----
      {"fingers cannot interlace", Loader::Gripper, sub(kGripper, "spacing: 0.05", "spacing: 0.03"), {}, 6,
       "finger.spacing", "fingers cannot interlace when closed"},
      {"opening min above max", Loader::Gripper, sub(kGripper, "min: 0.0", "min: 0.2"), {}, 8, "opening.min",
       "opening min (0.2) must be < max (0.1)"},
      {"bad interface enum", Loader::Gripper, sub(kGripper, "interface: flat", "interface: soft"), {}, 1, "interface",
       "unknown interface 'soft' (allowed: flat, grooved, padded)"},
      {"palm too small", Loader::Gripper, sub(kGripper, "[0.12, 0.14, 0.03]", "[0.12, 0.1, 0.03]"), {}, 13,
       "palm_size", "too small to carry the fingers"},
      {"gripper missing force", Loader::Gripper, sub(kGripper, "finger_force: 20\n", ""), {}, 1, "finger_force",
       "missing required key 'finger_force'"},
      {"negative finger mass", Loader::Gripper, sub(kGripper, "finger_mass: 0.05", "finger_mass: -1"), {}, 12,
       "finger_mass", "must be in (0, 100]"},
      // ---- weights files ----
      {"all-zero weights", Loader::Weights,
       "weights:\n  clearance: 0\n  centroid_distance: 0\n  height: 0\n  angle_stddev: 0\n"
       "  clearance_deviation: 0\n  surface_contact: 0\n",
       {}, 1, "weights", "sum of weights must be > 0"},
      {"clearance_min not below clearance_max", Loader::Weights, sub(kWeights, "clearance_min: 0.003", "clearance_min: 0.03"),
       {}, 8, "clearance_min", "clearance_min (0.03) must be < clearance_max (0.03)"},
      {"negative weight", Loader::Weights, sub(kWeights, "height: 1", "height: -1"), {}, 4, "weights.height",
       "must be >= 0"},
      {"misspelt weight", Loader::Weights, sub(kWeights, "  clearance: 1", "  clearence: 1"), {}, 2,
       "weights.clearence", "did you mean 'clearance'?"},
      // ---- protocol files ----
      {"zero time step", Loader::Protocol, sub(kProtocol, "time_step: 0.004", "time_step: 0"), {}, 1, "time_step",
       "must be in (0, 0.1]"},
      {"rise above the lift", Loader::Protocol, sub(kProtocol, "success_min_rise: 0.05", "success_min_rise: 0.5"), {}, 3,
       "success_min_rise", "must be <= lift_height (0.1)"},
      {"misspelt settle key", Loader::Protocol, sub(kProtocol, "max_time", "max_tme"), {}, 5, "settle.max_tme",
       "did you mean 'max_time'?"},
      {"rest duration beyond max time", Loader::Protocol, kProtocol + "  rest_duration: 5\n", {}, 6,
       "settle.rest_duration", "rest_duration (5) must be <= max_time (4)"},
      {"unknown plan key", Loader::Weights, kWeights + "plan:\n  rays: 3\n", {}, 11, "plan.rays", "unknown key 'rays'"},
      {"zero pad rays", Loader::Weights, kWeights + "plan: {pad_rays_along: 0}\n", {}, 10, "plan.pad_rays_along",
       "must be in [1, 1000]"},
      {"fractional solver iterations", Loader::Protocol, kProtocol + "solver_iterations: 2.5\n", {}, 6,
       "solver_iterations", "expected an integer"},
  };
}

void load(Loader loader, const std::filesystem::path& file) {
  switch (loader) {
    case Loader::Scene:
      load_scene(file);
      return;
    case Loader::Gripper:
      load_gripper(file);
      return;
    case Loader::Weights:
      load_weights(file);
      return;
    case Loader::Protocol:
      load_protocol(file);
      return;
    case Loader::Mesh:
      load_mesh(file, 1.0);
      return;
  }
}

TEST(BadInput, CatalogueHasAtLeastFortyCases) { EXPECT_GE(catalogue().size(), 40u); }

TEST(BadInput, EveryCaseNamesFileLineKeyAndMessage) {
  for (const BadCase& c : catalogue()) {
    SCOPED_TRACE(c.name);
    TempDir dir;
    std::filesystem::create_directory(dir.path() / "sub");
    for (const auto& [name, text] : c.extra_files) dir.write(name, text);
    const std::filesystem::path main =
        c.error_file == "sub" ? dir.path() / "sub" : dir.path() / (c.loader == Loader::Mesh ? "main.obj" : "main.yaml");
    if (c.write_main) dir.write(main.filename().string(), c.text);
    const std::filesystem::path expected_file =
        c.error_file.empty() || c.error_file == "sub" ? main : dir.path() / c.error_file;
    try {
      load(c.loader, main);
      ADD_FAILURE() << "no InputError thrown";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file().lexically_normal(), expected_file.lexically_normal()) << e.what();
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
      // what() is "FILE[:LINE]: [KEY: ]MESSAGE".
      const std::string prefix = e.file().string() + (c.line > 0 ? ":" + std::to_string(c.line) : "") + ": " +
                                 (c.key.empty() ? "" : c.key + ": ");
      EXPECT_EQ(std::string(e.what()), prefix + e.message());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
    }
  }
}

// Deterministic mutations of a valid scene (byte flips, insertions,
// truncations): each either loads or throws InputError, nothing else.
TEST(BadInput, MutatedScenesThrowOnlyInputError) {
  TempDir dir;
  std::mt19937_64 rng(20261212);
  const std::string alphabet = " \n\t:-[]{},.#&*!|>'\"0123456789eE+nanifxyz";
  int rejected = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string text = kScene + "sensor: {num_disparities: 64}\nobstacles: []\n";
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % text.size();
      const char c = alphabet[rng() % alphabet.size()];
      switch (rng() % 4) {
        case 0: text[at] = c; break;
        case 1: text.insert(at, 1, c); break;
        case 2: text.erase(at, 1); break;
        default: text.resize(at); break;
      }
      if (text.empty()) text = "x";
    }
    const auto file = dir.write("m.yaml", text);
    try {
      load_scene(file);
    } catch (const InputError& error) {
      ++rejected;
      EXPECT_EQ(error.file(), file);
      EXPECT_GE(error.line(), 0);
      EXPECT_FALSE(error.message().empty());
    } catch (const std::exception& other) {
      ADD_FAILURE() << "not an InputError: " << other.what() << "\n--- input ---\n" << text;
    }
  }
  EXPECT_GT(rejected, 100);  // most mutations break something
}

TEST(BadInput, ObjectCountAtTheLimitLoads) {
  TempDir dir;
  EXPECT_EQ(load_scene(dir.write("s.yaml", many_objects(Limits::max_objects))).objects.size(),
            static_cast<size_t>(Limits::max_objects));
}

}  // namespace
}  // namespace graspcell
