# chain_fk, chain_ik read the robot file with yaml-cpp (plugins/common/chain_robot.hpp).
servoflow_plugin_family(DEPS servoflow::kinematics servoflow::chain yaml-cpp)
