# The ICaSbot paper's comparison (Korayem et al., Section 5, Figs. 14-17) as one experiment:
#   servoflow experiment graphs/icasbot/comparison.yaml --out out/icasbot
# Every run is graphs/icasbot/parabola.yaml with a controller variant, at 100 Hz and at the
# paper's 0.2 s control step. The paper reports ~3 cm for the traditional encoder-only PID and
# ~1 cm for the proposed speed + torque feedforward with PID (a reduction of more than 50 %), and a
# mean motor-speed error below 0.7 rad/s. Errors are measured at the reference's 100 Hz samples
# (the plant's pose at or before each), over the path (0 <= t <= 5.68 s: at 5.69 s the reference stops dead).
# The plant's drum motors are the physical ones identified from Tables 2-3 (variant physical), so
# the PWM map only approximates the plant, as on the rig; for the Table 3 inverse of before:
#   --set plant.motor_model=table_inverse

experiment: icasbot_comparison
description: >-
  Tracking of the parabola of Eq. (20) by the six-cable robot (assumed ICaSbot-like geometry) with
  the traditional PID, speed feedforward, Eq. (18) and Eq. (19), at 100 Hz and at a 0.2 s step.
graph: parabola.yaml

runs:
  - {name: traditional, variants: [traditional, physical], paper: {max_err: 3.0}}
  - {name: speed_feedforward, variants: [speed_feedforward, physical]}
  - {name: eq18, variants: [eq18, physical]}
  - {name: eq19, variants: [eq19, physical], paper: {max_err: 1.0, mean_speed_err: 0.7}}
  - {name: traditional_200ms, variants: [traditional, step_200ms, physical], paper: {max_err: 3.0}}
  - {name: speed_feedforward_200ms, variants: [speed_feedforward, step_200ms, physical]}
  - {name: eq18_200ms, variants: [eq18, step_200ms, physical]}
  - {name: eq19_200ms, variants: [eq19, step_200ms, physical], paper: {max_err: 1.0, mean_speed_err: 0.7}}

metrics:
  - name: max_err
    description: largest distance between the platform and the desired point of the path
    kind: max_norm_error
    topic: /icasbot/plant_pose
    fields: [pose.0, pose.1, pose.2]
    reference: /icasbot/reference_pose
    scale: 100
    unit: cm
    window: {from: 0.0, to: 5.68}
  - name: rms_err
    kind: rms_norm_error
    topic: /icasbot/plant_pose
    fields: [pose.0, pose.1, pose.2]
    reference: /icasbot/reference_pose
    scale: 100
    unit: cm
    window: {from: 0.0, to: 5.68}
  - name: path_dist
    description: largest normal distance from the platform to the desired path (timing does not count)
    kind: max_path_distance
    topic: /icasbot/plant_pose
    fields: [pose.0, pose.1, pose.2]
    reference: /icasbot/reference_pose
    scale: 100
    unit: cm
    window: {from: 0.0, to: 5.68}
  - name: mean_speed_err
    description: mean |desired - actual| drum speed over the six motors
    kind: mean_abs_error
    topic: /icasbot/plant_drum_state
    fields: [velocity.0, velocity.1, velocity.2, velocity.3, velocity.4, velocity.5]
    reference: /icasbot/drum_reference
    unit: rad/s
    window: {from: 0.0, to: 5.68}
  - name: max_speed_err
    kind: max_abs_error
    topic: /icasbot/plant_drum_state
    fields: [velocity.0, velocity.1, velocity.2, velocity.3, velocity.4, velocity.5]
    reference: /icasbot/drum_reference
    unit: rad/s
    window: {from: 0.0, to: 5.68}
  - name: min_tension
    kind: min
    topic: /icasbot/plant_drum_state
    fields: [effort.0, effort.1, effort.2, effort.3, effort.4, effort.5]
    unit: N
  - name: max_tension
    kind: max
    topic: /icasbot/plant_drum_state
    fields: [effort.0, effort.1, effort.2, effort.3, effort.4, effort.5]
    unit: N
  - name: peak_pwm
    kind: max_abs
    topic: /icasbot/pwm
    fields: [value.0, value.1, value.2, value.3, value.4, value.5]
    unit: duty

plots:
  - name: fig14_xz_path
    title: Tracked parabola, X-Z plane (Fig. 14)
    kind: xy
    topic: /icasbot/plant_pose
    x_field: pose.0
    y_field: pose.2
    reference: /icasbot/reference_pose
    reference_label: desired (Eq. 20)
    runs: [traditional, eq19, traditional_200ms, eq19_200ms]
    unit: m
  - name: fig15_motor_speeds
    title: Drum speeds, motors 1-3, eq19 (Fig. 15)
    topic: /icasbot/plant_drum_state
    fields: [velocity.0, velocity.1, velocity.2]
    reference: /icasbot/drum_reference
    runs: [eq19]
    unit: rad/s
  - name: fig16_tensions
    title: Cable tensions, eq19 (Fig. 16)
    topic: /icasbot/plant_drum_state
    fields: [effort.0, effort.1, effort.2, effort.3, effort.4, effort.5]
    runs: [eq19]
    unit: N
  - name: fig17_speed_error_motor1
    title: Motor 1 speed error, every run (Fig. 17)
    kind: error
    topic: /icasbot/plant_drum_state
    field: velocity.0
    reference: /icasbot/drum_reference
    unit: rad/s
