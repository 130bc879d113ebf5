# A geared PM DC motor: the two-link paper's motor (Fateh & Izadbakhsh, Table I).
motors:
  m1:
    R: 0.1          # Ohm
    L: 0.001        # H
    Km: 0.02        # N*m/A
    Kb: 0.02        # V*s/rad
    Jm: 0.0001      # kg*m^2, rotor side
    Bm: 0.001       # N*m*s/rad, rotor side
    gear_ratio: 0.02
encoders:
  counts_per_rev: 4096

# The motor-controller board the `hw` variants talk to (docs/board-protocol.md): one serial line
# shared by the driver and the estimator. Point it at the real device or at `servoflow board-emu`
# with one flag: --set board.device=/dev/ttyUSB0 (a definition, seen by every node that uses it).
board:
  device: /dev/ttyUSB0
  baud: 1000000
