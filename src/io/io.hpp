#pragma once
/// File formats and atomic output. Every output goes to a temporary file in
/// the target's folder, is flushed to disk, then renamed over the target, so
/// a killed run leaves either the old file or the complete new one.
#include <filesystem>
#include <functional>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "core/params.hpp"
#include "geometry/geometry.hpp"
#include "scene/scene.hpp"

namespace graspcell {

/// Calls `write(tmp)` to write a temporary file beside `target` (same
/// extension, so extension-driven writers work), fsyncs it and renames it to
/// `target`. On any exception the temporary file is removed and the error
/// rethrown; `target` is untouched.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& tmp)>& write);

/// Writes text atomically.
void write_text(const std::filesystem::path& target, const std::string& text);

/// Writes JSON (2-space indented, trailing newline) atomically.
void write_json(const std::filesystem::path& target, const nlohmann::json& value);

/// Writes a criteria weights file (weights_yaml, parsing/load.hpp) atomically;
/// load_weights and load_plan_params read back exactly `weights` and `plan`.
void save_weights(const std::filesystem::path& target, const CriteriaWeights& weights, const PlanParams& plan,
                  const std::string& header = "");

/// Reads a JSON file. Throws InputError naming the file (and line) on failure.
nlohmann::json read_json(const std::filesystem::path& file);

/// One line of a JSON Lines file: its value and its 1-based line number.
struct JsonLine {
  nlohmann::json value;
  int line = 0;
};

/// Reads JSON Lines (results.jsonl) from `in`, named `name` in messages: one
/// JSON object per line; blank lines (spaces, tabs, CR) are skipped. A last
/// line without its newline is a write cut short (what kill -9 leaves): it is
/// dropped, "NAME:LINE: warning: ..." goes to `warn` and `truncated` (if
/// given) is set. Any other line that is not a JSON object throws
/// InputError(name, line, "", ...).
std::vector<JsonLine> read_json_lines(std::istream& in, const std::filesystem::path& name, std::ostream& warn,
                                      bool* truncated = nullptr);

/// read_json_lines of a file. Throws InputError if it cannot be opened.
std::vector<JsonLine> read_json_lines(const std::filesystem::path& file, std::ostream& warn,
                                      bool* truncated = nullptr);

/// Writes an image (PNG: 8-bit 1/3 channel or 16-bit 1 channel) atomically.
void write_image(const std::filesystem::path& target, const cv::Mat& image);

/// Reads an image unchanged (8/16-bit). Throws InputError if unreadable.
cv::Mat read_image(const std::filesystem::path& file);

/// Writes a single-channel CV_32F image as Middlebury PFM ("Pf", little-endian,
/// rows bottom to top), atomically.
void write_pfm(const std::filesystem::path& target, const cv::Mat& image);

/// Reads a 1-channel PFM ("Pf", either endianness) into CV_32F, row 0 at the
/// top. Throws InputError on a malformed or truncated file.
cv::Mat read_pfm(const std::filesystem::path& file);

/// Writes a point cloud as binary little-endian PLY (x y z float; red green
/// blue uchar when the cloud has colours), atomically.
void write_ply(const std::filesystem::path& target, const PointCloud& cloud);

/// Reads a PLY point cloud (binary little-endian or ASCII; float/double x y z,
/// optional uchar red green blue). Throws InputError on malformed input.
PointCloud read_ply(const std::filesystem::path& file);

/// Reads a PCD point cloud (PCL format 0.7, DATA ascii or binary; not
/// binary_compressed): fields x y z of TYPE F, SIZE 4 or 8, COUNT 1, any other
/// fields skipped; NaN points (an organised cloud's holes) are dropped. No
/// colours or pixels. Throws InputError on malformed input.
PointCloud read_pcd(const std::filesystem::path& file);

/// Writes the rig as OpenCV FileStorage YAML: image_width, image_height,
/// camera_matrix (K), distortion_coefficients (zeros), baseline (m),
/// projection matrices P1/P2 of the rectified pair, and the left camera pose
/// T_world_left (4x4, X_WL), atomically.
void write_camera(const std::filesystem::path& target, const CameraRig& rig);

/// Reads a camera file written by write_camera (or any FileStorage file with
/// image_width, image_height, camera_matrix, baseline and optional
/// T_world_left; identity pose if absent). Throws InputError.
CameraRig read_camera(const std::filesystem::path& file);

/// The same from the text of such a file (YAML, XML or JSON, told by its
/// first characters), as a request carries it; InputErrors name `name`.
CameraRig parse_camera(const std::string& text, const std::filesystem::path& name);

}  // namespace graspcell
