# plant.chain reads the robot file with yaml-cpp (plugins/common/chain_robot.hpp).
servoflow_plugin_family(DEPS servoflow::motor servoflow::estimation servoflow::plants servoflow::chain yaml-cpp)
