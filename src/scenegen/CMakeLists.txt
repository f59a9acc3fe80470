# Scene generation: seeded scene files (`graspcell generate`) and the checks
# of a generated scene's rig.
add_library(graspcell_scenegen generate.cpp)
graspcell_library(graspcell_scenegen)
# assimp: only which mesh file extensions it reads (list_meshes).
target_link_libraries(graspcell_scenegen PUBLIC graspcell_core PRIVATE graspcell_shapes yaml-cpp assimp::assimp)
graspcell_warnings(graspcell_scenegen)
