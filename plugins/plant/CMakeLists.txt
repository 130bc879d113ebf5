servoflow_plugin_family(DEPS servoflow::motor servoflow::estimation servoflow::plants)
