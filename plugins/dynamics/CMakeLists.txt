servoflow_plugin_family(DEPS servoflow::dynamics servoflow::kinematics)
