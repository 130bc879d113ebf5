servoflow_add_plugin(trajectory SOURCES trajectory_blocks.cpp DEPS servoflow::trajectory)
