# Scene types: the loaded workcell and grippers as plain structs (no file
# format, no mesh library): what every stage reads.
add_library(graspcell_scene gripper.cpp)
target_include_directories(graspcell_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_scene PUBLIC graspcell_core graspcell_geometry)
graspcell_warnings(graspcell_scene)
