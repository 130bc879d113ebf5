servoflow_family_tests()
