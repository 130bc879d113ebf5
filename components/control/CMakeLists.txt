servoflow_component_family(DEPS servoflow::motor)
