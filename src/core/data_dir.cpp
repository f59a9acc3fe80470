#include "core/data_dir.hpp"

namespace graspcell {

std::filesystem::path data_dir() { return GRASPCELL_DATA_DIR; }

}  // namespace graspcell
