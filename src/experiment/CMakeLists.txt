add_library(graspcell_experiment spec.cpp results.cpp run.cpp progress.cpp)
graspcell_library(graspcell_experiment)
# The experiment file is read with graspcell_parsing's public YAML reader (parsing/yaml_reader.hpp).
target_link_libraries(graspcell_experiment
  PUBLIC graspcell_loop nlohmann_json::nlohmann_json
  PRIVATE graspcell_core graspcell_records graspcell_scene graspcell_parsing graspcell_scenegen graspcell_io)
graspcell_warnings(graspcell_experiment)
