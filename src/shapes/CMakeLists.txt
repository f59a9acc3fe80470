# Shapes: mesh files (assimp), convex hulls and decomposition (Bullet's hull
# computer), bag shells, procedural shape generators.
add_library(graspcell_shapes mesh.cpp convex.cpp bag.cpp generators.cpp)
graspcell_library(graspcell_shapes)
target_link_libraries(graspcell_shapes PUBLIC graspcell_scene PRIVATE assimp::assimp PkgConfig::BULLET)
graspcell_warnings(graspcell_shapes)
