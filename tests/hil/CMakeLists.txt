# Hardware-in-the-loop tests: `servoflow board-emu` on a pseudo-terminal stands in for the board,
# `servoflow run --variant hw` drives it in realtime. Child processes and pipes only: every wait is
# on a pipe or a process exit, bounded by a timeout. DDS domains 140-159 and 170-179.
add_executable(test_hil test_hil.cpp)
target_link_libraries(test_hil PRIVATE servoflow::board GTest::gtest GTest::gtest_main)
target_compile_definitions(test_hil PRIVATE
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>"
  SERVOFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/recordings")
add_dependencies(test_hil servoflow servoflow_plugin_control servoflow_plugin_driver servoflow_plugin_estimator
                 servoflow_plugin_plant servoflow_plugin_trajectory)
# RUN_SERIAL: realtime runs measure timing, and their SCHED_FIFO processes must not disturb the
# DDS tests of a parallel ctest.
gtest_discover_tests(test_hil PROPERTIES LABELS hil TIMEOUT 60 RUN_SERIAL TRUE DISCOVERY_TIMEOUT 60)
