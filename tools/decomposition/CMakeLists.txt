# The decomposition comparison (docs/physics.md, "Convex decomposition:
# graspcell's own against HACD"): built only where Bullet Extras' HACD is
# installed (Debian libbullet-extras-dev); the product does not need it.
add_library(graspcell_hacd STATIC hacd.cpp volume.cpp)
target_include_directories(graspcell_hacd PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} SYSTEM PRIVATE ${HACD_INCLUDE_DIR})
target_link_libraries(graspcell_hacd PUBLIC graspcell_scene PRIVATE graspcell_shapes ${HACD_LIBRARY})
graspcell_warnings(graspcell_hacd)

add_executable(compare_decompositions compare_decompositions.cpp)
target_link_libraries(compare_decompositions PRIVATE graspcell_hacd graspcell_shapes graspcell_parsing graspcell_physics
                                                     graspcell_core CLI11::CLI11)
graspcell_warnings(compare_decompositions)
