# The six-cable estimator solves forward kinematics on every update (kinematics).
servoflow_component_family(DEPS servoflow::kinematics)
