# Parsing: the YAML reader and every input file's loader (scene, gripper,
# weights, protocol); the only library that reads YAML.
add_library(graspcell_parsing yaml_reader.cpp load.cpp load_protocol.cpp)
graspcell_library(graspcell_parsing)
target_link_libraries(graspcell_parsing PUBLIC graspcell_scene PRIVATE graspcell_shapes yaml-cpp)
graspcell_warnings(graspcell_parsing)
