add_library(graspcell_io io.cpp ply.cpp pcd.cpp grasp_file.cpp)
target_include_directories(graspcell_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_io PUBLIC graspcell_scene nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS} PRIVATE graspcell_parsing)
graspcell_warnings(graspcell_io)
