# servoflow view: HTTP API and page (headless Chromium) against a realtime graph in another
# process. Serial: it shares the machine's clock with that graph. Needs Debian's chromium
# (tools/setup.sh); without it the test fails and says so.
add_executable(test_view test_view.cpp)
target_include_directories(test_view PRIVATE ${PROJECT_SOURCE_DIR}/tests/runtime)
target_link_libraries(test_view PRIVATE PkgConfig::HTTPLIB GTest::gtest GTest::gtest_main)
target_compile_definitions(test_view PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>"
                           SERVOFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
add_dependencies(test_view servoflow servoflow_view_assets)
gtest_discover_tests(test_view
  PROPERTIES LABELS view RUN_SERIAL TRUE TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
