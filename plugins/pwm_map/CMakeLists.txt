servoflow_plugin_family(DEPS servoflow::pwm_map)
