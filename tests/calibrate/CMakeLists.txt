graspcell_test(test_calibrate SOURCES test_calibrate.cpp LIBS graspcell_calibrate)

graspcell_test(test_calibrate_cli SOURCES cli_calibrate_test.cpp LIBS graspcell_calibrate graspcell_parsing nlohmann_json::nlohmann_json)
target_compile_definitions(test_calibrate_cli PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_calibrate_cli graspcell)
