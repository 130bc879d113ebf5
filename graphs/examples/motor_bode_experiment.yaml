# The DC motor's frequency response, measured (graphs/examples/motor_bode.yaml) and against its
# transfer function from motor.yaml's m1 (docs/primitives.md, "Frequency response of the motor"):
#   ω/V = N Km / ((L s + R)(Jm s + Bm) + Km Kb) = 4000 / (s² + 110 s + 5000)   [rad/s per V, load side]
# The recorded voltage is held over each 1 ms tick, so the sampled response is the ZOH one, which
# is H(jω) e^(−jωT/2) sinc(ωT/2) plus aliases: the model carries the hold's half-sample delay,
# and what is left (1 − sinc, up to (ωT)²/24) is the metric's value.
#   build/bin/servoflow experiment graphs/examples/motor_bode_experiment.yaml --out out/motor_bode
experiment: motor_bode
description: open-loop multi-sine on the DC motor; measured speed response against the analytic one
graph: motor_bode.yaml
runs:
  - {name: multisine}
metrics:
  - name: response_error
    kind: frequency_response_error
    description: max relative error |Ĥ − H|/|H| over the 16 lines (0.5 to 100 Hz)
    topic: /motor/plant_state
    field: velocity.0
    reference: /motor/voltage
    reference_field: value.0
    frequencies: [0.5, 1, 1.5, 2, 3, 4, 5, 7, 10, 14, 20, 28, 40, 56, 80, 100]
    period: 2.0
    skip_periods: 1
    numerator: [4000]
    denominator: [1, 110, 5000]
    delay: 0.0005
  - name: response_error_20hz
    kind: frequency_response_error
    description: the same up to 20 Hz
    topic: /motor/plant_state
    field: velocity.0
    reference: /motor/voltage
    reference_field: value.0
    frequencies: [0.5, 1, 1.5, 2, 3, 4, 5, 7, 10, 14, 20, 28, 40, 56, 80, 100]
    period: 2.0
    numerator: [4000]
    denominator: [1, 110, 5000]
    delay: 0.0005
    max_frequency: 20
  - {name: peak_voltage, kind: max_abs, topic: /motor/voltage, field: value.0, unit: V}
plots:
  - {name: bode_magnitude, kind: bode, metric: response_error, title: "DC motor speed / voltage: magnitude"}
  - {name: bode_phase, kind: bode, metric: response_error, panel: phase, title: "DC motor speed / voltage: phase"}
