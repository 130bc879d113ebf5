# A Kalman filter estimating the DC motor's speed from its quantised encoder angle and the
# applied voltage, beside motor_pid's loop (which still closes on estimator.encoder with its
# 200 Hz speed filter). A second estimator.encoder without a filter gives the raw finite
# differences. tests/plugins/test_primitives_graph.cpp compares the three speeds with the truth.
#   plant -> estimator -> field (angle) -> kalman <- driver (voltage)
# The model is the plant's (motor.yaml's m1), load side, x = [angle rad, speed rad/s, current A]:
#   d angle/dt = speed
#   d speed/dt = -(Bm/Jm) speed + (r Km/Jm) i             = -10 speed + 4 i
#   di/dt      = -(Kb/(r L)) speed - (R/L) i + v/L        = -1000 speed - 100 i + 1000 v
# discretised at the block's 1 ms by zero-order hold (exact: the driver holds v over a tick).
# r: one count's uniform quantisation, (2 pi / 4096)^2 / 12 rad^2. q: a small white torque and
# voltage disturbance density that keeps the filter from trusting the model blindly.
graph: motor_kalman
include: [motor.yaml]
clock: {mode: lockstep, period: 1ms, duration: 3s}

nodes:
  trajectory:
    plugin: trajectory.cosine
    params: {amplitude: 0.5, duration: 1.0, start_time: 0.5}
    outputs: {reference: /motor/reference}
  pid:
    plugin: control.pid
    params: {kp: 150.0, ki: 50.0, kd: 3.0, output_min: -24.0, output_max: 24.0,
             derivative: rates, output_unit: V}
    inputs: {reference: /motor/reference, measured: /motor/estimate}
    outputs: {command: /motor/command}
  driver:
    plugin: driver.sim
    params: {min: -24.0, max: 24.0, unit: V}
    inputs: {command: /motor/command}
    outputs: {applied: /motor/voltage}
  plant:
    plugin: plant.dc_motor
    rate: 10kHz
    params:
      motor: ${motors.m1}
      integration_step: 1e-4
      counts_per_rev: ${encoders.counts_per_rev}
    inputs: {voltage: /motor/voltage}
    outputs: {truth: /motor/plant_state, sensors: /motor/sensors}
  estimator:
    plugin: estimator.encoder
    params:
      counts_per_rev: ${encoders.counts_per_rev}
      velocity_filter_hz: 200
    inputs: {sensors: /motor/sensors}
    outputs: {estimate: /motor/estimate}
  raw_encoder:
    plugin: estimator.encoder
    params:
      counts_per_rev: ${encoders.counts_per_rev}
    inputs: {sensors: /motor/sensors}
    outputs: {estimate: /motor/raw_estimate}
  angle:
    plugin: math.field
    params: {field: position, unit: rad}
    inputs: {in: /motor/estimate}
    outputs: {out: /motor/angle}
  kalman:
    plugin: estimator.kalman
    params:
      a: [[0, 1, 0], [0, -10, 4], [0, -1000, -100]]
      b: [[0], [0], [1000]]
      c: [[1, 0, 0]]
      q: [[0, 0, 0], [0, 1.0, 0], [0, 0, 1.0e4]]
      r: [[1.96e-7]]
      time: continuous
      position_state: 0
      velocity_state: 1
      input_unit: V
      measurement_unit: rad
      estimate_unit: rad
    inputs: {measurement: /motor/angle, input: /motor/voltage}
    outputs: {estimate: /motor/kalman_estimate, innovation: /motor/innovation}

processes:
  control: [trajectory, pid]
  rig: [driver, plant, estimator]
  observe: [raw_encoder, angle, kalman]
