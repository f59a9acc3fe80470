graspcell_test(test_report SOURCES test_report.cpp LIBS graspcell_report graspcell_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_report PRIVATE GRASPCELL_EXE="$<TARGET_FILE:graspcell>")
add_dependencies(test_report graspcell)

# Headless Chromium (label "chromium"): skipped unless /usr/bin/chromium exists.
add_executable(test_report_chromium chromium_test.cpp)
target_link_libraries(test_report_chromium PRIVATE graspcell_report graspcell_io GTest::gtest GTest::gtest_main)
target_compile_definitions(test_report_chromium PRIVATE GRASPCELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
graspcell_warnings(test_report_chromium)
gtest_discover_tests(test_report_chromium DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS chromium)
