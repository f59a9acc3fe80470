# Refined stereo matcher (stereo/refine.hpp); include() from tests/stereo/CMakeLists.txt.
graspcell_test(test_stereo_refine SOURCES refine_test.cpp LIBS graspcell_stereo graspcell_io graspcell_middlebury)
