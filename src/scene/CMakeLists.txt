# Scene types: the loaded workcell and grippers as plain structs (no file
# format, no mesh library): what every stage reads.
add_library(graspcell_scene gripper.cpp)
graspcell_library(graspcell_scene)
target_link_libraries(graspcell_scene PUBLIC graspcell_core graspcell_geometry)
graspcell_warnings(graspcell_scene)
