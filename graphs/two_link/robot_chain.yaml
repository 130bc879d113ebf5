# The two-link arm of robot.yaml described for the chain components: robot.urdf holds the
# kinematics, inertias and limits; this file holds what a URDF does not, one drive per URDF joint
# (Table I of Fateh & Izadbakhsh for both motors), the encoders, the joint friction (none in the
# paper) and the supply. The same values as robot.yaml's motors, keyed by joint name.

urdf: robot.urdf   # relative to this file
base_link: base
tip_link: tool

supply:
  voltage_limit: 24.0  # V, Table I ("24V")
  min: -24.0
  max: 24.0

drives:
  joint1: &table_i_drive
    motor:
      R: 0.1            # Ohm
      L: 0.001          # H
      Km: 0.02          # N*m/A
      Kb: 0.02          # V*s/rad
      Jm: 0.0001        # kg*m^2, rotor side
      Bm: 0.001         # N*m*s/rad, rotor side
      gear_ratio: 0.02  # r: load angle = r x motor angle
    counts_per_rev: 4096  # load-side quadrature counts; not in the paper, servoflow's default
    friction: {viscous: 0.0, coulomb: 0.0, coulomb_velocity: 0.01}
  joint2: *table_i_drive
