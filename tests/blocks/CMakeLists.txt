# Block tests through the block harness (servoflow/testing/block_harness.hpp): every block of
# plugins/, made by name from its real plugin library, configured from a YAML snippet, stepped
# with inputs set by hand, checked against closed forms or a component computed independently,
# and checked to allocate nothing in step(). No DDS, no processes. One file per family.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_blocks ${sources})
target_include_directories(test_blocks PRIVATE ${PROJECT_SOURCE_DIR}/tests/hil)
target_link_libraries(test_blocks PRIVATE servoflow::testing servoflow::control servoflow::motor servoflow::estimation
                      servoflow::dynamics servoflow::kinematics servoflow::plants servoflow::pwm_map
                      servoflow::trajectory servoflow::board servoflow::sources
                      servoflow::math servoflow::filters servoflow::systems yaml-cpp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_blocks PRIVATE
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  SERVOFLOW_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/test_plugins"
  SERVOFLOW_BINARY="$<TARGET_FILE:servoflow>")
add_dependencies(test_blocks servoflow)  # the serial-board blocks talk to `servoflow board-emu`
foreach(family control driver dynamics estimator filters kinematics math plant pwm_map sources systems trajectory test)
  add_dependencies(test_blocks servoflow_plugin_${family})
endforeach()
gtest_discover_tests(test_blocks PROPERTIES LABELS blocks DISCOVERY_TIMEOUT 60)
