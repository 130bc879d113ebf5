#pragma once
// `servoflow board-emu`: a motor-controller board on a pseudo-terminal, for running hardware
// graphs without the hardware (docs/board-protocol.md, "Emulator").

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace servoflow::tools {

struct BoardEmuOptions {
  int motors = 1;
  std::string model = "dc_motor";  // dc_motor | drum | icasbot
  std::string robot;               // icasbot: the robot file (graphs/icasbot/robot.yaml)
  std::string motor_model;         // icasbot: table_inverse | physical ("" = the plant's default)
  double substep = 5.0e-4;         // icasbot: largest integration step, s (parabola.yaml's plant)
  bool motors_given = false, counts_per_rev_given = false, lc_scale_given = false, lc_offset_given = false;
  int baud = 1000000;
  int watchdog_ms = 10000;      // the longest watchdog a CONFIG may ask for
  int feedback_hz = 10000;      // the fastest FEEDBACK rate a CONFIG may ask for
  double drop = 0.0;            // probability a frame (either direction) is lost
  double corrupt = 0.0;         // probability a frame (either direction) has one byte damaged
  double latency_ms = 0.0;      // extra one-way delay, each direction
  double stall_after = -1;      // s: the board hangs (no more output, input ignored)
  double disconnect_after = -1; // s: the board goes away (the pty closes)
  std::vector<int> jam;         // channels whose shaft is blocked (encoder frozen, motor stalled)
  double jam_after = 0;         // s: from when the jammed channels are blocked
  std::uint64_t seed = 1;
  int load_cells = -1;          // default: one per motor
  int counts_per_rev = 2400;    // ICaSbot: 4 x 600 lines
  double supply_voltage = 24.0; // dc_motor: volts at full duty
  double load_torque = 0.0;     // dc_motor: constant load at the output shaft, N m
  double mass = 0.3;            // drum: hanging mass per cable, kg
  double drum_radius = 0.015;   // drum: m (ICaSbot: 3 cm diameter shaft)
  double lc_scale = 0.001;      // true load-cell sensitivity, units (N or N m) per count
  double lc_offset = 0.0;       // true load-cell zero, counts
  double lc_noise = 0.0;        // load-cell noise, counts (Gaussian, seeded)
  bool quiet = false;
  bool fifo = false;            // SCHED_FIFO, as a board's firmware is never preempted by a compiler
};

CLI::App* add_board_emu_command(CLI::App& app, BoardEmuOptions& options);
int run_board_emu(const BoardEmuOptions& options);

}  // namespace servoflow::tools
