#pragma once
/// The errors and resource limits every layer shares: bad user input is an
/// InputError naming file, line and key; Limits are the documented bounds on
/// what an input file may ask for (docs/formats.md).
#include <filesystem>
#include <stdexcept>
#include <string>

namespace graspcell {

/// Bad user input. what() reads "FILE:LINE: KEY: MESSAGE" (LINE is 1-based;
/// 0 and omitted when unknown, e.g. a missing file). The CLI exits 2 on it.
class InputError : public std::runtime_error {
 public:
  InputError(std::filesystem::path file, int line, std::string key, std::string message);
  const std::filesystem::path& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& message() const { return message_; }

 private:
  std::filesystem::path file_;
  int line_;
  std::string key_;
  std::string message_;
};

/// Message helpers of the loaders.
namespace detail {

/// Formats a number for an InputError message (12 significant digits, e.g. 0.1, 1e+20).
std::string fmt(double v);

}  // namespace detail

/// Documented resource limits (docs/formats.md).
struct Limits {
  static constexpr int max_objects = 200;
  static constexpr int max_obstacles = 100;
  static constexpr long max_mesh_triangles = 500000;
  static constexpr int max_image_pixels = 4096 * 4096;
  static constexpr double max_extent = 10.0;  ///< m: largest extent of any body or mesh after scaling
  static constexpr long max_candidates = 200000;  ///< grasp candidates per plan (segments x 2 x grippers)
};

}  // namespace graspcell
