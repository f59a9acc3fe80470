add_library(graspcell_physics world.cpp mass_properties.cpp settle.cpp lift_trial.cpp lift_failure.cpp)
target_include_directories(graspcell_physics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
# physics.hpp includes plan/plan.hpp (header-only use of struct Grasp), which
# reaches opencv2/core.hpp through model/ and stereo/ headers: include paths
# only, no OpenCV or graspcell_plan linkage.
target_include_directories(graspcell_physics SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
# Imported targets' include paths are SYSTEM, so Bullet's headers do not warn.
target_link_libraries(graspcell_physics PUBLIC graspcell_scene PkgConfig::BULLET)
graspcell_warnings(graspcell_physics)
