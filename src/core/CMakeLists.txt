# The core every layer may use: worker pool, clock, data paths (docs/architecture.md).
add_library(graspcell_core worker_pool.cpp data_dir.cpp)
target_include_directories(graspcell_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_core PUBLIC Threads::Threads)
graspcell_warnings(graspcell_core)
