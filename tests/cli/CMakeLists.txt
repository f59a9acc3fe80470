graspcell_test(test_cli SOURCES cli_test.cpp LIBS graspcell_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_cli graspcell)

graspcell_test(test_execute SOURCES execute_test.cpp LIBS graspcell_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_execute PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_execute graspcell)

graspcell_test(test_generate_cli SOURCES generate_cli_test.cpp LIBS graspcell_io)
target_compile_definitions(test_generate_cli PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_generate_cli graspcell)

# graspcell --version and cmake/git_revision.cmake (docs/install.md, "Version").
add_test(NAME version COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/version_test.sh $<TARGET_FILE:graspcell> ${PROJECT_VERSION}
                              ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${GIT_EXECUTABLE})
