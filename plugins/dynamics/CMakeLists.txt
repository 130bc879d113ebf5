# chain_inverse reads the robot file with yaml-cpp (plugins/common/chain_robot.hpp).
servoflow_plugin_family(DEPS servoflow::dynamics servoflow::kinematics servoflow::chain yaml-cpp)
