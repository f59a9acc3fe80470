# The core every layer may use: errors and limits, seeds, parameter structs,
# the Grasp type, worker pool, clock, data paths, number text, intervals (docs/architecture.md).
add_library(graspcell_core errors.cpp worker_pool.cpp data_dir.cpp numbers.cpp stats.cpp)
target_include_directories(graspcell_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Eigen: grasp.hpp's pose (header only).
target_link_libraries(graspcell_core PUBLIC Eigen3::Eigen Threads::Threads)
graspcell_warnings(graspcell_core)
