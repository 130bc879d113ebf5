servoflow_plugin_family(DEPS servoflow::estimation servoflow::kinematics)
