# One DC motor tracking a cosine position profile with a PID on the encoder estimate.
#   trajectory -> pid -> driver -> plant -> estimator -> pid
# The plant integrates at 10 kHz under a 1 kHz controller; every edge is a DDS topic.
graph: motor_pid
include: [motor.yaml]
clock: {mode: lockstep, period: 1ms, duration: 10s}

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

processes:
  control: [trajectory, pid]
  rig: [driver, plant, estimator]
