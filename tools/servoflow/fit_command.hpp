#pragma once
// `servoflow fit DIR... --out tables.yaml`: the curve fitting of the ICaSbot paper's Section 4.2
// applied to recordings of graphs/icasbot/calibrate.yaml (a run folder, or an experiment's output
// folder with runs/*/). Per run it reads run.yaml (the control.pwm_sweep node: its command topic,
// load_mass, drum_radius, gravity -> tau = r m g, Eq. 13; the estimator node: its angle topic and
// counts_per_rev), splits each channel's recorded command into steps
// (pwm_map::segment_command_steps), takes from the estimated drum angle the mean speed over the
// first `transient` seconds of each step (Table 2) and over its last `steady_window` seconds
// (Table 3) (pwm_map::measure_step), keeps steps between min_rpm and max_rpm, fits Eqs. (14)-(17)
// per motor, direction and regime with pwm_map::fit_pwm_equation (cubic for the steady state,
// quadratic for the transient, as the paper's tables are), prints R^2, max residual and point
// counts per equation, and writes the tables in graphs/icasbot/robot.yaml's `pwm_tables` format.
// With --compare ROBOT.yaml it also prints how far the fitted equations are from that file's
// tables: max |PWM difference| over the grid n = 5, 10, ..., 50 rpm at each calibration load.

#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace servoflow::tools {

struct FitOptions {
  std::vector<std::string> dirs;
  std::string out;
  std::string command_topic;  // empty: the sweep node's `command` output, from run.yaml
  std::string angle_topic;    // empty: the estimator node's `estimate` output, from run.yaml
  double transient = 0.2;     // s
  double steady_window = 0.5; // s
  double max_rpm = 50.0;
  double min_rpm = 0.5;
  int min_points = 0;         // per load and equation; 0: degree + 1 (4 steady state, 3 transient)
  std::string compare;        // a robot file with pwm_tables to compare against
  std::string steps_csv;      // write every measured step here (the speed-PWM profiles of Figs. 10-11)
};

CLI::App* add_fit_command(CLI::App& app, FitOptions& options);
int run_fit(const FitOptions& options);

}  // namespace servoflow::tools
