# motor_pid closed on a Kalman filter instead of the encoder's finite differences: the PID reads
# estimator.kalman's predicted estimate x(k|k-1) (angle and speed from the quantised encoder
# angle and the applied voltage; the model and noise as in motor_kalman.yaml). `publish:
# predicted` gives the filter no direct feedthrough, so the loop pid -> driver -> kalman -> pid
# is not algebraic. tests/plugins/test_primitives_graph.cpp checks that it tracks.
#   trajectory -> pid -> driver -> plant -> estimator -> angle -> kalman -> pid
graph: motor_kalman_loop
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
    inputs: {reference: /motor/reference, measured: /motor/kalman_estimate}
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
    inputs: {sensors: /motor/sensors}
    outputs: {estimate: /motor/estimate}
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
      publish: predicted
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
  observe: [angle, kalman]
