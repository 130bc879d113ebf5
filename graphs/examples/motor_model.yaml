# A DC motor model as a graph: systems.state_space holds motor.yaml's m1 (load side; see
# motor_kalman.yaml for the matrices) discretised by zero-order hold at 1 ms, driven open loop
# by a logarithmic chirp beside plant.dc_motor (RK4 at 10 kHz) on the same voltage. With D = 0
# the model has no direct feedthrough and ticks like the plant, so both publish the speed at
# t_k from the voltage held over the tick before: tests/plugins/test_primitives_graph.cpp
# compares them sample by sample, and the graph computes their difference itself (math.field,
# math.sum).
#   chirp -> /motor/voltage -> plant (truth), model (speed); speed - truth.speed -> /motor/model_error
graph: motor_model
include: [motor.yaml]
clock: {mode: lockstep, period: 1ms, duration: 4s}

nodes:
  chirp:
    plugin: sources.chirp
    params: {amplitude: 6.0, start_frequency: 0.5, end_frequency: 100, duration: 4s,
             sweep: logarithmic, unit: V}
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
  model:
    plugin: systems.state_space
    params:
      a: [[0, 1, 0], [0, -10, 4], [0, -1000, -100]]
      b: [[0], [0], [1000]]
      c: [[0, 1, 0]]
      input_unit: V
      output_unit: rad/s
    inputs: {in: /motor/voltage}
    outputs: {out: /motor/model_speed}

  plant_speed:
    plugin: math.field
    params: {field: velocity, unit: rad}
    inputs: {in: /motor/plant_state}
    outputs: {out: /motor/plant_speed}
  error:
    plugin: math.sum
    params: {signs: "+-", unit: rad/s}
    inputs: {in0: /motor/model_speed, in1: /motor/plant_speed}
    outputs: {out: /motor/model_error}

processes:
  source: [chirp]
  rig: [plant]
  model: [model, plant_speed, error]
