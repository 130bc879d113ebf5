# The motor calibration of Korayem et al., Sections 4.1-4.2: each drum motor lifts and lowers a
# hanging mass while a sweep steps its PWM in both directions; `servoflow fit` turns recordings
# of both loads into Tables 2 and 3:
#   servoflow experiment graphs/icasbot/calibrate_both_loads.yaml --out out/calibration
#   servoflow fit out/calibration --out tables.yaml --compare graphs/icasbot/robot.yaml
# Levels, timing, variants (load_460g, hw) and the cable a sweep pays out: docs/graphs.md#icasbot-calibrate.
graph: icasbot_calibrate
include: [robot.yaml]
clock: {mode: lockstep, period: 10ms, duration: 306.5s}

nodes:
  sweep:
    plugin: control.pwm_sweep
    rate: 100Hz
    params:
      channels: 6
      up: {from: 0.08, to: 0.52, increment: 0.01}
      down: {from: 0.04, to: 0.32, increment: 0.005}
      order: interleaved
      step_duration: 2.5
      rest_duration: 0.5
      start_delay: 0.5
      unit: "1"
      load_mass: 0.2
      drum_radius: ${geometry.drum_radius}
      gravity: ${platform.gravity}
    outputs: {command: /calibration/pwm_command}

  driver:
    plugin: driver.sim            # the L298-like H-bridge: sign = direction, |duty| <= 1
    rate: 100Hz
    params: {channels: 6, min: -1.0, max: 1.0, unit: "1"}
    inputs: {command: /calibration/pwm_command}
    outputs: {applied: /calibration/pwm}

  plant:
    plugin: plant.drum_load
    rate: 100Hz                   # integrates in 0.1 ms substeps inside each tick (its `substep`)
    params:
      channels: 6
      motors: ${motors}
      motor_model: table_inverse  # or physical (variant physical)
      drum_motors_physical: ${drum_motors_physical}
      plant_mismatch: 1.0
      mass: 0.2
      drum_radius: ${geometry.drum_radius}
      gravity: ${platform.gravity}
      counts_per_rev: ${encoders.counts_per_rev}
    inputs: {pwm: /calibration/pwm}
    outputs: {drum_state: /calibration/plant_drum_state, sensors: /calibration/sensors}

  estimator:
    plugin: estimator.encoder
    rate: 100Hz
    params:
      channels: 6
      counts_per_rev: ${encoders.counts_per_rev}
      velocity_filter_hz: 20.0
      load_cells: 6
    inputs: {sensors: /calibration/sensors}
    outputs: {estimate: /calibration/drum_state}

variants:
  load_460g:
    description: the heavier calibration load, 460 g per drum (tau = 0.0677 N*m)
    nodes:
      sweep: {params: {load_mass: 0.46}}
      plant: {params: {mass: 0.46}}
  physical:
    description: the DC motors identified from Tables 2-3 (drum_motors_physical) instead of the
      Table 3 inverse; the fit then gives the tables back approximately, as on the rig
    nodes:
      plant: {params: {motor_model: physical}}
  hw:
    description: the real motors through a motor-controller board (or servoflow board-emu --motors 6 --model drum)
    clock: {mode: realtime}
    nodes:
      plant: null
      driver:
        plugin: driver.serial_board
        params: {device: "${board.device}", baud: "${board.baud}", channels: 6, min: -0.45, max: 0.45,
                 watchdog_timeout: 50ms}
        # docs/safety.md: open loop, so no following error; the low duties are below breakaway.
        guards:
          stall: {measured: /calibration/drum_state, min_command: 0.3, min_motion: 0.05, for: 1.0s}
      estimator:
        plugin: estimator.serial_board
        params: {device: "${board.device}", baud: "${board.baud}", channels: 6, counts_per_rev: 2400, velocity_filter_hz: 20.0,
                 load_cells: 6, feedback_rate: 200Hz}
        inputs: {sensors: null}
        outputs: {sensors: /calibration/sensors, estimate: /calibration/drum_state}
