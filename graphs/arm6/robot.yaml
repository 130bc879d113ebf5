# The UR5e-class arm of robot.urdf, described for the chain components: what a URDF does not hold,
# one drive per URDF joint (a geared PM DC motor with the two-link paper's third-order model), the
# encoders, the joint friction and the supply.
#
# Universal Robots publishes the joints' torques (150 N*m size 3, 28 N*m size 1) and speeds
# (180 deg/s), not their motors or gears, so the drives are sized from those figures by four rules
# (tests/unit/chain/test_arm6.cpp checks the numbers below against them):
#   supply    V = 48 V (UR's joint bus voltage); gear r = 1/101 (load/motor, a strain-wave gear's
#             typical ratio; assumed)
#   speed     no-load speed at the load, r V / Kb, is twice the published joint speed (pi rad/s),
#             so the full speed is reached with half the stall torque left:  Kb = r V / (2 pi)
#             = 0.0756 V*s/rad, and Km = Kb (SI units)
#   torque    stall torque at the load at the supply voltage, (Km/r) V/R, is the published joint
#             torque, so the 48 V saturation bounds the torque where UR's rating does:
#             R = Km V / (r tau_max) = 2.445 Ohm (150 N*m), 13.10 Ohm (28 N*m)
#   dynamics  electrical time constant L/R = 0.5 ms; mechanical time constant R Jm/(Km Kb) = 5 ms
#             (typical servo-motor figures); rotor damping Bm = Jm / (0.5 s)
# Joint friction (assumed): Coulomb 2 % of the joint torque, viscous 2 % of it at full speed.
# Encoders: 2^20 counts per load-side revolution (UR's absolute joint encoders are of this class).

urdf: robot.urdf   # relative to this file
base_link: base_link
tip_link: tool0

supply:
  voltage_limit: 48.0  # V
  min: -48.0
  max: 48.0

drives:
  shoulder_pan_joint: &size3
    motor:
      R: 2.44462          # Ohm
      L: 0.00122231       # H
      Km: 0.075638        # N*m/A
      Kb: 0.075638        # V*s/rad
      Jm: 1.17014e-05     # kg*m^2, rotor side (0.119 kg*m^2 reflected)
      Bm: 2.34028e-05     # N*m*s/rad, rotor side (0.239 reflected)
      gear_ratio: 0.00990099  # 1/101
    counts_per_rev: 1048576
    friction: {viscous: 0.95493, coulomb: 3.0, coulomb_velocity: 0.01}
  shoulder_lift_joint: *size3
  elbow_joint: *size3
  wrist_1_joint: &size1
    motor:
      R: 13.0962
      L: 0.00654809
      Km: 0.075638
      Kb: 0.075638
      Jm: 2.18427e-06     # 0.0223 kg*m^2 reflected
      Bm: 4.36853e-06     # 0.0446 reflected
      gear_ratio: 0.00990099
    counts_per_rev: 1048576
    friction: {viscous: 0.178254, coulomb: 0.56, coulomb_velocity: 0.01}
  wrist_2_joint: *size1
  wrist_3_joint: *size1
