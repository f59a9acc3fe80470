graspcell_test(test_serve SOURCES serve_test.cpp request_test.cpp serve_command_test.cpp
               LIBS graspcell_serve graspcell_version graspcell_loop graspcell_io graspcell_parsing PkgConfig::HTTPLIB nlohmann_json::nlohmann_json yaml-cpp)
target_compile_definitions(test_serve PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_serve graspcell)
