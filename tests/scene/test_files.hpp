#pragma once
/// Test helpers: a unique temporary directory (mkdtemp), removed on
/// destruction, and the shipped files' paths.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace graspcell::testing {

/// A fresh directory under the system temp dir, deleted with its contents.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "graspcell_scene_XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Writes `text` (bytes as given) to `name` in the directory; returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path file = path_ / name;
    std::ofstream out(file, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + file.string());
    return file;
  }

 private:
  std::filesystem::path path_;
};

/// A shipped file of the source tree.
inline std::filesystem::path source_file(const std::string& relative) {
  return std::filesystem::path(GRASPCELL_SOURCE_DIR) / relative;
}

/// An axis-aligned cube of side `side` (m) centred at the origin, as OBJ text,
/// triangles CCW seen from outside; `drop_top` leaves the +z face out (open).
inline std::string cube_obj(double side, bool drop_top = false) {
  const double h = side / 2;
  std::string s;
  for (int i = 0; i < 8; ++i) {
    s += "v " + std::to_string(i & 1 ? h : -h) + " " + std::to_string(i & 2 ? h : -h) + " " +
         std::to_string(i & 4 ? h : -h) + "\n";
  }
  // Vertex i has x = bit 0, y = bit 1, z = bit 2 (1-based in OBJ).
  const char* faces[] = {"f 1 3 4\nf 1 4 2\n",   // -z
                         "f 5 6 8\nf 5 8 7\n",   // +z
                         "f 1 2 6\nf 1 6 5\n",   // -y
                         "f 3 7 8\nf 3 8 4\n",   // +y
                         "f 1 5 7\nf 1 7 3\n",   // -x
                         "f 2 4 8\nf 2 8 6\n"};  // +x
  for (int f = 0; f < 6; ++f) {
    if (drop_top && f == 1) continue;
    s += faces[f];
  }
  return s;
}

}  // namespace graspcell::testing
