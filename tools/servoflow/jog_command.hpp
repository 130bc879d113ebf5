#pragma once
// `servoflow jog`: one motor at a chosen PWM for a while, as the ICaSbot paper's software did ("run
// each motor separately with a desired speed by producing its related PWM"). Not a second path to
// the board: it checks the request against the graph's own driver, then runs the jog graph
// (graphs/examples/jog.yaml by default) through the normal runner with the jog node's channel,
// value and window set, so every limit of the driver, its out-of-range refusal and the board's
// watchdog apply exactly as in any other run.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "servoflow/runner.hpp"

namespace servoflow::tools {

struct JogOptions {
  std::string graph;               // default: graphs/examples/jog.yaml (cwd, then the source tree)
  std::vector<std::string> variants;
  std::vector<std::string> sets;
  std::string node = "jog";        // the control.constant node that makes the command
  int channel = -1;
  double pwm_percent = 0;          // signed: the sign is the direction
  std::string for_text = "1s";
  double tail_s = 0.25;            // run on at 0 after the window, so the stop is recorded
  bool clamp = false;              // beyond the driver's limits: jog at the limit instead of refusing
  std::string record_dir;
  int domain = -1;
  bool fifo = false;
  bool progress = true;
};

CLI::App* add_jog_command(CLI::App& app, JogOptions& options);
// Exit code kExitUsage for a refused request (nothing ran, nothing was sent); otherwise the run's
// report (report.exit_code). `realtime` says whether the run was a realtime one.
RunReport run_jog(const JogOptions& options, const std::string& command_line, bool& realtime);

}  // namespace servoflow::tools
