graph_file: graphs/examples/motor_pid.yaml
variants: []
sets: []
process: all
resolved:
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
      params: {kp: 150.0, ki: 50.0, kd: 3.0, output_min: -24.0, output_max: 24.0, derivative: rates, output_unit: V}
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
  variants:
    hw:
      description: the motor on a serial board (or servoflow board-emu), in realtime
      clock: {mode: realtime}
      nodes:
        pid:
          params: {kp: 6.25, ki: 2.0833333333333335, kd: 0.125, output_min: -1.0, output_max: 1.0, output_unit: 1}
        driver:
          plugin: driver.serial_board
          params: {device: "${board.device}", baud: "${board.baud}", channels: 1, min: -1.0, max: 1.0, watchdog_timeout: 50ms, feedback_timeout: 100ms}
          outputs: {applied: /motor/duty}
          guards:
            saturation: {level: 0.98, window: 1s, fraction: 0.5}
            stall: {measured: /motor/estimate, min_command: 0.2, min_motion: 0.02, for: 0.3s}
            following_error: {reference: /motor/reference, measured: /motor/estimate, max: 0.3, for: 0.2s}
        plant: ~
        estimator:
          plugin: estimator.serial_board
          params:
            device: ${board.device}
            baud: ${board.baud}
            counts_per_rev: ${encoders.counts_per_rev}
            velocity_filter_hz: 200
            feedback_rate: 1kHz
          inputs: ~
          outputs: {sensors: /motor/sensors, estimate: /motor/estimate}
      processes:
        rig: [driver, estimator]
definitions:
  motors:
    m1:
      R: 0.1
      L: 0.001
      Km: 0.02
      Kb: 0.02
      Jm: 0.0001
      Bm: 0.001
      gear_ratio: 0.02
  encoders:
    counts_per_rev: 4096
  board:
    device: /dev/ttyUSB0
    baud: 1000000
