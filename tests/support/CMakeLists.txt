# Helpers shared by the tests and the benchmarks (not part of graspcell).
# The Middlebury pairs (GRASPCELL_REAL_DATA): tests/stereo/refine_test.cpp and
# benchmarks/bench_middlebury.cpp.
add_library(graspcell_middlebury middlebury.cpp)
target_include_directories(graspcell_middlebury PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_middlebury PUBLIC opencv_core PRIVATE graspcell_io opencv_imgproc)
graspcell_warnings(graspcell_middlebury)
