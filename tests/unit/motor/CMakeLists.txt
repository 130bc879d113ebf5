servoflow_family_tests()
# test_drum_motor_identification.cpp reads graphs/icasbot/robot.yaml's drum_motors_physical block.
target_compile_definitions(test_motor PRIVATE SERVOFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
