# The installed CMake package (docs/install.md): `find_package(graspcell)` in
# another project gives graspcell::graspcell, which links every library of the
# package (graspcell_library() in CMakeLists.txt adds each) and finds their
# dependencies itself (cmake/graspcellConfig.cmake.in).
include(CMakePackageConfigHelpers)

add_library(graspcell_package INTERFACE)
get_property(graspcell_libraries GLOBAL PROPERTY GRASPCELL_LIBRARIES)
target_link_libraries(graspcell_package INTERFACE ${graspcell_libraries})
set_target_properties(graspcell_package PROPERTIES EXPORT_NAME graspcell)
add_library(graspcell::graspcell ALIAS graspcell_package)
if(GRASPCELL_SANITIZE)
  # Instrumented archives need the sanitizers' run-time libraries wherever they are linked.
  target_link_options(graspcell_package INTERFACE -fsanitize=address,undefined)
endif()
install(TARGETS graspcell_package EXPORT graspcellTargets)

set(graspcell_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/graspcell)
install(EXPORT graspcellTargets NAMESPACE graspcell:: DESTINATION ${graspcell_config_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/graspcellConfig.cmake.in
  ${PROJECT_BINARY_DIR}/graspcellConfig.cmake INSTALL_DESTINATION ${graspcell_config_dir})
# 0.x: a minor version may change the API, so only the same minor version is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/graspcellConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/graspcellConfig.cmake ${PROJECT_BINARY_DIR}/graspcellConfigVersion.cmake
  DESTINATION ${graspcell_config_dir})
