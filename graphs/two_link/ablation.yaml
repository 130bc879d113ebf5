# The two-link paper's ablation study (Fateh & Izadbakhsh, Section V, Figs. 3-11) as one
# experiment:   servoflow experiment graphs/two_link/ablation.yaml --out out/ablation
# Every run is graphs/two_link/hybrid.yaml with a variant (see that file for what each one is);
# the table compares the max joint-1 tracking error with the paper's figures. The hybrid law
# should beat the three ablations by an order of magnitude and stay inside the 24 V supply;
# `sampled_no_filter` is expected to saturate (one encoder count per 1 ms sample is 1.5 rad/s of
# velocity noise, ×16 V/(rad/s)) and is here to show why the `sampled` variant filters.

experiment: two_link_ablation
description: >-
  Hybrid computed-torque control of the two-link arm with DC motors (Table I, k = [100, 16, 0]
  V, cosine reference a = 0.5 rad, T = 1 s, 2 s from rest) and the paper's ablation, plus
  sampled 1 kHz control with and without the encoder velocity filter.
graph: hybrid.yaml

runs:
  - name: hybrid
    description: feedback, feedforward and computed-torque cancellation (Figs. 4-6)
    paper: {max_err_j1: 0.0008}
  - name: no_computed_torque
    description: d not cancelled (Figs. 7-8)
    variants: [no_computed_torque]
    paper: {max_err_j1: 0.05}
  - name: no_feedforward
    description: no (sI - A) x_d path (Figs. 9-10)
    variants: [no_feedforward]
    paper: {max_err_j1: 0.020}
  - name: state_feedback_only
    description: the linear state feedback alone (Fig. 11)
    variants: [state_feedback_only]
    paper: {max_err_j1: 0.062}
  - name: hybrid_measured
    description: tau and dtau/dt from the measured q, qd, qdd (Section IV's modified law)
    variants: [hybrid_measured]
  - name: sampled
    description: 1 kHz control on a 4096-count encoder with a 100 Hz velocity filter
    variants: [sampled]
  - name: sampled_no_filter
    description: as sampled, raw finite-difference velocity (expected to saturate at 24 V)
    variants: [sampled]
    sets: [estimator.velocity_filter_hz=0]

metrics:
  - {name: max_err_j1, kind: max_abs_error, topic: /two_link/plant_state, field: position.0,
     reference: /two_link/reference, unit: rad, description: the paper's figure of merit}
  - {name: max_err_j2, kind: max_abs_error, topic: /two_link/plant_state, field: position.1,
     reference: /two_link/reference, unit: rad}
  - {name: rms_err_j1, kind: rms_error, topic: /two_link/plant_state, field: position.0,
     reference: /two_link/reference, unit: rad}
  - {name: rms_err_j2, kind: rms_error, topic: /two_link/plant_state, field: position.1,
     reference: /two_link/reference, unit: rad}
  - {name: peak_voltage, kind: max_abs, topic: /two_link/voltage, fields: [value.0, value.1], unit: V,
     description: applied by the driver}
  - {name: peak_load_torque, kind: max_abs, topic: /two_link/load_torque, fields: [effort.0, effort.1],
     unit: N*m, description: the computed tau the controller cancels}
  - {name: voltage_limit_hit, kind: any_abs_at_least, topic: /two_link/voltage, fields: [value.0, value.1],
     threshold: 24, description: the controller saturated at the 24 V supply}

plots:
  - name: fig03_desired_trajectory
    title: Desired trajectory (Fig. 3)
    topic: /two_link/reference
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    runs: [hybrid]
    ylabel: desired angle
    unit: rad
  - name: fig04_tracking_error_hybrid
    title: Tracking error, hybrid controller (Fig. 4)
    kind: error
    topic: /two_link/plant_state
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    reference: /two_link/reference
    runs: [hybrid]
    ylabel: tracking error
    unit: rad
  - name: fig05_voltage_hybrid
    title: Motor voltage, hybrid controller (Fig. 5)
    topic: /two_link/voltage
    fields: [value.0, value.1]
    labels: [motor 1, motor 2]
    runs: [hybrid]
    ylabel: motor voltage
    unit: V
  - name: fig06_load_torque_hybrid
    title: Load torque on the motor shafts, hybrid controller (Fig. 6)
    topic: /two_link/load_torque_truth
    fields: [effort.0, effort.1]
    labels: [joint 1, joint 2]
    reference: /two_link/load_torque
    reference_label: computed tau
    runs: [hybrid]
    ylabel: load torque
    unit: N*m
  - name: fig07_response_no_computed_torque
    title: System response without computed torque (Fig. 7)
    topic: /two_link/plant_state
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    reference: /two_link/reference
    reference_label: desired
    runs: [no_computed_torque]
    ylabel: joint angle
    unit: rad
  - name: fig08_tracking_error_no_computed_torque
    title: Tracking error without computed torque control (Fig. 8)
    kind: error
    topic: /two_link/plant_state
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    reference: /two_link/reference
    runs: [no_computed_torque]
    ylabel: tracking error
    unit: rad
  - name: fig09_response_no_feedforward
    title: System response without feedforward control (Fig. 9)
    topic: /two_link/plant_state
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    reference: /two_link/reference
    reference_label: desired
    runs: [no_feedforward]
    ylabel: joint angle
    unit: rad
  - name: fig10_tracking_error_no_feedforward
    title: Tracking error without feedforward control (Fig. 10)
    kind: error
    topic: /two_link/plant_state
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    reference: /two_link/reference
    runs: [no_feedforward]
    ylabel: tracking error
    unit: rad
  - name: fig11_tracking_error_state_feedback_only
    title: Tracking by linear state feedback control (Fig. 11)
    kind: error
    topic: /two_link/plant_state
    fields: [position.0, position.1]
    labels: [joint 1, joint 2]
    reference: /two_link/reference
    runs: [state_feedback_only]
    ylabel: tracking error
    unit: rad
  - name: tracking_error_j1
    title: Joint-1 tracking error, every run
    kind: error
    topic: /two_link/plant_state
    field: position.0
    reference: /two_link/reference
    runs: all
    ylabel: joint-1 tracking error
    unit: rad
  - name: voltage_j1
    title: Motor-1 voltage, every run
    topic: /two_link/voltage
    field: value.0
    runs: all
    ylabel: motor-1 voltage
    unit: V
