# Safety under faults (docs/safety.md): SIGKILL and SIGSTOP of the processes of realtime runs, a
# stale board link, guards, refusals before the first COMMAND, recordings surviving SIGKILL.
# Child processes, pipes and pseudo-terminals only; every wait has a deadline. Realtime and
# timing-sensitive: run serially (like the HIL tests). DDS domains 205-216.
add_executable(test_safety_hil test_safety.cpp)
target_link_libraries(test_safety_hil PRIVATE servoflow::board GTest::gtest GTest::gtest_main)
target_compile_definitions(test_safety_hil PRIVATE
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>"
  SERVOFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/recordings")
add_dependencies(test_safety_hil servoflow servoflow_plugin_control servoflow_plugin_driver servoflow_plugin_estimator
                 servoflow_plugin_plant servoflow_plugin_trajectory)
gtest_discover_tests(test_safety_hil PROPERTIES LABELS safety TIMEOUT 90 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
