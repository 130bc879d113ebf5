#include <pwm_map/calibration_steps.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace servoflow::pwm_map {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Linear interpolation of the angle at time t (s); throws outside the recorded span.
double angle_at(const std::vector<std::int64_t>& t_ns, const std::vector<double>& angle, double t, const char* what) {
  const double first = t_ns.front() * 1e-9, last = t_ns.back() * 1e-9;
  const double tol = 1e-9;
  if (t < first - tol || t > last + tol)
    throw std::invalid_argument(std::string("measure_step: the ") + what + " at t = " + num(t) +
                                " s is outside the recorded angle (" + num(first) + " to " + num(last) + " s)");
  const auto tq = static_cast<std::int64_t>(std::llround(t * 1e9));
  auto it = std::lower_bound(t_ns.begin(), t_ns.end(), tq);
  if (it == t_ns.end()) return angle.back();
  const std::size_t k = static_cast<std::size_t>(it - t_ns.begin());
  if (*it == tq || k == 0) return angle[k];
  const double t0 = t_ns[k - 1] * 1e-9, t1 = t_ns[k] * 1e-9;
  const double w = (t - t0) / (t1 - t0);
  return angle[k - 1] + w * (angle[k] - angle[k - 1]);
}

}  // namespace

std::vector<CommandStep> segment_command_steps(const std::vector<std::int64_t>& t_ns, const std::vector<double>& command) {
  if (t_ns.size() != command.size())
    throw std::invalid_argument("segment_command_steps: " + std::to_string(t_ns.size()) + " times but " +
                                std::to_string(command.size()) + " values");
  for (std::size_t i = 0; i < command.size(); ++i) {
    if (!std::isfinite(command[i]))
      throw std::invalid_argument("segment_command_steps: non-finite command at sample " + std::to_string(i));
    if (i > 0 && !(t_ns[i] > t_ns[i - 1]))
      throw std::invalid_argument("segment_command_steps: times do not increase at sample " + std::to_string(i));
  }
  std::vector<CommandStep> out;
  std::size_t i = 0;
  const std::size_t n = command.size();
  while (i < n) {
    if (command[i] == 0.0) {
      ++i;
      continue;
    }
    CommandStep s;
    s.begin = i;
    s.duty = command[i];
    s.start_ns = t_ns[i];
    s.from_rest = i > 0 && command[i - 1] == 0.0;
    std::size_t j = i + 1;
    while (j < n && command[j] == s.duty) ++j;
    s.end = j;
    s.truncated = j == n;
    s.end_ns = s.truncated ? -1 : t_ns[j];
    out.push_back(s);
    i = j;
  }
  return out;
}

StepSpeeds measure_step(const std::vector<std::int64_t>& t_ns, const std::vector<double>& angle, double start, double end,
                        double duty, const StepMeasureOptions& o) {
  if (t_ns.size() != angle.size() || t_ns.size() < 2)
    throw std::invalid_argument("measure_step: need at least two angle samples with one time each");
  if (!(o.transient_duration > 0.0) || !(o.steady_window > 0.0) || !(o.rest_window >= 0.0))
    throw std::invalid_argument("measure_step: transient_duration and steady_window must be > 0, rest_window >= 0 (s)");
  const double length = end - start;
  if (!(length + 1e-9 >= o.transient_duration) || !(length + 1e-9 >= o.steady_window))
    throw std::invalid_argument("measure_step: the step at t = " + num(start) + " s lasts " + num(length) +
                                " s, shorter than the transient window (" + num(o.transient_duration) +
                                " s) or the steady-state window (" + num(o.steady_window) + " s)");
  StepSpeeds s;
  s.start = start;
  s.end = end;
  s.duty = duty;
  s.direction = duty > 0.0 ? 1 : (duty < 0.0 ? -1 : 0);
  const double b0 = angle_at(t_ns, angle, start, "step start");
  const double bt = angle_at(t_ns, angle, start + o.transient_duration, "end of the transient window");
  s.transient_speed = (bt - b0) / o.transient_duration;
  const double w0 = end - o.steady_window;
  const double a0 = angle_at(t_ns, angle, w0, "start of the steady-state window");
  const double am = angle_at(t_ns, angle, w0 + 0.5 * o.steady_window, "middle of the steady-state window");
  const double a1 = angle_at(t_ns, angle, end, "step end");
  s.steady_speed = (a1 - a0) / o.steady_window;
  s.settle_change = ((a1 - am) - (am - a0)) / (0.5 * o.steady_window);
  const double before = std::max(start - o.rest_window, t_ns.front() * 1e-9);
  s.rest_motion = std::abs(b0 - angle_at(t_ns, angle, before, "rest window"));
  s.at_rest_before = s.rest_motion <= o.angle_resolution * (1.0 + 1e-9);
  return s;
}

SelectedSweeps select_sweeps(const std::vector<CalibrationPoint>& points, int channel, Direction direction,
                             PwmRegime regime, const SweepSelection& sel) {
  const int want = direction == Direction::kUp ? 1 : -1;
  std::map<double, LoadSweep> by_torque;
  SelectedSweeps out;
  for (const auto& p : points) {
    if (p.channel != channel || p.speeds.direction != want) continue;
    const double w = regime == PwmRegime::kTransient ? p.speeds.transient_speed : p.speeds.steady_speed;
    const double rpm = w * kRadPerSecToRpm;
    if (rpm * want < -sel.min_speed_rpm)
      throw std::invalid_argument(
          (p.source.empty() ? std::string() : p.source + ": ") + "sweep mixes directions: motor " +
          std::to_string(channel + 1) + ", the " + to_string(direction) + " step at t = " + num(p.speeds.start) +
          " s (duty " + num(p.speeds.duty) + ") turned the drum the other way (" + num(rpm) + " rpm " +
          (regime == PwmRegime::kTransient ? "transient" : "steady") +
          "); a load heavier than the motor holds at that PWM, or the encoder counts against the motor's polarity");
    const double n = std::abs(rpm);
    if (n < sel.min_speed_rpm) {
      ++out.skipped_still;
      continue;
    }
    if (n > sel.max_speed_rpm) {
      ++out.skipped_fast;
      continue;
    }
    LoadSweep& s = by_torque[p.torque];
    s.torque = p.torque;
    s.samples.push_back({n, 100.0 * std::abs(p.speeds.duty)});
  }
  for (auto& kv : by_torque) out.sweeps.push_back(std::move(kv.second));
  return out;
}

}  // namespace servoflow::pwm_map
