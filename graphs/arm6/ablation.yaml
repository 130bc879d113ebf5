# The two-link paper's ablation on the six-joint arm:
#   servoflow experiment graphs/arm6/ablation.yaml --out out/arm6_ablation
# Every run is graphs/arm6/joint_tracking.yaml with a variant; docs/chain.md#arm6 compares the
# result with the two-link arm's.

experiment: arm6_ablation
description: >-
  Hybrid computed-torque control of the UR5e-class arm (one geared DC motor per joint, k = [860,
  3.7, 0] V, 1 kHz control, cosine rise on all six joints, 3 s from rest), the paper's ablation,
  and a per-joint PID on the same position and speed gains.
graph: joint_tracking.yaml

runs:
  - {name: hybrid, description: 'feedback, feedforward and computed-torque cancellation'}
  - {name: no_friction_model, description: 'tau from RNE alone, friction left to the feedback', variants: [no_friction_model]}
  - {name: no_computed_torque, description: d not cancelled, variants: [no_computed_torque]}
  - {name: no_feedforward, description: no (sI - A) x_d path, variants: [no_feedforward]}
  - {name: state_feedback_only, description: the linear state feedback alone, variants: [state_feedback_only]}
  - {name: pid, description: 'a PID per joint, no model', variants: [pid]}

metrics:
  - {name: max_err_j1, kind: max_abs_error, topic: /arm6/plant_state, field: position.0, reference: /arm6/reference, unit: rad}
  - {name: max_err_j2, kind: max_abs_error, topic: /arm6/plant_state, field: position.1, reference: /arm6/reference, unit: rad}
  - {name: max_err_j3, kind: max_abs_error, topic: /arm6/plant_state, field: position.2, reference: /arm6/reference, unit: rad}
  - {name: max_err_j4, kind: max_abs_error, topic: /arm6/plant_state, field: position.3, reference: /arm6/reference, unit: rad}
  - {name: max_err_j5, kind: max_abs_error, topic: /arm6/plant_state, field: position.4, reference: /arm6/reference, unit: rad}
  - {name: max_err_j6, kind: max_abs_error, topic: /arm6/plant_state, field: position.5, reference: /arm6/reference, unit: rad}
  - {name: peak_voltage, kind: max_abs, topic: /arm6/voltage, fields: [value.0, value.1, value.2, value.3, value.4, value.5],
     unit: V, description: applied by the driver}
  - {name: voltage_limit_hit, kind: any_abs_at_least, topic: /arm6/voltage,
     fields: [value.0, value.1, value.2, value.3, value.4, value.5], threshold: 48,
     description: a command saturated at the 48 V supply}

plots:
  - name: tracking_error_hybrid
    title: Tracking error, hybrid controller, six joints
    kind: error
    topic: /arm6/plant_state
    fields: [position.0, position.1, position.2, position.3, position.4, position.5]
    labels: [shoulder pan, shoulder lift, elbow, wrist 1, wrist 2, wrist 3]
    reference: /arm6/reference
    runs: [hybrid]
    ylabel: tracking error
    unit: rad
  - name: tracking_error_j2
    title: Shoulder-lift tracking error, every run
    kind: error
    topic: /arm6/plant_state
    field: position.1
    reference: /arm6/reference
    runs: all
    ylabel: shoulder-lift tracking error
    unit: rad
  - name: voltage_j2
    title: Shoulder-lift motor voltage, every run
    topic: /arm6/voltage
    field: value.1
    runs: all
    ylabel: shoulder-lift voltage
    unit: V
