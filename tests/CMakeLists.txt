include(GoogleTest)

# graspcell_test(NAME SOURCES... LIBS libs...) — one gtest executable per stage.
function(graspcell_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE GRASPCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  graspcell_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(stage core geometry io scene render stereo model plan physics evaluate records rank loop experiment calibrate report cli serve layers decomposition)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
    add_subdirectory(${stage})
  endif()
endforeach()

# The installed graspcell, its prefix moved elsewhere, finds its data without
# the source tree (docs/cli.md, "Data folder"), and the consumer project
# (tests/consumer) builds against the installed package and runs the loop.
add_test(NAME install_relocated
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${CMAKE_CXX_COMPILER}
                 $<$<BOOL:${GRASPCELL_PYTHON}>:${Python_EXECUTABLE}>)
set_tests_properties(install_relocated PROPERTIES TIMEOUT 600)

# The Python module's suite (pytest), against the graspcell program of the same
# build; it writes nothing into the source tree (no bytecode, no pytest cache).
if(GRASPCELL_PYTHON)
  add_test(NAME python COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python PROPERTIES TIMEOUT 600 ENVIRONMENT
    "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${PROJECT_BINARY_DIR}/python;GRASPCELL_EXE=$<TARGET_FILE:graspcell>;GRASPCELL_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRASPCELL_VERSION=${PROJECT_VERSION}")
endif()
