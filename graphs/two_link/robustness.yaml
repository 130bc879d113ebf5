# Robustness of the two-link controllers (Fateh & Izadbakhsh's hybrid law and its ablation) to a
# plant that is not the controller's model:
#   servoflow experiment graphs/two_link/robustness.yaml --out out/two_link_robustness
# The plant's arm masses are drawn within ±20 % and each motor's constant (Km = Kb, one draw for
# both: they are one physical constant in SI units) within ±10 % of the robot file's values, 1000
# samples, the same 1000 plants for every controller. Only the plant node's parameters change:
# `plant.arm.m1=...` gives the plant its own copy of ${arm} (docs/graph-format.md, --set), so the
# dynamics node (the computed torque) and the controller (the motor model in its feedforward and
# cancellation) keep the nominal robot file. docs/results/two_link.md says what it shows.
# A quick look: --samples 8 (the first 8 of the same 1000).

experiment: two_link_robustness
description: >-
  Hybrid computed-torque control of the two-link arm and its ablation on 1000 plants whose link
  masses differ by up to ±20 % and motor constants by up to ±10 % from the model the controller
  uses (uniform, independent per parameter), cosine reference a = 0.5 rad, T = 1 s, 2 s from rest.
graph: hybrid.yaml

runs:
  - {name: hybrid, description: "feedback, feedforward and computed-torque cancellation"}
  - {name: no_computed_torque, variants: [no_computed_torque]}
  - {name: no_feedforward, variants: [no_feedforward]}
  - {name: state_feedback_only, variants: [state_feedback_only]}

monte_carlo:
  samples: 1000
  seed: 20240611
  parameters:
    plant.arm.m1: ±20%
    plant.arm.m2: ±20%
    plant.motor1.Km: {relative: 10%, with: [plant.motor1.Kb]}
    plant.motor2.Km: {relative: 10%, with: [plant.motor2.Kb]}

metrics:
  - {name: max_err_j1, kind: max_abs_error, topic: /two_link/plant_state, field: position.0,
     reference: /two_link/reference, unit: rad, description: the paper's figure of merit}
  - {name: max_err_j2, kind: max_abs_error, topic: /two_link/plant_state, field: position.1,
     reference: /two_link/reference, unit: rad}
  - {name: rms_err_j1, kind: rms_error, topic: /two_link/plant_state, field: position.0,
     reference: /two_link/reference, unit: rad}
  - {name: rms_err_j2, kind: rms_error, topic: /two_link/plant_state, field: position.1,
     reference: /two_link/reference, unit: rad}
  - {name: peak_voltage, kind: max_abs, topic: /two_link/voltage, fields: [value.0, value.1], unit: V}
  - {name: voltage_limit_hit, kind: any_abs_at_least, topic: /two_link/voltage, fields: [value.0, value.1],
     threshold: 24, description: the controller saturated at the 24 V supply}

plots:
  - {name: box_max_err_j1, kind: box, metric: max_err_j1, title: "Max joint-1 error over 1000 perturbed plants"}
  - {name: box_max_err_j2, kind: box, metric: max_err_j2, title: "Max joint-2 error over 1000 perturbed plants"}
  - {name: box_peak_voltage, kind: box, metric: peak_voltage, title: "Peak motor voltage"}
  - {name: max_err_j1_vs_m2, kind: scatter, metric: max_err_j1, parameter: plant.arm.m2,
     title: "Max joint-1 error against the plant's m2 (model: 1 kg)", xlabel: "plant m2 [kg]"}
  - {name: max_err_j1_vs_km1, kind: scatter, metric: max_err_j1, parameter: plant.motor1.Km,
     title: "Max joint-1 error against motor 1's Km (model: 0.02)", xlabel: "plant motor-1 Km [N*m/A]"}
  - {name: max_err_j2_vs_m2, kind: scatter, metric: max_err_j2, parameter: plant.arm.m2,
     title: "Max joint-2 error against the plant's m2", xlabel: "plant m2 [kg]", runs: [hybrid, no_feedforward]}
