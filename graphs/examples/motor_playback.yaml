# sources.playback replays a recorded voltage into the DC motor: the plant of motor_bode.yaml
# driven by /motor/voltage as motor_bode recorded it, with no source or driver. In lockstep the
# replayed voltage is the recorded one at every tick (the CSV holds each double's shortest
# round-trip text), so the plant's state repeats the original run's
# (tests/plugins/test_frequency_response_graph.cpp):
#   build/bin/servoflow run graphs/examples/motor_bode.yaml --record out/motor_bode
#   build/bin/servoflow run graphs/examples/motor_playback.yaml --record out/motor_playback
graph: motor_playback
include: [motor.yaml]
clock: {mode: lockstep, period: 1ms, duration: 10s}

nodes:
  playback:
    plugin: sources.playback
    params: {recording: ../../out/motor_bode, topic: /motor/voltage, unit: V}   # relative to this file
    outputs: {out: /motor/voltage}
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
  source: [playback]
  rig: [plant]
