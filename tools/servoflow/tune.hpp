#pragma once
// `servoflow tune GRAPH --loop NODE`: Ziegler-Nichols tuning of one PID loop of a graph by running
// the graph in lockstep, in this process, repeatedly (servoflow::run_graph), with overrides on the
// loop node:
//   ultimate  P only (ki = kd = 0, and the torque loop of a control.dual_pid off); kp bracketed by
//             doubling/halving, then bisected on the decay ratio of the error oscillation of one
//             channel until it is 1 (components/control/ziegler_nichols.hpp) -> Ku, Pu;
//   relay     the node replaced by control.relay (same ports, through a graph overlay, as a
//             variant would), relaying on the analysed channel only (the others get the
//             feedforward alone; --relay-all: every channel) -> amplitude and period of the error
//             -> Ku = 4 d / (pi a1) with a1 the fundamental's amplitude, Pu; refused when the run
//             faulted or the oscillation is not a settled limit cycle;
//   reaction  the node replaced by control.constant (the loop opened, a step of its output on
//             one channel) -> tangent at the steepest slope of the measured field -> R, L.
// Then the ZN P/PI/PID gains of each method side by side in the node's own gain units (the
// paper's Table 4 next to them for a control.dual_pid, the ICaSbot controller).
// control.dual_pid: the loop tuned is Eq. (18)'s speed loop (P, I on the drum angle, D on the
// drum speed), `--loop NODE` or `--loop NODE.speed`; its torque PID is switched off for every run
// (the paper tuned Eq. 18 before adding Eq. 19's torque loop).

#include <string>
#include <vector>

namespace servoflow {

struct TuneOptions {
  std::string graph;
  std::vector<std::string> variants;
  std::vector<std::string> sets;
  std::string loop;                 // NODE or NODE.speed
  std::string method = "all";       // ultimate | relay | reaction | all
  int channel = 0;                  // 0-based, as the recorded fields (position.0)
  std::string out_dir;              // recordings, tune.md, plots
  int domain = -1;                  // DDS domain of the runs (default: the graph's)
  double duration_s = -1;           // per run (default: the graph's clock.duration)
  double reaction_duration_s = -1;  // the open-loop run (default: duration_s)
  double from_s = 0;                // analysis window start (oscillation)
  double kp_start = -1;             // default: the node's kp (1 if <= 0)
  double kp_min = -1, kp_max = -1;  // default: kp_start / 1000, kp_start * 1000
  double min_amplitude = -1;        // error oscillations below this are noise (default: 5 encoder counts, from the data)
  double tolerance = 0.02;          // bisection stops at kp_unstable / kp_stable - 1 <= tolerance
  int max_runs = 30;
  double relay_amplitude = -1;      // default: 10 % of the larger output limit (1 if unlimited)
  double relay_hysteresis = 0;      // input unit
  bool relay_all = false;           // relay on every channel (default: the analysed one only)
  double step = -1;                 // reaction step (output unit); default: 20 % of the larger output limit
  double step_time = -1;            // default: 10 % of the reaction run
  bool progress = true;             // a progress line, only when stderr is a terminal
};

int tune_loop(const TuneOptions& options);

}  // namespace servoflow
