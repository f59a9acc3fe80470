add_library(graspcell_experiment spec.cpp select.cpp results.cpp run.cpp progress.cpp)
target_include_directories(graspcell_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# The experiment file is read with graspcell_scene's public YAML reader (scene/yaml_reader.hpp).
target_link_libraries(graspcell_experiment
  PUBLIC graspcell_plan nlohmann_json::nlohmann_json
  PRIVATE graspcell_records graspcell_evaluate graspcell_scene graspcell_io graspcell_render graspcell_stereo graspcell_model graspcell_physics
          Threads::Threads)
target_compile_definitions(graspcell_experiment PRIVATE GRASPCELL_DATA_DIR="${GRASPCELL_DATA_DIR}")
graspcell_warnings(graspcell_experiment)
