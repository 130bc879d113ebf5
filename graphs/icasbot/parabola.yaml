# ICaSbot tracking the parabola of Eq. (20) (Korayem et al., Section 5): Eq. 19 against the
# speed-only feedforward and the traditional PID; variants for the 0.2 s step and the rig (hw).
#   trajectory -> ik -> dynamics -> pwm_map -> controller -> driver -> plant -> estimator
# The data flow, every variant, the gains and why: docs/graphs.md#icasbot-parabola.
graph: icasbot_parabola
include: [robot.yaml]
clock: {mode: lockstep, period: 1ms, duration: 5.69s}   # the path of Eq. (20); hold_end runs on

nodes:
  trajectory:
    plugin: trajectory.parabola
    rate: 100Hz
    params: {duration: 5.69, x_travel_cm: 5.0, z_offset_cm: 85.0, scale: 0.01, z_axis: down}
    outputs: {reference: /icasbot/reference_pose}

  ik:
    plugin: kinematics.cable_ik
    rate: 100Hz
    params:
      geometry: ${geometry}
    inputs: {reference: /icasbot/reference_pose}
    outputs: {drum_reference: /icasbot/drum_reference}

  dynamics:
    plugin: dynamics.cable_inverse
    rate: 100Hz
    params:
      geometry: ${geometry}
      platform: ${platform}
      kp: [4, 4, 4, 4, 4, 4]
      kd: [4, 4, 4, 4, 4, 4]
      motor:
        J: ${motors.inertia}
        c: 0.0
      evaluate_at: measured
    inputs:
      reference: /icasbot/reference_pose
      measured: /icasbot/estimated_pose
      drum_reference: /icasbot/drum_reference
    outputs: {tension: /icasbot/tension, motor_torque: /icasbot/motor_torque}

  pwm_map:
    plugin: pwm_map.icasbot
    rate: 100Hz
    params:
      tables: ${pwm_tables}
      regime: auto
      transient_duration: 0.2
      torque: input
    inputs: {drum_reference: /icasbot/drum_reference, motor_torque: /icasbot/motor_torque}
    outputs: {feedforward: /icasbot/pwm_feedforward}

  controller:
    plugin: control.dual_pid
    rate: 100Hz
    params:
      channels: 6
      kp: 0.035
      ki: 0.02
      kd: 0.004
      pid_units: {pwm: fraction, angle: rad}
      torque: {kp: 1.0, ki: 1.0, kd: 0.0, limit: 0.05}
      drum_radius: ${geometry.drum_radius}
      output_min: -1.0
      output_max: 1.0
      anti_windup: clamp
    inputs:
      drum_reference: /icasbot/drum_reference
      measured: /icasbot/drum_state
      feedforward: /icasbot/pwm_feedforward
      tension_reference: /icasbot/tension
    outputs: {command: /icasbot/pwm_command}

  driver:
    plugin: driver.sim           # the L298-like H-bridge: sign = direction, |duty| <= 1
    rate: 100Hz
    params: {channels: 6, min: -1.0, max: 1.0, unit: "1"}
    inputs: {command: /icasbot/pwm_command}
    outputs: {applied: /icasbot/pwm}

  plant:
    plugin: plant.cable_robot
    rate: 1kHz
    params:
      geometry: ${geometry}
      platform: ${platform}
      motors: ${motors}
      motor_model: table_inverse   # or physical: the DC motors identified from Tables 2-3 (variant physical)
      drum_motors_physical: ${drum_motors_physical}
      plant_mismatch: 1.0
      motor_mismatch: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]  # per motor, times plant_mismatch (robustness.yaml varies them)
      substep: 5.0e-4          # 2 substeps per tick: tracking within 1e-5 m of 0.2 ms substeps, tensions within 0.01 N
      counts_per_rev: ${encoders.counts_per_rev}
      load_cell_noise_std: ${load_cells.noise_std}
      seed: ${load_cells.seed}
    inputs: {pwm: /icasbot/pwm}
    outputs:
      pose: /icasbot/plant_pose
      drum_state: /icasbot/plant_drum_state
      sensors: /icasbot/sensors

  estimator:
    plugin: estimator.cable
    rate: 100Hz
    params:
      geometry: ${geometry}
      counts_per_rev: ${encoders.counts_per_rev}
      velocity_filter_hz: 20.0
    inputs: {sensors: /icasbot/sensors}
    outputs: {drum_state: /icasbot/drum_state, pose: /icasbot/estimated_pose}

variants:
  eq19:
    description: Eq. (19), the default (speed + torque feedforward, PID on drum angle/speed and on torque)
    nodes: {}
  eq18:
    description: Eq. (18) with the full Eq. (12) feedforward; no torque PID
    nodes:
      controller:
        params: {torque: {kp: 0.0, ki: 0.0, kd: 0.0}}
        inputs: {tension_reference: null}
  speed_feedforward:
    description: Eq. (12) with tau = 0 (speed-only feedforward) + the Eq. (18) PID
    nodes:
      pwm_map: {params: {torque: zero}, inputs: {motor_torque: null}}
      controller:
        params: {torque: {kp: 0.0, ki: 0.0, kd: 0.0}}
        inputs: {tension_reference: null}
  traditional:
    description: the Eq. (18) PID on the encoders only, no feedforward (the paper's traditional approach)
    nodes:
      controller:
        params: {torque: {kp: 0.0, ki: 0.0, kd: 0.0}}
        inputs: {feedforward: null, tension_reference: null}
  hold_end:
    description: run to 6.5 s with the end pose of Eq. (20) held (the abrupt stop at 5.69 s)
    clock: {duration: 6.5s}
  waypoints:
    description: the same robot and controller on a task-space waypoint path (smooth quintic
      blend, rising and falling, with a small yaw) instead of Eq. (20)
    nodes:
      trajectory:
        plugin: trajectory.waypoints
        params:
          times: [0.0, 1.5, 3.5, 5.5]
          points:
            - [0.0, 0.0, 0.85, 0.0, 0.0, 0.0]
            - [0.03, 0.02, 0.92, 0.0, 0.0, 0.0]
            - [-0.02, 0.01, 1.02, 0.0, 0.0, 0.02]
            - [0.0, 0.0, 0.95, 0.0, 0.0, 0.0]
          blend: smooth
  hw:
    description: the ICaSbot on a motor-controller board (or servoflow board-emu --model icasbot), in realtime
    clock: {mode: realtime}
    nodes:
      driver:
        plugin: driver.serial_board
        params: {device: "${board.device}", baud: "${board.baud}", channels: 6, min: -1.0, max: 1.0,
                 watchdog_timeout: 50ms, feedback_timeout: 100ms}
        # docs/safety.md: the path needs at most 18 % duty and 0.13 rad of drum error in simulation.
        guards:
          saturation: {level: 0.98, window: 1s, fraction: 0.5}
          stall: {measured: /icasbot/drum_state, min_command: 0.3, min_motion: 0.05, for: 0.5s}
          following_error: {reference: /icasbot/drum_reference, measured: /icasbot/drum_state, max: 0.5, for: 0.3s}
      plant: null
      sensor_board:
        plugin: estimator.serial_board
        rate: 100Hz
        params:
          device: ${board.device}
          baud: ${board.baud}
          channels: 6
          counts_per_rev: ${encoders.counts_per_rev}
          load_cells: 6
          load_cell_offset: ${load_cells.offset}
          load_cell_scale: ${load_cells.scale}
          overload: 10.0
          feedback_rate: 500Hz
          zero_on_activate: false
        outputs: {sensors: /icasbot/sensors}
  physical:
    description: the plant's drum motors are the DC motors identified from Tables 2-3
      (drum_motors_physical), so the PWM map is an approximation of the plant, as on the rig
    nodes:
      plant: {params: {motor_model: physical}}
  step_200ms:
    description: the paper's 0.2 s control step (duty held 0.2 s); encoders still sampled at 100 Hz
    nodes:
      # The trajectory stays at 100 Hz: the 5 Hz blocks read the sample of their own instant (the
      # same values a 5 Hz trajectory would give), and the recorded reference is the path itself,
      # not 5 Hz chords of it, so errors and the distance to the path count between the steps too.
      ik: {rate: 5Hz}
      dynamics: {rate: 5Hz}
      pwm_map: {rate: 5Hz}
      controller: {rate: 5Hz}
      driver: {rate: 5Hz}
