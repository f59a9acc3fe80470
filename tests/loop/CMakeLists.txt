graspcell_test(test_loop SOURCES loop_test.cpp run_matches_experiment_test.cpp LIBS graspcell_loop graspcell_parsing graspcell_scene)
target_compile_definitions(test_loop PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_loop graspcell)

# The page-long front end of README.md's "Use it from C++" (tests/consumer),
# built here in the build tree too (its <graspcell/...> headers are src/'s)
# and run on the demo scene.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include)
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/include/graspcell SYMBOLIC)
add_executable(lift_best ${PROJECT_SOURCE_DIR}/tests/consumer/main.cpp)
target_include_directories(lift_best PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/include)
target_link_libraries(lift_best PRIVATE graspcell::graspcell)
graspcell_warnings(lift_best)
add_test(NAME FrontEndExample.PrintsTheDemoBestGrasp
         COMMAND lift_best ${PROJECT_SOURCE_DIR}/scenes/demo.yaml ${PROJECT_SOURCE_DIR}/scenes/config/weights.yaml
                 ${PROJECT_SOURCE_DIR}/scenes/config/lift_protocol.yaml)
set_tests_properties(FrontEndExample.PrintsTheDemoBestGrasp PROPERTIES
  PASS_REGULAR_EXPRESSION "best grasp [0-9]+ \\(two_one_flat\\) at .* m, score 0\\.[0-9]+\nlifted, rose [0-9.]+ mm")
add_test(NAME FrontEndExample.BadSceneIsExitTwo COMMAND lift_best no_such.yaml no_such.yaml no_such.yaml)
set_tests_properties(FrontEndExample.BadSceneIsExitTwo PROPERTIES WILL_FAIL TRUE)
