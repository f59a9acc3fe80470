add_library(graspcell_io io.cpp ply.cpp pcd.cpp grasp_file.cpp)
graspcell_library(graspcell_io)
target_link_libraries(graspcell_io PUBLIC graspcell_scene nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS} PRIVATE graspcell_parsing)
graspcell_warnings(graspcell_io)
