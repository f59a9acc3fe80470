add_library(graspcell_calibrate rows.cpp evaluate.cpp fit.cpp calibrate.cpp compare.cpp)
target_include_directories(graspcell_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_calibrate PUBLIC graspcell_records graspcell_scene nlohmann_json::nlohmann_json PRIVATE graspcell_plan graspcell_io)
graspcell_warnings(graspcell_calibrate)
