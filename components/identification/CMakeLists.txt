# System identification from recorded samples: the empirical frequency response at the lines
# of a periodic (multi-sine) excitation.
servoflow_component_family()
