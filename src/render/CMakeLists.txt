add_library(graspcell_render render.cpp shading.cpp tessellate.cpp)
graspcell_library(graspcell_render)
# OSMesa only: linking libGL as well would route GL calls to the wrong library.
target_link_libraries(graspcell_render
  PUBLIC graspcell_scene opencv_core
  PRIVATE PkgConfig::OSMESA)
graspcell_warnings(graspcell_render)
