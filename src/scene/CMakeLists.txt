add_library(graspcell_scene gripper.cpp load.cpp mesh.cpp yaml_reader.cpp convex.cpp generators.cpp generate.cpp bag.cpp)
target_include_directories(graspcell_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_scene PUBLIC graspcell_geometry PRIVATE graspcell_core yaml-cpp assimp::assimp PkgConfig::BULLET)
graspcell_warnings(graspcell_scene)
# generate.cpp: the default gripper set written into generated scenes.
target_compile_definitions(graspcell_scene PRIVATE GRASPCELL_DATA_DIR="${GRASPCELL_DATA_DIR}")
