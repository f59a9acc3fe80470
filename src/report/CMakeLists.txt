add_library(graspcell_report report.cpp svg.cpp)
target_include_directories(graspcell_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_report PUBLIC graspcell_calibrate PRIVATE graspcell_scene)
graspcell_warnings(graspcell_report)
