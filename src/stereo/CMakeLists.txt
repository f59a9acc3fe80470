add_library(graspcell_stereo stereo.cpp coarse_to_fine.cpp refine.cpp fattening.cpp)
target_include_directories(graspcell_stereo PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_stereo PUBLIC graspcell_scene opencv_core PRIVATE opencv_imgproc opencv_calib3d)
graspcell_warnings(graspcell_stereo)
