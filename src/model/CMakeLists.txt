add_library(graspcell_model model.cpp platform.cpp segment.cpp extrude.cpp project.cpp silhouette.cpp unseen.cpp)
graspcell_library(graspcell_model)
target_link_libraries(graspcell_model PUBLIC graspcell_scene opencv_core PRIVATE opencv_imgproc)
graspcell_warnings(graspcell_model)
