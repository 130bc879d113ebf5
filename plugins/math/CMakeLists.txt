servoflow_plugin_family(DEPS servoflow::math)
