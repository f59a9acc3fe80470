#pragma once
// Runs the real graspcell executable (GRASPCELL_EXE) for the end-to-end tests.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace graspcell::testing {

/// A whole file's bytes ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Exit status (-1 if killed) and captured output of one run.
struct Result {
  int status = -1;
  std::string out, err;
};

/// Runs `graspcell ARGS`, capturing stdout and stderr through files in `dir`.
inline Result run_graspcell(const std::string& args, const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string command = std::string(GRASPCELL_EXE) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(out), slurp(err)};
}

}  // namespace graspcell::testing
