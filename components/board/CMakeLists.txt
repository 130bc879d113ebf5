# The motor-controller board's serial protocol (docs/board-protocol.md): CRC, frames, messages, the
# incremental parser, the host-side client, the reference board logic the emulator runs, and a
# termios serial port. std + POSIX only (no DDS, no YAML): the emulator, the HIL tests and the
# plugins all use it, and a firmware author can read it as the reference implementation.
servoflow_component_family()
