graspcell_test(test_experiment SOURCES experiment_test.cpp LIBS graspcell_experiment)

graspcell_test(test_experiment_cli SOURCES experiment_cli_test.cpp LIBS graspcell_experiment)
target_include_directories(test_experiment_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/cli)
target_compile_definitions(test_experiment_cli PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_experiment_cli graspcell)
