#pragma once

#include <pwm_map/pwm_tables.hpp>
#include <pwm_map/table_fit.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace servoflow::pwm_map {

// A maximal run of equal, non-zero samples of a recorded PWM command: one step of a sweep.
struct CommandStep {
  std::size_t begin = 0;      // first sample of the step
  std::size_t end = 0;        // one past its last sample
  std::int64_t start_ns = 0;  // time of sample `begin`
  std::int64_t end_ns = 0;    // time of sample `end` (the first sample after the step), -1 if truncated
  double duty = 0.0;          // the command value (signed: + winds)
  bool truncated = false;     // the recording ends inside the step
  bool from_rest = false;     // the sample before it is 0 (false for a step at the first sample or a
                              // level changing without a zero in between)
};

// Splits a recorded command (one channel, samples at increasing times) into its steps. A step
// starts where the value changes to a non-zero value and ends at the next change; the duty holds
// from start_ns until end_ns (a zero-order hold). Throws std::invalid_argument on mismatched
// sizes, times that do not increase, or a non-finite value (with the sample index).
std::vector<CommandStep> segment_command_steps(const std::vector<std::int64_t>& t_ns, const std::vector<double>& command);

struct StepMeasureOptions {
  double transient_duration = 0.2;  // s: Table 2's window, the first 0.2 s after the start (Section 4.1)
  double steady_window = 0.5;       // s: Table 3's window, the last part of the step
  double rest_window = 0.1;         // s before the start in which the drum must not have moved
  double angle_resolution = 2.0 * 3.14159265358979323846 / 2400.0;  // rad, one encoder count
};

// What one step shows on the drum angle.
struct StepSpeeds {
  double start = 0.0, end = 0.0;  // s
  double duty = 0.0;              // signed fraction
  int direction = 0;              // sign of the duty: +1 up (winding), -1 down
  double transient_speed = 0.0;   // rad/s: (beta(start + T) - beta(start)) / T, T = transient_duration
  double steady_speed = 0.0;      // rad/s: (beta(end) - beta(end - W)) / W, W = steady_window
  double settle_change = 0.0;     // rad/s: mean speed over the window's second half minus its first half
  double rest_motion = 0.0;       // rad: |beta(start) - beta(start - rest_window)|
  bool at_rest_before = true;     // rest_motion <= one count (angle_resolution)
};

// The mean speeds of one step from the drum angle (rad, e.g. an encoder estimator's position),
// sampled at t_ns. Means are angle differences over the windows, so they are exact for any speed
// profile up to the angle's quantisation (one count over T: 0.125 rpm at 2400 counts and 0.2 s)
// and need no velocity filter. The angle between samples is interpolated linearly. Throws
// std::invalid_argument when the windows do not fit in the step (step shorter than T or W) or the
// recording does not cover them.
StepSpeeds measure_step(const std::vector<std::int64_t>& t_ns, const std::vector<double>& angle, double start, double end,
                        double duty, const StepMeasureOptions& options = {});

// One measured step of one motor at one load.
struct CalibrationPoint {
  int channel = 0;
  double torque = 0.0;  // N m, r m g of the hanging load
  StepSpeeds speeds;
  std::string source;   // where it came from (run folder), for messages
};

struct SweepSelection {
  double max_speed_rpm = kTableMaxSpeedRpm;  // points faster than this are outside the fit (Section 4.2: < 50 rpm)
  double min_speed_rpm = 0.5;                // slower points are "did not start" (below breakaway)
};

struct SelectedSweeps {
  std::vector<LoadSweep> sweeps;  // one per torque, sorted by torque; speeds > 0 (magnitudes), PWM in %
  std::size_t skipped_still = 0;  // steps that did not move (below the start-up threshold)
  std::size_t skipped_fast = 0;   // steps beyond max_speed_rpm
};

// The points of one channel, direction and regime, as fit_pwm_equation takes them: speed magnitude
// in rpm against |duty| in %. A step whose drum turned against its command (faster than
// min_speed_rpm) means the recording mixes directions (e.g. the load pulled the drum down under a
// lifting duty): std::invalid_argument naming the step.
SelectedSweeps select_sweeps(const std::vector<CalibrationPoint>& points, int channel, Direction direction,
                             PwmRegime regime, const SweepSelection& selection = {});

}  // namespace servoflow::pwm_map
