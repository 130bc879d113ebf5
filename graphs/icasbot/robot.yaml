# ICaSbot, the six-cable suspended robot of Korayem et al. (Scientia Iranica 2013): geometry,
# platform, motors, PWM tables, sensors. Included by the ICaSbot graphs (${geometry}, ...).
# The geometry is ASSUMED (the paper publishes none): docs/graphs.md#icasbot-robot and
# docs/papers.md. Every top-level map is bound strictly by the blocks.

geometry:
  anchors:            # A_i, world frame, m (ASSUMED)
    - [0.104188906600158, 0.590884651807325, 0.0]
    - [-0.104188906600158, 0.590884651807325, 0.0]
    - [-0.563815572471545, -0.205212085995401, 0.0]
    - [-0.459626665871387, -0.385672565811924, 0.0]
    - [0.459626665871387, -0.385672565811924, 0.0]
    - [0.563815572471545, -0.205212085995401, 0.0]
  platform_points:    # b_i, platform frame, m (ASSUMED)
    - [0.091925333174277, 0.077134513162385, 0.0]
    - [-0.091925333174277, 0.077134513162385, 0.0]
    - [-0.112763114494309, 0.04104241719908, 0.0]
    - [-0.020837781320032, -0.118176930361465, 0.0]
    - [0.020837781320032, -0.118176930361465, 0.0]
    - [0.112763114494309, 0.04104241719908, 0.0]
  drum_radius: 0.015  # m: from tau = r m g with the paper's 0.0294 N*m at 200 g (Section 4.1)
  z_axis: down        # docs/papers.md: g = [0, 0, -mg, 0] on the left of Eq. (1) means Z points down
  reference_pose: [0.0, 0.0, 0.85, 0.0, 0.0, 0.0]   # m, rad: drum angles are 0 here (home, start of Eq. 20)

# Platform (end-effector) of Eq. (1). Not published: 1.0269 kg makes every cable carry 200 g at
# home, the paper's reference load (r T = 0.0294 N*m); the inertia is an assumed small plate.
platform:
  mass: 1.0269        # kg (ASSUMED, docs/papers.md)
  inertia:            # kg*m^2, body frame about the centre of mass (ASSUMED)
    - [0.0037, 0.0, 0.0]
    - [0.0, 0.0037, 0.0]
    - [0.0, 0.0, 0.0074]
  gravity: 9.81       # m/s^2

# The PWM map of Eq. (12), PWM[%] = d n^3 + e n^2 + f n + a tau + b, n = drum speed magnitude in rpm,
# tau in N*m; one row [d, e, f, a, b] per motor (1-6) and direction, the paper's numbers as printed.
# Table 2 (transient: the first 0.2 s after a start from rest) is quadratic (d = 0).
pwm_tables:
  transient: &table2
    up:
      - [0, 0.00327, 0.27908, 108.55, 8.59]   # motor 1
      - [0, 0.00344, 0.30371, 108.81, 8.13]   # motor 2
      - [0, 0.00357, 0.27498, 113.21, 8.16]   # motor 3
      - [0, 0.00384, 0.28683, 101.55, 8.38]   # motor 4
      - [0, 0.00278, 0.32256, 111.13, 8.08]   # motor 5
      - [0, 0.00412, 0.22306, 125.65, 7.78]   # motor 6
    down:
      - [0, 0.00313, 0.23742, -49.74, 9.17]   # motor 1
      - [0, 0.0045, 0.16908, -41.45, 10.07]   # motor 2
      - [0, 0.00387, 0.21694, -56.99, 9.8]   # motor 3
      - [0, 0.00439, 0.23088, -47.15, 9.17]   # motor 4
      - [0, 0.00349, 0.25659, -43.78, 9.53]   # motor 5
      - [0, 0.00366, 0.21438, -43.52, 8.7]   # motor 6
  steady_state: &table3
    up:
      - [0.00011, -0.00884, 0.41651, 103.62, 6.9]   # motor 1
      - [0.00013, -0.00978, 0.41734, 116.58, 6.75]   # motor 2
      - [0.00029, -0.01975, 0.73202, 103.62, 9.63]   # motor 3
      - [0.00011, -0.00777, 0.36483, 110.1, 6.72]   # motor 4
      - [0.00014, -0.01197, 0.48955, 129.53, 5.63]   # motor 5
      - [0.00012, -0.00978, 0.42073, 108.8, 6]   # motor 6
    down:
      - [0.00011, -0.009, 0.38213, -64.76, 7.87]   # motor 1
      - [0.00008, -0.00619, 0.28112, -51.81, 8.34]   # motor 2
      - [0.00006, -0.00509, 0.28136, -64.76, 8.04]   # motor 3
      - [0.00008, -0.00582, 0.30402, -83.16, 8.55]   # motor 4
      - [0.00011, -0.00902, 0.37596, -51.81, 7.66]   # motor 5
      - [0.00006, -0.0042, 0.24346, -57, 7.47]   # motor 6

# The simulated drum motors (plant.cable_robot, components/motor/drum_motor.hpp): consistent with
# the tables by construction (their steady state inverts Table 3; Table 2's intercept a tau + b is
# the breakaway duty from rest). Table 1 (Buhler 1.61.070.304, 12 V, 150 rpm, 1:175) gives no
# electrical parameters, so none are modelled.
motors:
  steady_state: *table3
  start_up: *table2
  inertia: 3.0e-3     # kg*m^2 at the drum (ASSUMED: fitted so a start from rest resembles Table 2;
                      # mechanical time constant 0.05-0.08 s)

# PHYSICAL DRUM MOTORS, the second motor model (components/motor/physical_drum_motor.hpp; the
# plants' `motor_model: physical`, the graphs' variant `physical`): a 12 V armature (R, L, Km = Kb) behind an H-bridge, the 1:175 gearbox
# (efficiency driving / back-driven), the drum (J) and a friction with Coulomb, Stribeck, viscous,
# load-proportional and static (breakaway) parts per direction. IDENTIFIED from Tables 3 and 2
# above by motor::identify_drum_motor (Levenberg-Marquardt, components/motor/
# drum_motor_identification.hpp): Table 3's PWM at 0-50 rpm and both loads for R, Km, mu_k and the
# kinetic friction; then Table 2 as the simulated mean speed over the first 0.2 s from rest for J
# and the static friction. tests/unit/motor/test_drum_motor_identification.cpp re-runs it, checks
# these numbers and prints this block when they differ. Fixed, not identifiable from speed-PWM
# tables: supply_voltage, gear_ratio (Table 1), inductance, the efficiencies and the dead band
# (docs/drum-motor-physics.md says why, and how the result compares with Table 1).
drum_motors_physical:
  supply_voltage: 12.0      # V (Section 3.2)
  gear_ratio: 175.0         # Table 1
  inductance: 2.0e-3        # H, ASSUMED (L/R ~ 1 ms, far below the 0.2 s window: no effect on the tables)
  efficiency_drive: 0.65    # ASSUMED (a 1:175 spur train, 4 stages); enters only through R = g eta_d Ke
  efficiency_back: 0.4615   # 2 - 1/0.65: the same mesh friction run backwards
  dead_band: 0.0            # duty; the tables cannot tell it from Coulomb friction
  # per motor: [resistance ohm, torque_constant N*m/A (motor side), inertia kg*m^2 (drum side), load_friction]
  motor:
    - [2.12654, 0.00184456, 0.00286073, 0.222639]   # motor 1
    - [2.03458, 0.00177156, 0.00306209, 0.380695]   # motor 2
    - [1.88881, 0.001657, 0.00270278, 0.221324]   # motor 3
    - [2.35737, 0.00178311, 0.0028982, 0.135386]   # motor 4
    - [2.33479, 0.00188844, 0.00300271, 0.418307]   # motor 5
    - [1.89586, 0.00167923, 0.00310679, 0.30818]   # motor 6
  # per motor and direction, drum side: [coulomb N*m, stribeck N*m, stribeck_speed rad/s, viscous N*m*s/rad,
  #   breakaway N*m, static_load_friction]
  up:
    - [0, 0.0846232, 3.67935, 0.00952103, 0.104697, 0.289346]   # motor 1
    - [0, 0.0830268, 3.3092, 0.0115458, 0.0994173, 0.292357]   # motor 2
    - [0, 0.122263, 2.72792, 0.0440596, 0.127263, 0.344697]   # motor 3
    - [0, 0.069395, 3.09868, 0.0100314, 0.086574, 0.0509159]   # motor 4
    - [0, 0.0713488, 4.09787, 0.00395596, 0.0982152, 0.224143]   # motor 5
    - [0, 0.0779124, 3.75137, 0.00850453, 0.099384, 0.515682]   # motor 6
  down:
    - [0.0307279, 0.0679707, 4.17537, 0, 0.11414, 0.409193]   # motor 1
    - [0.0305906, 0.0692059, 3.56929, 0, 0.120344, 0.50769]   # motor 2
    - [0.0367225, 0.0610417, 4.16497, 0, 0.118669, 0.323079]   # motor 3
    - [0.052285, 0.0377103, 3.2232, 0, 0.0964115, 0.512056]   # motor 4
    - [0.017941, 0.0711207, 4.12387, 0, 0.109686, 0.51715]   # motor 5
    - [0.0418224, 0.0481356, 3.13176, 0, 0.105025, 0.476259]   # motor 6

# Encoders: 600 lines read in quadrature by the paper's PCB, 2400 counts per drum revolution
# (Section 3.3; the encoder sits on the 3 cm shaft, i.e. counts the drum's angle).
encoders:
  counts_per_rev: 2400

# Load cells, one per cable (Section 3.1). Noise not published: 0.02 N (2 g) std is ASSUMED.
# offset/scale: the calibration of each cell behind the board's 24-bit ADC, tension = (raw - offset)
# * scale (docs/board-protocol.md, CONFIG). ASSUMED (no real rig here): the hw variant's
# estimator.serial_board converts with them, and `servoflow board-emu --model icasbot` produces
# raw = offset + T / scale with them; a real rig's calibration goes here.
load_cells:
  noise_std: 0.02     # N
  seed: 7
  offset: [81234, -40210, 12000, 5600, -7300, 30450]                 # raw counts at zero load
  scale: [1.0e-4, 1.1e-4, 0.95e-4, 1.05e-4, 0.9e-4, 1.0e-4]          # N per count

# The motor-controller board the `hw` variants talk to (docs/board-protocol.md): one serial line
# shared by the driver and the estimator. Point it at the real device or at `servoflow board-emu`
# with one flag: --set board.device=/dev/ttyUSB0 (a definition, seen by every node that uses it).
board:
  device: /dev/ttyUSB0
  baud: 1000000
