add_library(graspcell_rank success_model.cpp)
graspcell_library(graspcell_rank)
target_link_libraries(graspcell_rank PUBLIC graspcell_plan PRIVATE graspcell_io Eigen3::Eigen ${OpenCV_LIBS})
graspcell_warnings(graspcell_rank)
