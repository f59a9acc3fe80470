add_library(graspcell_geometry geometry.cpp)
target_include_directories(graspcell_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(graspcell_geometry PUBLIC Eigen3::Eigen)
graspcell_warnings(graspcell_geometry)
