# The chain components against the hand-written two-link components, numerical derivatives,
# forward simulation and the UR5e's DH closed form, on the robot files in graphs/ (read with
# yaml-cpp here, in the test only: the product's reader belongs to the plugin).
find_package(yaml-cpp REQUIRED)
servoflow_family_tests(DEPS servoflow::dynamics servoflow::plants servoflow::control yaml-cpp)
if(TARGET test_chain)
  target_compile_definitions(test_chain PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
