servoflow_family_tests(DEPS servoflow::sources)
