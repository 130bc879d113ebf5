# The closed-loop tests drive the plant with the hybrid controller (control, header-only).
servoflow_family_tests(DEPS servoflow::control)
