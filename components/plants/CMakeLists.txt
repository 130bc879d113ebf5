# The plant integrates the arm (dynamics) with the third-order motors (motor, header-only); the cable
# robot plant solves forward kinematics on every substep (kinematics).
servoflow_component_family(DEPS servoflow::dynamics servoflow::motor servoflow::kinematics)
