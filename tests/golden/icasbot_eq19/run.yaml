graph_file: graphs/icasbot/parabola.yaml
variants: [eq19]
sets: []
process: all
resolved:
  graph: icasbot_parabola
  include: [robot.yaml]
  clock: {mode: lockstep, period: 1ms, duration: 5.69s}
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
      plugin: driver.sim
      rate: 100Hz
      params: {channels: 6, min: -1.0, max: 1.0, unit: 1}
      inputs: {command: /icasbot/pwm_command}
      outputs: {applied: /icasbot/pwm}
    plant:
      plugin: plant.cable_robot
      rate: 1kHz
      params:
        geometry: ${geometry}
        platform: ${platform}
        motors: ${motors}
        plant_mismatch: 1.0
        motor_mismatch: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
        substep: 5.0e-4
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
          inputs: {tension_reference: ~}
    speed_feedforward:
      description: Eq. (12) with tau = 0 (speed-only feedforward) + the Eq. (18) PID
      nodes:
        pwm_map: {params: {torque: zero}, inputs: {motor_torque: ~}}
        controller:
          params: {torque: {kp: 0.0, ki: 0.0, kd: 0.0}}
          inputs: {tension_reference: ~}
    traditional:
      description: the Eq. (18) PID on the encoders only, no feedforward (the paper's traditional approach)
      nodes:
        controller:
          params: {torque: {kp: 0.0, ki: 0.0, kd: 0.0}}
          inputs: {feedforward: ~, tension_reference: ~}
    hold_end:
      description: run to 6.5 s with the end pose of Eq. (20) held (the abrupt stop at 5.69 s)
      clock: {duration: 6.5s}
    waypoints:
      description: the same robot and controller on a task-space waypoint path (smooth quintic blend, rising and falling, with a small yaw) instead of Eq. (20)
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
          params: {device: "${board.device}", baud: "${board.baud}", channels: 6, min: -1.0, max: 1.0, watchdog_timeout: 50ms, feedback_timeout: 100ms}
          guards:
            saturation: {level: 0.98, window: 1s, fraction: 0.5}
            stall: {measured: /icasbot/drum_state, min_command: 0.3, min_motion: 0.05, for: 0.5s}
            following_error: {reference: /icasbot/drum_reference, measured: /icasbot/drum_state, max: 0.5, for: 0.3s}
        plant: ~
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
    step_200ms:
      description: the paper's 0.2 s control step (duty held 0.2 s); encoders still sampled at 100 Hz
      nodes:
        ik: {rate: 5Hz}
        dynamics: {rate: 5Hz}
        pwm_map: {rate: 5Hz}
        controller: {rate: 5Hz}
        driver: {rate: 5Hz}
definitions:
  geometry:
    anchors:
      - [0.104188906600158, 0.590884651807325, 0.0]
      - [-0.104188906600158, 0.590884651807325, 0.0]
      - [-0.563815572471545, -0.205212085995401, 0.0]
      - [-0.459626665871387, -0.385672565811924, 0.0]
      - [0.459626665871387, -0.385672565811924, 0.0]
      - [0.563815572471545, -0.205212085995401, 0.0]
    platform_points:
      - [0.091925333174277, 0.077134513162385, 0.0]
      - [-0.091925333174277, 0.077134513162385, 0.0]
      - [-0.112763114494309, 0.04104241719908, 0.0]
      - [-0.020837781320032, -0.118176930361465, 0.0]
      - [0.020837781320032, -0.118176930361465, 0.0]
      - [0.112763114494309, 0.04104241719908, 0.0]
    drum_radius: 0.015
    z_axis: down
    reference_pose: [0.0, 0.0, 0.85, 0.0, 0.0, 0.0]
  platform:
    mass: 1.0269
    inertia:
      - [0.0037, 0.0, 0.0]
      - [0.0, 0.0037, 0.0]
      - [0.0, 0.0, 0.0074]
    gravity: 9.81
  pwm_tables:
    transient: &1
      up:
        - [0, 0.00327, 0.27908, 108.55, 8.59]
        - [0, 0.00344, 0.30371, 108.81, 8.13]
        - [0, 0.00357, 0.27498, 113.21, 8.16]
        - [0, 0.00384, 0.28683, 101.55, 8.38]
        - [0, 0.00278, 0.32256, 111.13, 8.08]
        - [0, 0.00412, 0.22306, 125.65, 7.78]
      down:
        - [0, 0.00313, 0.23742, -49.74, 9.17]
        - [0, 0.0045, 0.16908, -41.45, 10.07]
        - [0, 0.00387, 0.21694, -56.99, 9.8]
        - [0, 0.00439, 0.23088, -47.15, 9.17]
        - [0, 0.00349, 0.25659, -43.78, 9.53]
        - [0, 0.00366, 0.21438, -43.52, 8.7]
    steady_state: &2
      up:
        - [0.00011, -0.00884, 0.41651, 103.62, 6.9]
        - [0.00013, -0.00978, 0.41734, 116.58, 6.75]
        - [0.00029, -0.01975, 0.73202, 103.62, 9.63]
        - [0.00011, -0.00777, 0.36483, 110.1, 6.72]
        - [0.00014, -0.01197, 0.48955, 129.53, 5.63]
        - [0.00012, -0.00978, 0.42073, 108.8, 6]
      down:
        - [0.00011, -0.009, 0.38213, -64.76, 7.87]
        - [0.00008, -0.00619, 0.28112, -51.81, 8.34]
        - [0.00006, -0.00509, 0.28136, -64.76, 8.04]
        - [0.00008, -0.00582, 0.30402, -83.16, 8.55]
        - [0.00011, -0.00902, 0.37596, -51.81, 7.66]
        - [0.00006, -0.0042, 0.24346, -57, 7.47]
  motors:
    steady_state: *2
    start_up: *1
    inertia: 3.0e-3
  drum_motors_physical:
    supply_voltage: 12.0
    gear_ratio: 175.0
    inductance: 2.0e-3
    efficiency_drive: 0.65
    efficiency_back: 0.4615
    dead_band: 0.0
    motor:
      - [2.12654, 0.00184456, 0.00286073, 0.222639]
      - [2.03458, 0.00177156, 0.00306209, 0.380695]
      - [1.88881, 0.001657, 0.00270278, 0.221324]
      - [2.35737, 0.00178311, 0.0028982, 0.135386]
      - [2.33479, 0.00188844, 0.00300271, 0.418307]
      - [1.89586, 0.00167923, 0.00310679, 0.30818]
    up:
      - [0, 0.0846232, 3.67935, 0.00952103, 0.104697, 0.289346]
      - [0, 0.0830268, 3.3092, 0.0115458, 0.0994173, 0.292357]
      - [0, 0.122263, 2.72792, 0.0440596, 0.127263, 0.344697]
      - [0, 0.069395, 3.09868, 0.0100314, 0.086574, 0.0509159]
      - [0, 0.0713488, 4.09787, 0.00395596, 0.0982152, 0.224143]
      - [0, 0.0779124, 3.75137, 0.00850453, 0.099384, 0.515682]
    down:
      - [0.0307279, 0.0679707, 4.17537, 0, 0.11414, 0.409193]
      - [0.0305906, 0.0692059, 3.56929, 0, 0.120344, 0.50769]
      - [0.0367225, 0.0610417, 4.16497, 0, 0.118669, 0.323079]
      - [0.052285, 0.0377103, 3.2232, 0, 0.0964115, 0.512056]
      - [0.017941, 0.0711207, 4.12387, 0, 0.109686, 0.51715]
      - [0.0418224, 0.0481356, 3.13176, 0, 0.105025, 0.476259]
  encoders:
    counts_per_rev: 2400
  load_cells:
    noise_std: 0.02
    seed: 7
    offset: [81234, -40210, 12000, 5600, -7300, 30450]
    scale: [1.0e-4, 1.1e-4, 0.95e-4, 1.05e-4, 0.9e-4, 1.0e-4]
  board:
    device: /dev/ttyUSB0
    baud: 1000000
