#include "core/data_dir.hpp"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspcell {
namespace {

namespace fs = std::filesystem;

bool is_data_dir(const fs::path& dir) {
  std::error_code ec;
  return fs::is_directory(dir / "grippers", ec) && fs::is_directory(dir / "scenes", ec);
}

fs::path running_executable() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the graspcell data folder: /proc/self/exe: " + ec.message());
  return exe;
}

/// A binary this code runs in and where its data folder would be installed.
struct RunningBinary {
  fs::path file;
  fs::path installed;  ///< <prefix>/share/graspcell
};

/// The binaries this code runs in, in the order they are asked: the shared
/// object it is linked into, if it is one (the Python module,
/// <prefix>/lib/python3/dist-packages/graspcell*.so), then the executable
/// (<prefix>/bin/<exe>).
std::vector<RunningBinary> running_binaries() {
  std::vector<RunningBinary> binaries;
  Dl_info info{};
  link_map* map = nullptr;
  // The main program's link map has an empty name; a shared object's names its file.
  if (dladdr1(reinterpret_cast<void*>(&is_data_dir), &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) != 0 &&
      map != nullptr && map->l_name != nullptr && map->l_name[0] != '\0') {
    std::error_code ec;
    const fs::path object = fs::canonical(map->l_name, ec);
    const fs::path prefix = object.parent_path().parent_path().parent_path().parent_path();
    if (!ec) binaries.push_back({object, prefix / "share" / "graspcell"});
  }
  const fs::path exe = running_executable();
  binaries.push_back({exe, exe.parent_path().parent_path() / "share" / "graspcell"});
  return binaries;
}

/// The build-tree marker file at or nearest above `dir`; empty when there is none.
fs::path find_marker(fs::path dir) {
  for (;; dir = dir.parent_path()) {
    std::error_code ec;
    if (fs::is_regular_file(dir / kBuildTreeMarker, ec)) return dir / kBuildTreeMarker;
    if (dir == dir.root_path() || dir.empty()) return {};
  }
}

}  // namespace

fs::path data_dir() {
  const char* env = std::getenv("GRASPCELL_DATA_DIR");
  if (env && *env) {
    if (is_data_dir(env)) return fs::absolute(env);
    throw std::runtime_error(std::string("GRASPCELL_DATA_DIR=") + env +
                             " is not a graspcell data folder (one holding grippers/ and scenes/)");
  }
  std::string looked;
  for (const RunningBinary& binary : running_binaries()) {
    if (is_data_dir(binary.installed)) return binary.installed;
    const fs::path marker = find_marker(binary.file.parent_path());
    std::string built;
    if (!marker.empty() && std::getline(std::ifstream(marker), built) && is_data_dir(built)) return built;
    const std::string build_tree = marker.empty() ? "no " + std::string(kBuildTreeMarker) + " file in " +
                                                        binary.file.parent_path().string() + " or above"
                                                  : marker.string() + " names '" + built + "', which is not one";
    looked += binary.installed.string() + " (install layout of " + binary.file.string() + ", not one); build tree (" +
              build_tree + "); ";
  }
  throw std::runtime_error("no graspcell data folder (one holding grippers/ and scenes/); looked in: "
                           "GRASPCELL_DATA_DIR (not set); " + looked + "set GRASPCELL_DATA_DIR to the folder");
}

}  // namespace graspcell
