# The drum motor tests live here (they exercise the motor against the PWM map and its fit).
servoflow_family_tests(DEPS servoflow::kinematics)
