# The one loop over the stages (docs/architecture.md): every front end runs it.
add_library(graspcell_loop loop.cpp select.cpp given_grasps.cpp)
graspcell_library(graspcell_loop)
target_link_libraries(graspcell_loop
  PUBLIC graspcell_scene graspcell_render graspcell_model graspcell_plan graspcell_physics
         graspcell_records graspcell_rank nlohmann_json::nlohmann_json opencv_core
  PRIVATE graspcell_core graspcell_io graspcell_parsing graspcell_stereo graspcell_evaluate)
graspcell_warnings(graspcell_loop)
