# servoflow's motor_pid loop with this library's blocks in it: a low-pass prefilter on the
# reference and a lead-lag compensator after a PI controller (in place of the PID's D term):
#   trajectory -> lowpass -> pid (PI) -> lead_lag -> driver -> plant -> estimator -> pid
# Run with the installed servoflow, this folder's plugin on the path:
#   SERVOFLOW_PLUGIN_PATH=build/plugins servoflow run graphs/motor_lead_lag.yaml --record out/ll
graph: motor_lead_lag
clock: {mode: lockstep, period: 1ms, duration: 3s}

nodes:
  trajectory:
    plugin: trajectory.cosine
    params: {amplitude: 0.5, duration: 1.0, start_time: 0.5}
    outputs: {reference: /motor/raw_reference}
  prefilter:
    plugin: mylib.lowpass
    params: {message: joint_state, cutoff_hz: 20, unit: rad}
    inputs: {in: /motor/raw_reference}
    outputs: {out: /motor/reference}
  pid:
    plugin: control.pid
    params: {kp: 150.0, ki: 75.0, output_min: -24.0, output_max: 24.0, output_unit: V}
    inputs: {reference: /motor/reference, measured: /motor/estimate}
    outputs: {command: /motor/pi}
  lead_lag:
    plugin: mylib.lead_lag
    params: {gain: 1.0, zero_hz: 8.0, pole_hz: 80.0, unit: V}
    inputs: {in: /motor/pi}
    outputs: {out: /motor/command}
  driver:
    plugin: driver.sim
    params: {min: -24.0, max: 24.0, unit: V}
    inputs: {command: /motor/command}
    outputs: {applied: /motor/voltage}
  plant:
    plugin: plant.dc_motor
    rate: 10kHz
    params:   # the two-link paper's geared DC motor, as servoflow's graphs/examples/motor.yaml
      motor: {R: 0.1, L: 0.001, Km: 0.02, Kb: 0.02, Jm: 0.0001, Bm: 0.001, gear_ratio: 0.02}
      integration_step: 1e-4
      counts_per_rev: 4096
    inputs: {voltage: /motor/voltage}
    outputs: {truth: /motor/plant_state, sensors: /motor/sensors}
  estimator:
    plugin: estimator.encoder
    params: {counts_per_rev: 4096, velocity_filter_hz: 200}
    inputs: {sensors: /motor/sensors}
    outputs: {estimate: /motor/estimate}
