graspcell_test(test_loop SOURCES loop_test.cpp run_matches_experiment_test.cpp LIBS graspcell_loop graspcell_scene)
target_compile_definitions(test_loop PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_loop graspcell)
