add_library(graspcell_render render.cpp shading.cpp tessellate.cpp)
target_include_directories(graspcell_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# OSMesa only: linking libGL as well would route GL calls to the wrong library.
target_link_libraries(graspcell_render
  PUBLIC graspcell_scene opencv_core
  PRIVATE PkgConfig::OSMESA)
graspcell_warnings(graspcell_render)
