add_library(graspcell_cli
  pipeline.cpp
  stereo_command.cpp
  execute_grasps.cpp
  calibrate_command.cpp
  compare_command.cpp
  report_command.cpp
  generate_command.cpp
  experiment_command.cpp
  serve_command.cpp
)
target_include_directories(graspcell_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_cli PUBLIC graspcell_loop graspcell_records graspcell_io graspcell_render graspcell_stereo graspcell_model
                      graspcell_plan graspcell_physics graspcell_calibrate graspcell_report graspcell_experiment graspcell_evaluate nlohmann_json::nlohmann_json ${OpenCV_LIBS}
                      PRIVATE graspcell_core graspcell_parsing graspcell_scenegen graspcell_serve)
graspcell_warnings(graspcell_cli)

add_executable(graspcell main.cpp)
target_link_libraries(graspcell PRIVATE graspcell_cli CLI11::CLI11)
target_link_libraries(graspcell PRIVATE graspcell_core graspcell_version)
graspcell_warnings(graspcell)
set_target_properties(graspcell PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
