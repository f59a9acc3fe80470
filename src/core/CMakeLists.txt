# The core every layer may use: errors and limits, seeds, parameter structs,
# the Grasp type, worker pool, clock, data paths, number text, intervals (docs/architecture.md).
add_library(graspcell_core errors.cpp worker_pool.cpp data_dir.cpp numbers.cpp stats.cpp)
graspcell_library(graspcell_core)
# Eigen: grasp.hpp's pose (header only). dl: data_dir() asks which binary it runs in.
target_link_libraries(graspcell_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE ${CMAKE_DL_LIBS})
graspcell_warnings(graspcell_core)

# The version and git revision (core/version.hpp), refreshed at every build.
find_package(Git QUIET)
set(graspcell_version_cpp ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(graspcell_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT=${GIT_EXECUTABLE} -DVERSION=${PROJECT_VERSION}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in -DOUT=${graspcell_version_cpp}
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${graspcell_version_cpp})
add_library(graspcell_version ${graspcell_version_cpp})
add_dependencies(graspcell_version graspcell_revision)
target_link_libraries(graspcell_version PUBLIC graspcell_core)
graspcell_warnings(graspcell_version)
set_target_properties(graspcell_version PROPERTIES EXPORT_NAME version POSITION_INDEPENDENT_CODE ON)
install(TARGETS graspcell_version EXPORT graspcellTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
set_property(GLOBAL APPEND PROPERTY GRASPCELL_LIBRARIES graspcell_version)
