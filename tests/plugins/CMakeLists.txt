# Plugin and graph tests: real graphs run in-process through the public runtime API
# (servoflow/runner.hpp), their recordings read back and checked. One binary, test_plugins,
# from every test_*.cpp here. Each test uses its own DDS domain so parallel ctest runs do not
# hear each other.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_plugins ${sources})
# The ICaSbot graph test computes the continuous reference from the components (trajectory, kinematics).
# test_robot_file builds the ICaSbot plant from the robot file (plants, pwm_map, dynamics).
# test_primitives_graph recomputes the filter and Kalman filter blocks' outputs (filters, estimation);
# test_frequency_response_graph the motor's ZOH response (systems).
target_link_libraries(test_plugins PRIVATE servoflow::runtime servoflow::trajectory servoflow::kinematics servoflow::plants
                      servoflow::pwm_map servoflow::dynamics servoflow::filters servoflow::estimation servoflow::systems GTest::gtest GTest::gtest_main)
target_compile_definitions(test_plugins PRIVATE
  SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SERVOFLOW_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/recordings")
# The graphs load these plugins at run time from the build's plugin folder.
foreach(family control driver dynamics estimator filters kinematics math plant pwm_map sources systems trajectory)
  add_dependencies(test_plugins servoflow_plugin_${family})
endforeach()
gtest_discover_tests(test_plugins PROPERTIES LABELS plugins DISCOVERY_TIMEOUT 60)
