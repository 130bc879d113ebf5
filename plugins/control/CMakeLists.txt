servoflow_add_plugin(control SOURCES pid_block.cpp DEPS servoflow::control)
