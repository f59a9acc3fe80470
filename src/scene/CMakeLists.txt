add_library(graspcell_scene gripper.cpp load.cpp mesh.cpp yaml_reader.cpp)
target_include_directories(graspcell_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_scene PUBLIC graspcell_geometry PRIVATE yaml-cpp assimp::assimp)
graspcell_warnings(graspcell_scene)
