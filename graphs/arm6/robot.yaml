# The UR5e-class arm of robot.urdf, described for the chain components: one geared PM DC motor
# per URDF joint, the encoders, the joint friction and the supply. How the drives are sized from
# Universal Robots' published torques and speeds: docs/graphs.md#arm6-robot.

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
