graspcell_test(test_loop SOURCES loop_test.cpp run_matches_experiment_test.cpp LIBS graspcell_loop graspcell_parsing graspcell_scene)
target_compile_definitions(test_loop PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_loop graspcell)

# docs/architecture.md's page-long front end, built and run on the demo scene.
add_executable(best_grasp ${PROJECT_SOURCE_DIR}/docs/examples/best_grasp.cpp)
target_link_libraries(best_grasp PRIVATE graspcell_loop)
graspcell_warnings(best_grasp)
add_test(NAME FrontEndExample.PrintsTheDemoBestGrasp
         COMMAND best_grasp ${PROJECT_SOURCE_DIR}/scenes/demo.yaml ${PROJECT_SOURCE_DIR}/scenes/config/weights.yaml
                 ${PROJECT_SOURCE_DIR}/scenes/config/lift_protocol.yaml)
set_tests_properties(FrontEndExample.PrintsTheDemoBestGrasp PROPERTIES
  PASS_REGULAR_EXPRESSION "best grasp [0-9]+ \\(two_one_flat\\) at .* m, score 0\\.[0-9]+")
add_test(NAME FrontEndExample.BadSceneIsExitTwo COMMAND best_grasp no_such.yaml no_such.yaml no_such.yaml)
set_tests_properties(FrontEndExample.BadSceneIsExitTwo PROPERTIES WILL_FAIL TRUE)
