# The DC motor's frequency response measured as an experiment (graphs/examples/motor_bode_experiment.yaml):
# a Schroeder multi-sine voltage drives motor.yaml's m1 open loop through driver.sim, as
# motor_pid's PID would. The 16 lines sit on the DFT bins of the 2 s period (bins 1..200 of
# 2000 samples at 1 kHz: 0.5..100 Hz), so whole periods of the recording give the response at
# each line without leakage (components/identification). 2 V per line peaks at 20.7 V, inside
# the driver's 24 V, so the motor stays linear. The first period is the transient and is dropped.
#   excitation -> driver -> /motor/voltage -> plant -> /motor/plant_state (speed: velocity.0)
graph: motor_bode
include: [motor.yaml]
clock: {mode: lockstep, period: 1ms, duration: 10s}

nodes:
  excitation:
    plugin: sources.multi_sine
    params:
      frequencies: [0.5, 1, 1.5, 2, 3, 4, 5, 7, 10, 14, 20, 28, 40, 56, 80, 100]
      amplitude: 2.0
      phases: schroeder
      unit: V
    outputs: {out: /motor/command}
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

processes:
  source: [excitation]
  rig: [driver, plant]
