# The calibration of Section 4.1 at both of the paper's loads, 200 g and 460 g, as one experiment:
#   servoflow experiment graphs/icasbot/calibrate_both_loads.yaml --out out/calibration
#   servoflow fit out/calibration --out tables.yaml --compare graphs/icasbot/robot.yaml
# Two runs of calibrate.yaml, one per load (on the rig a load is a physical change, so each load
# is its own run; here they run in parallel). The fit needs both: Eqs. (16)-(17) separate a and
# b of c = a tau + b from the two loads' intercepts.

experiment: icasbot_calibration
description: >-
  PWM sweep of the six drum motors, up and down, each step from rest, with 200 g and 460 g
  hanging on each drum (Korayem et al., Section 4.1); servoflow fit turns it into Tables 2 and 3.
graph: calibrate.yaml

runs:
  - {name: load_200g, description: 200 g per drum (tau = 0.0294 N*m)}
  - {name: load_460g, variants: [load_460g], description: 460 g per drum (tau = 0.0677 N*m)}

metrics:
  - name: peak_speed
    description: fastest drum speed of the sweep (the fit keeps steps up to 50 rpm = 5.24 rad/s)
    kind: max_abs
    topic: /calibration/drum_state
    fields: [velocity.0, velocity.1, velocity.2, velocity.3, velocity.4, velocity.5]
    unit: rad/s
  - name: lowest_angle
    description: lowest drum angle (how far the interleaved sweep lowers the mass below its start, / r)
    kind: min
    topic: /calibration/plant_drum_state
    fields: [position.0, position.1, position.2, position.3, position.4, position.5]
    unit: rad

plots:
  - name: sweep_motor1
    title: Motor 1 drum speed through the sweep (estimated)
    topic: /calibration/drum_state
    fields: [velocity.0]
    unit: rad/s
  - name: sweep_command
    title: Sweep duty (every channel)
    topic: /calibration/pwm_command
    fields: [value.0]
    runs: [load_200g]
    unit: duty
