# Robustness of the ICaSbot controllers to motors that differ from their calibration:
#   servoflow experiment graphs/icasbot/robustness.yaml --out out/icasbot_robustness
# Each of the six drum motors needs its own factor within ±10 % (uniform, independent) times the
# PWM its calibrated tables give (plant.motor_mismatch.<i>, a plant parameter only): the PWM map
# of the feedforward keeps the robot file's tables, so the controller's model is the nominal
# motor. 200 samples, the same 200 plants for the three controllers; the paper's Eq. (19)
# against the speed-only feedforward and the traditional encoder-only PID (comparison.yaml).
# docs/results/icasbot.md says what it shows. A quick look: --samples 8.

experiment: icasbot_robustness
description: >-
  The parabola of Eq. (20) tracked by Eq. (19), the speed-only feedforward and the traditional
  PID on 200 cable robots whose six motors each need a factor within ±10 % of their calibrated PWM.
graph: parabola.yaml

runs:
  - {name: eq19, variants: [eq19]}
  - {name: speed_feedforward, variants: [speed_feedforward]}
  - {name: traditional, variants: [traditional]}

monte_carlo:
  samples: 200
  seed: 20240612
  parameters:
    plant.motor_mismatch.0: ±10%
    plant.motor_mismatch.1: ±10%
    plant.motor_mismatch.2: ±10%
    plant.motor_mismatch.3: ±10%
    plant.motor_mismatch.4: ±10%
    plant.motor_mismatch.5: ±10%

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
  - name: mean_speed_err
    description: mean |desired - actual| drum speed over the six motors
    kind: mean_abs_error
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

plots:
  - {name: box_max_err, kind: box, metric: max_err, title: "Max path error over 200 motor sets (±10 % per motor)"}
  - {name: box_rms_err, kind: box, metric: rms_err, title: "RMS path error"}
  - {name: box_mean_speed_err, kind: box, metric: mean_speed_err, title: "Mean drum-speed error"}
  - {name: max_err_vs_motor1, kind: scatter, metric: max_err, parameter: plant.motor_mismatch.0,
     title: "Max path error against motor 1's mismatch", xlabel: "motor 1 factor (1 = as calibrated)"}
