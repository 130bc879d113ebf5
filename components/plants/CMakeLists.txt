# The plant integrates the arm (dynamics) with the third-order motors (motor, header-only).
servoflow_component_family(DEPS servoflow::dynamics servoflow::motor)
