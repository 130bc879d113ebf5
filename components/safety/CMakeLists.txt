# Run-time safety maths (docs/safety.md): the guards the runtime's supervisor evaluates on a
# driver's output and measurements (saturation, stall, following error). std only.
servoflow_component_family()
