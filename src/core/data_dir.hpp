#pragma once
/// Where the shipped default files (grippers/, scenes/config/) are found.
#include <filesystem>

namespace graspcell {

/// The folder holding the shipped grippers/ and scenes/ (absolute).
std::filesystem::path data_dir();

}  // namespace graspcell
