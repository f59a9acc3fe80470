#pragma once
/// Public part of graspcell_parsing: the YAML reader every graspcell input file
/// is read with (scene, gripper, weights and protocol files in parsing/load.hpp;
/// experiment files in graspcell_experiment), so that all of them report bad
/// input alike. A Reader is a YAML node together with its file, 1-based line
/// and dotted key path; a loader is a short declarative list of reads, and
/// every bad value throws InputError(file, line, key, message)
/// (core/errors.hpp). yaml-cpp stays an implementation detail: nothing here
/// needs its headers.
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace YAML {
class Node;
}

namespace graspcell {

/// Message helpers of graspcell_parsing's loaders, not part of the reader.
namespace detail {

/// Levenshtein distance, for "did you mean" suggestions.
int edit_distance(const std::string& a, const std::string& b);

}  // namespace detail

namespace yaml {

/// An interval of allowed numbers, each end open or closed (±inf for none).
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  /// Any finite number.
  static Range any() { return {}; }
  /// (0, hi].
  static Range positive(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, true, false}; }
  /// [0, hi].
  static Range non_negative(double hi = std::numeric_limits<double>::infinity()) { return {0.0, hi, false, false}; }
  /// [lo, hi].
  static Range closed(double lo, double hi) { return {lo, hi, false, false}; }
  /// (lo, hi).
  static Range open(double lo, double hi) { return {lo, hi, true, true}; }

  bool contains(double v) const;
  /// "> 0", ">= 0", "in [0, 1]", "in (0, 10]".
  std::string text() const;
};

/// A node of a YAML document being read. Cheap to copy.
class Reader {
 public:
  /// Reads and parses a file whose top level must be a mapping. Throws
  /// InputError on a missing, unreadable, binary, empty or malformed file.
  static Reader open(const std::filesystem::path& file);
  /// As open(file), but the relative paths in it resolve from `folder`
  /// (folder()), not from the file's own folder: a file read as if it lay there.
  static Reader open(const std::filesystem::path& file, const std::filesystem::path& folder);

  const std::filesystem::path& file() const { return file_; }
  /// Where relative paths in the file resolve: its own folder unless open() was given another.
  const std::filesystem::path& folder() const { return folder_; }
  /// Dotted key path of this node ("" for the top level).
  const std::string& path() const { return path_; }
  /// 1-based line of this node.
  int line() const { return line_; }
  /// True if this node is a mapping (key: value).
  bool is_mapping() const;

  /// Throws unless this is a mapping whose keys are all in `allowed` (and
  /// none repeated); an unknown key gets the closest allowed key suggested.
  void keys(std::initializer_list<const char*> allowed) const;

  bool has(const std::string& key) const;
  /// The value of a required key (throws if missing).
  Reader at(const std::string& key) const;
  /// The value of an optional key.
  std::optional<Reader> find(const std::string& key) const;
  /// The value of a required key that must be a mapping.
  Reader mapping(const std::string& key) const;
  /// Path of a child key, for messages.
  std::string child_path(const std::string& key) const;
  /// Line of a child key if present, else of this mapping.
  int line_of(const std::string& key) const;

  /// This node as a finite number in `range`.
  double as_number(const Range& range) const;
  /// This node as an integer in [lo, hi].
  long long as_integer(long long lo, long long hi) const;
  /// This node as a non-negative 64-bit integer.
  std::uint64_t as_uint64() const;
  /// This node as a scalar string.
  std::string as_string() const;
  /// This node as a list of exactly n finite numbers, each in `range`.
  Eigen::VectorXd as_vector(int n, const Range& range) const;
  /// This node as a list (null counts as empty).
  std::vector<Reader> as_list() const;
  /// Requires a mapping.
  void require_mapping() const;

  double number(const std::string& key, const Range& range) const { return at(key).as_number(range); }
  double number(const std::string& key, double fallback, const Range& range) const;
  int integer(const std::string& key, int fallback, long long lo, long long hi) const;
  std::string string(const std::string& key, const std::string& fallback) const;
  /// `true` or `false` (anything else is an error at the key), or `fallback` if absent.
  bool boolean(const std::string& key, bool fallback) const;

  /// Throws InputError at this node.
  [[noreturn]] void fail(const std::string& message) const;
  /// Throws InputError at a child key (or at this mapping if it is absent).
  [[noreturn]] void fail_at(const std::string& key, const std::string& message) const;

 private:
  Reader(std::filesystem::path file, const YAML::Node& node, std::string path, int line);
  std::string describe() const;

  std::filesystem::path file_;
  std::filesystem::path folder_;
  std::shared_ptr<const YAML::Node> node_;  ///< never null; shared, so a Reader stays cheap to copy
  std::string path_;
  int line_ = 0;
};

}  // namespace yaml
}  // namespace graspcell
