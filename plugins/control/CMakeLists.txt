# hybrid_chain reads the robot file with yaml-cpp (plugins/common/chain_robot.hpp).
servoflow_plugin_family(DEPS servoflow::control servoflow::chain yaml-cpp)
