# Signal sources evaluated at a time t (or drawn once per step, for noise).
servoflow_component_family()
