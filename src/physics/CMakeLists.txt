add_library(graspcell_physics world.cpp mass_properties.cpp settle.cpp lift_trial.cpp lift_failure.cpp verdict.cpp)
graspcell_library(graspcell_physics)
# Imported targets' include paths are SYSTEM, so Bullet's headers do not warn.
target_link_libraries(graspcell_physics PUBLIC graspcell_core graspcell_scene PkgConfig::BULLET)
# shapes: a mesh body's mass properties need its closed surface (mesh_open_edges,
# pieces_mesh); the lift trial reads no file.
target_link_libraries(graspcell_physics PRIVATE graspcell_shapes)
graspcell_warnings(graspcell_physics)
