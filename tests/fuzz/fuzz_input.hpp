#pragma once
// Shared by the libFuzzer targets: the loaders read files, so each input is
// written to a per-process file first (in /dev/shm when there is one).
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace graspcell::fuzz {

/// Writes the fuzz input to a file with the given extension and returns its path.
inline std::filesystem::path input_file(const std::uint8_t* data, size_t size, const std::string& extension) {
  const std::filesystem::path dir = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
  const std::filesystem::path file = dir / ("graspcell_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
  return file;
}

}  // namespace graspcell::fuzz
