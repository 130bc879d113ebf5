# Linear time-invariant systems: state-space models, their exact (zero-order-hold) and Tustin
# discretisation, transfer functions and frequency responses. Tustin uses the filters' bilinear
# constant (with prewarping).
servoflow_component_family(DEPS servoflow::filters)
