# motor_pid with a second-order Butterworth low-pass (filters.low_pass) on the encoder estimate
# the PID reads: every field of the joint state (angle, speed) is filtered at 150 Hz.
#   trajectory -> pid -> driver -> plant -> estimator -> lowpass -> pid
# tests/plugins/test_primitives_graph.cpp checks the filtered topic against the filter's
# closed form applied to the recorded estimate.
graph: motor_lowpass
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
    inputs: {reference: /motor/reference, measured: /motor/estimate_filtered}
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
  lowpass:
    plugin: filters.low_pass
    params: {order: 2, cutoff: 150, damping: 0.7071067811865476, message: joint_state, unit: rad}
    inputs: {in: /motor/estimate}
    outputs: {out: /motor/estimate_filtered}

processes:
  control: [trajectory, lowpass, pid]
  rig: [driver, plant, estimator]
