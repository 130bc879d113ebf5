# Linear filters designed in s and discretised by Tustin (bilinear) with prewarping, run as
# cascades of direct-form II transposed biquads.
servoflow_component_family()
