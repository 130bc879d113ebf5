# The two-link elbow manipulator driven by PM DC motors of Fateh & Izadbakhsh, "Robust Control
# of a High-Speed Manipulator in State Space", Table I. Included by the two-link
# graphs; referenced from params as ${arm}, ${motors.joint1}, ...
# Where the paper is silent, the values follow servoflow's reading in docs/papers.md.

arm:
  l1: 1.0             # m, Table I
  l2: 1.0             # m, Table I
  m1: 1.0             # kg, Table I
  m2: 1.0             # kg, Table I
  g: 9.81             # m/s^2; the paper gives none (docs/papers.md)
  mass_model: point   # mass at each link's far end: matches the paper's torques (docs/papers.md)
  gravity: true       # vertical plane, angles from the horizontal (docs/papers.md)

motors:
  joint1: &table_i_motor   # Table I, both joints
    R: 0.1            # Ohm
    L: 0.001          # H
    Km: 0.02          # N*m/A
    Kb: 0.02          # V*s/rad ("Km = Kb = 0.02")
    Jm: 0.0001        # kg*m^2, rotor side
    Bm: 0.001         # N*m*s/rad, rotor side
    gear_ratio: 0.02  # r: load angle = r x motor angle
  joint2: *table_i_motor

supply:
  voltage_limit: 24.0  # V, Table I ("24V")
  min: -24.0
  max: 24.0

encoders:
  counts_per_rev: 4096  # load-side quadrature counts; not in the paper, servoflow's default
