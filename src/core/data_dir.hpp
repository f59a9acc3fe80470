#pragma once
/// Where the shipped data files are found: the default grippers (grippers/),
/// criteria weights and lift protocol (scenes/config/) and the example scenes.
/// Resolved at run time, so the same binary works in its build tree and in an
/// installed prefix that has been moved elsewhere (docs/cli.md, "Data folder").
#include <filesystem>

namespace graspcell {

/// Name of the marker file CMake writes into the top of a build tree at
/// configure time; its one line is the absolute source folder.
inline constexpr const char* kBuildTreeMarker = "graspcell-data-dir";

/// The folder holding the shipped grippers/ and scenes/ (absolute), the first of:
///  1. `$GRASPCELL_DATA_DIR`, when set (an explicit override; it must be such
///     a folder, there is no fall-back);
///  2. the install layout: `<prefix>/share/graspcell` for the running
///     executable `<prefix>/bin/<exe>`, or for the shared object this code is
///     linked into, `<prefix>/lib/python3/dist-packages/<module>.so`;
///  3. the build tree: the folder named in `kBuildTreeMarker` found in that
///     binary's folder or the nearest folder above it (build/graspcell,
///     build/tests/<stage>/test_x, build/benchmarks/bench_x,
///     build/python/<module>.so).
/// The executable is /proc/self/exe, the shared object the one dladdr names
/// (Linux). Reads the environment and the file system on every call; nothing
/// is cached.
/// @throws std::runtime_error naming every place looked in when none holds
///         both grippers/ and scenes/.
std::filesystem::path data_dir();

}  // namespace graspcell
