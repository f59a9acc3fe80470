# The layer order of docs/architecture.md, checked on the source tree, and
# the checker's own tests on small trees that break it.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME check_layers COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/check_layers ${PROJECT_SOURCE_DIR})
add_test(NAME check_layers_test
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_layers_test.py ${PROJECT_SOURCE_DIR}/tools/check_layers)
