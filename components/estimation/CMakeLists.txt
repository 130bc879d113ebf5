# The six-cable estimator solves forward kinematics on every update (kinematics); the Kalman
# filter discretises continuous models (systems) and the observer places poles (control).
servoflow_component_family(DEPS servoflow::kinematics servoflow::systems servoflow::control)
