graspcell_test(test_stereo SOURCES test_stereo.cpp test_stereo_render.cpp
               LIBS graspcell_stereo graspcell_render graspcell_parsing graspcell_scenegen opencv_imgproc)
include(${CMAKE_CURRENT_SOURCE_DIR}/refine_tests.cmake)
