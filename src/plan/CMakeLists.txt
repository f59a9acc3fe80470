add_library(graspcell_plan plan.cpp candidates.cpp criteria.cpp collision.cpp approach.cpp elimination.cpp wrench.cpp unseen.cpp)
graspcell_library(graspcell_plan)
# plan.hpp includes model/model.hpp, which includes OpenCV's core header
# (declarations only: no OpenCV symbol is used here, so none is linked).
target_include_directories(graspcell_plan PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(graspcell_plan PUBLIC graspcell_core graspcell_scene PRIVATE PkgConfig::QHULL)
graspcell_warnings(graspcell_plan)
