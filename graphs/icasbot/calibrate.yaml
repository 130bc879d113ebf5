# The motor calibration of Korayem et al., Sections 4.1-4.2: each of the six drum motors lifts and
# lowers a mass hanging on its cable (200 g, or 460 g with --variant load_460g; tau = r m g,
# Eq. 13) while a sweep steps its PWM through a list of levels in both directions. Every step
# starts from rest (zero duty between steps: the self-locking gearbox stops and holds the load),
# so the first 0.2 s of a step is the transient of Table 2 and the end of the step the steady
# state of Table 3. `servoflow fit` turns the recordings of both loads into the tables:
#
#   servoflow experiment graphs/icasbot/calibrate_both_loads.yaml --out out/calibration
#   servoflow fit out/calibration --out tables.yaml --compare graphs/icasbot/robot.yaml
#
#   sweep ─ pwm_command ─> driver ─ pwm ─> plant ─ sensors ─> estimator ─ drum_state      (all at 100 Hz)
#
# The six motors are swept at the same time, each with its own mass (the fit is per motor).
# Levels (duty fraction): up 0.08-0.52 in 0.01, down 0.04-0.32 in 0.005, interleaved (level k up,
# then level k down, so a hanging mass wanders less than if it climbed through every upward step
# first; it still drifts down, see `hw` below). They cover the tables' 0-50 rpm for all six motors at both loads:
# Table 3 needs 21-40 % at 50 rpm upward and 12.5-17 % downward, Table 2 33-39 % upward and
# 25.5-30.5 % downward (the sim motor's own start from rest needs up to 51 % upward for a mean
# 50 rpm over 0.2 s: motor 3 at 460 g; see the README); a step below a motor's start-up threshold (Table 2's a tau + b) leaves
# it still and is skipped by the fit, as is a step faster than 50 rpm.
# Timing: 2.5 s per level + 0.5 s rest. The drum's time constant is 0.05-0.09 s near rest but up
# to 0.28 s where Table 3's curve is flattest (motor 5 up at ~28 rpm: J a / (dPWM/dn)), so the
# speed is within 0.1 % of its equilibrium 2 s after the start (7 time constants);
# `servoflow fit` takes the transient over [start, start + 0.2 s] and the steady state over the
# last 0.5 s of the step, both as angle differences of the estimated drum angle.
# 102 steps: 306.5 s simulated.
#
# Variants:
#   load_460g   the second calibration load (sweep and plant both; the fit reads the sweep's load_mass)
#   hw          the real rig through a motor-controller board (apply it LAST: --variant load_460g
#               --variant hw): driver.serial_board and estimator.serial_board replace driver.sim,
#               the plant and estimator.encoder; realtime. Set the device on both blocks:
#               --set board.device=/dev/ttyUSB0, hang the
#               mass of the run (set sweep.load_mass to it if it is neither 200 nor 460 g). CABLE:
#               on the sim motor this sweep pays out up to 5.3 m (200 g) / 8.0 m (460 g) of cable
#               net (the fast downward steps outrun the upward ones), more than the rig has: on
#               hardware sweep a narrower range per run (--set sweep.down.to=..., directions) or
#               rewind between runs.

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
