#pragma once
/// Seeded scene generation (`graspcell generate`): random "unknown objects"
/// from the procedural generators or from a mesh directory, placed apart or
/// dropped into a pile, some wrapped in plastic bags.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/errors.hpp"

namespace graspcell {

/// What to generate. Every field has a usable default.
struct GenerateOptions {
  std::uint64_t seed = 0;        ///< fixes everything: same options, same file
  int objects = 1;               ///< number of objects, >= 1
  bool pile = false;             ///< drop them from above into one pile (else placed apart, not touching)
  double bagged_fraction = 0.0;  ///< share of objects wrapped in a bag, [0, 1]
  std::vector<std::string> kinds;   ///< generator kinds drawn from (empty: all of them)
  std::filesystem::path mesh_dir;   ///< if not empty: meshes drawn from every assimp-readable file in it (metres)
  double mesh_fraction = 1.0;       ///< with mesh_dir: share of objects that are meshes, [0, 1]
  /// With mesh_dir: only meshes of these names are drawn (mesh_names_in);
  /// each must name one there. Empty: every mesh in mesh_dir.
  std::vector<std::string> mesh_names;
  std::vector<std::filesystem::path> grippers;  ///< gripper files written into the scene (empty: the default set)
  bool projector = false;        ///< write `projector: {}` (active stereo, default dots)
  double focal_length = 925.0;   ///< px, the rig's focal length (640 x 480 images), > 0 (docs/sensing.md, "The rig")
  double baseline = 0.06;        ///< m, the rig's stereo baseline, (0, 1]
  /// Procedural objects' lengths are scaled by a factor drawn uniformly from
  /// [scale_min, scale_max] (each in [generated_scale_min, generated_scale_max],
  /// min <= max): tiny parts below 1. Drawn only when the two differ.
  double scale_min = 1.0;
  double scale_max = 1.0;
  /// [0, 1]: probability that a procedural object is drawn thin: a box as a
  /// 2-6 mm plate, a cylinder as a 3-8 mm disc, a blob 6-12 mm high, an
  /// L-bracket of 2-4 mm plates, a tube or shattered cylinder with a 1-2 mm
  /// wall (before scale_min..max); a bottle is never thin. Drawn only when > 0.
  double thin_fraction = 0.0;
};

/// The range GenerateOptions::scale_min and scale_max must lie in.
inline constexpr double generated_scale_min = 0.2;
inline constexpr double generated_scale_max = 2.0;

/// Size of a generated scene's images (px).
inline constexpr int generated_image_width = 640;
inline constexpr int generated_image_height = 480;

/// The SGBM disparity search range (px) a generated scene gets for its rig:
/// from 3 x the camera's height above the platform (0.75 m) down to 0.3 m
/// above the platform, widened to multiples of 16. f = 600 px, B = 0.06 m
/// give min 16, num 64.
struct DisparityRange {
  int min_disparity = 0;    ///< px
  int num_disparities = 0;  ///< px, a positive multiple of 16
};

/// generate_scene_yaml's disparity range for focal length `focal_length`
/// (px) and baseline `baseline` (m).
DisparityRange generated_disparity_range(double focal_length, double baseline);

/// Why a generated scene cannot have the rig of focal length `focal_length`
/// (px, > 0) and baseline `baseline` (m, > 0): its disparity range does not
/// fit the image (`baseline` true), or both cameras see less than 0.10 x
/// 0.10 m of the platform 0.15 m above it (`baseline` false).
struct RigProblem {
  bool baseline = false;  ///< the baseline's fault (else the focal length's)
  std::string message;
};

/// The rig's problem, or none if generate_scene_yaml can use it.
std::optional<RigProblem> generated_rig_problem(double focal_length, double baseline);

/// The procedural generator kinds: box, cylinder, shattered_cylinder, blob,
/// l_bracket, tube, bottle.
const std::vector<std::string>& generator_kinds();

/// The names of the meshes generate_scene_yaml draws from `dir`, sorted by
/// file path: a mesh's folder name when it has a folder of its own (YCB's
/// <Name>/textured_simple_reoriented.obj), else its file stem. Throws
/// InputError on `--mesh-dir` when `dir` is not a directory or holds no mesh.
std::vector<std::string> mesh_names_in(const std::filesystem::path& dir);

/// generate_scene_yaml's error (on `--objects`) when the objects, placed
/// apart, do not fit where the cameras see them: a draw that another seed
/// may lay out (an experiment draws its scene again, docs/experiments.md).
class LayoutDoesNotFit : public InputError {
 public:
  using InputError::InputError;
};

/// The scene file text (YAML, docs/formats.md) for `options`; deterministic.
/// Throws InputError (core/errors.hpp) naming the option on bad options or an
/// unreadable mesh directory, LayoutDoesNotFit when the objects placed apart
/// do not fit.
std::string generate_scene_yaml(const GenerateOptions& options);

}  // namespace graspcell
