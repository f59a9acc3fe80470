# Sensing against ground truth (depth error, segmentation IoU) and the plan
# overlay: used by `graspcell sense` and by experiments with sensing_truth.
add_library(graspcell_evaluate sensing_report.cpp)
graspcell_library(graspcell_evaluate)
target_link_libraries(graspcell_evaluate PUBLIC graspcell_model graspcell_plan graspcell_scene nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS} PRIVATE graspcell_render)
graspcell_warnings(graspcell_evaluate)
