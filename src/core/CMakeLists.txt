# The core every layer may use: worker pool, clock, data paths, number text (docs/architecture.md).
add_library(graspcell_core worker_pool.cpp data_dir.cpp numbers.cpp)
target_include_directories(graspcell_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_core PUBLIC Threads::Threads)
target_compile_definitions(graspcell_core PRIVATE GRASPCELL_DATA_DIR="${GRASPCELL_DATA_DIR}")
graspcell_warnings(graspcell_core)
