#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

// Header-only.

namespace servoflow::control {

// PWM levels from `from` to `to` (inclusive, to 1e-9) in steps of `increment`, all duty magnitudes
// (fraction of full PWM, 0 < level <= 1). Throws std::invalid_argument naming `what` on an empty or
// inverted range, a non-positive increment, or levels outside (0, 1].
inline std::vector<double> pwm_levels(double from, double to, double increment, const std::string& what) {
  if (!std::isfinite(from) || !std::isfinite(to) || !std::isfinite(increment))
    throw std::invalid_argument(what + ": from, to and increment must be finite");
  if (!(increment > 0.0)) throw std::invalid_argument(what + ".increment must be > 0, got " + std::to_string(increment));
  if (!(from > 0.0) || !(to <= 1.0) || !(from <= to))
    throw std::invalid_argument(what + ": expected 0 < from <= to <= 1 (duty fraction), got from " + std::to_string(from) +
                                ", to " + std::to_string(to));
  const double count = std::floor((to - from) / increment + 1e-9);
  if (count > 10000.0) throw std::invalid_argument(what + ": more than 10000 levels; raise the increment");
  std::vector<double> out;
  for (int k = 0; k <= static_cast<int>(count); ++k) out.push_back(from + k * increment);
  return out;
}

enum class SweepOrder {
  kInterleaved,  // level 1 up, level 1 down, level 2 up, ...: a hanging load wanders less than with all up first
  kUpThenDown,   // every upward level, then every downward one (the paper's "gradually increased")
};

struct PwmSweepConfig {
  std::vector<double> up_levels;    // duty magnitudes of the winding (lifting) steps, in order
  std::vector<double> down_levels;  // duty magnitudes of the paying-out (lowering) steps
  SweepOrder order = SweepOrder::kInterleaved;
  double step_duration = 2.5;  // s a level is held
  double rest_duration = 0.5;  // s of zero duty after every step, so the next one starts from rest
  double start_delay = 0.5;    // s of zero duty before the first step
};

// One step of the schedule: duty (signed fraction: + winds, - pays out) held on [start, end).
struct SweepStep {
  double start = 0.0;  // s
  double end = 0.0;    // s
  double duty = 0.0;   // signed fraction
  int direction = 0;   // +1 up (winding), -1 down
};

// The calibration schedule of Section 4.1: each motor is stepped through a list of PWM levels in
// both directions, every step started from rest (zero duty between steps lets the self-locking
// gearbox stop and hold the load), so the first 0.2 s of a step is the start-up transient of
// Table 2 and its end the steady state of Table 3. The same signed duty goes to every channel.
// duty_at() is O(1), never allocates or throws; the constructor throws std::invalid_argument on
// an empty schedule, a level outside (0, 1], or a non-positive step/negative rest or delay.
class PwmSweep {
 public:
  explicit PwmSweep(PwmSweepConfig config) : c_(std::move(config)) {
    if (c_.up_levels.empty() && c_.down_levels.empty())
      throw std::invalid_argument("PwmSweep: no levels in either direction");
    for (const auto* levels : {&c_.up_levels, &c_.down_levels})
      for (double l : *levels)
        if (!(l > 0.0 && l <= 1.0))
          throw std::invalid_argument("PwmSweep: level " + std::to_string(l) + " outside (0, 1] (duty fraction)");
    if (!(c_.step_duration > 0.0) || !std::isfinite(c_.step_duration))
      throw std::invalid_argument("PwmSweep: step_duration must be > 0 (s)");
    if (!(c_.rest_duration >= 0.0) || !std::isfinite(c_.rest_duration))
      throw std::invalid_argument("PwmSweep: rest_duration must be >= 0 (s)");
    if (!(c_.start_delay >= 0.0) || !std::isfinite(c_.start_delay))
      throw std::invalid_argument("PwmSweep: start_delay must be >= 0 (s)");
    const std::size_t nu = c_.up_levels.size(), nd = c_.down_levels.size();
    if (c_.order == SweepOrder::kInterleaved) {
      for (std::size_t k = 0; k < std::max(nu, nd); ++k) {
        if (k < nu) duties_.push_back(c_.up_levels[k]);
        if (k < nd) duties_.push_back(-c_.down_levels[k]);
      }
    } else {
      for (double l : c_.up_levels) duties_.push_back(l);
      for (double l : c_.down_levels) duties_.push_back(-l);
    }
  }

  const PwmSweepConfig& config() const noexcept { return c_; }
  std::size_t step_count() const noexcept { return duties_.size(); }
  double slot() const noexcept { return c_.step_duration + c_.rest_duration; }
  // End of the last rest: the run needs at least this long.
  double duration() const noexcept { return c_.start_delay + static_cast<double>(duties_.size()) * slot(); }

  SweepStep step(std::size_t k) const noexcept {
    SweepStep s;
    if (k >= duties_.size()) return s;
    s.start = c_.start_delay + static_cast<double>(k) * slot();
    s.end = s.start + c_.step_duration;
    s.duty = duties_[k];
    s.direction = s.duty > 0.0 ? 1 : -1;
    return s;
  }

  // Index of the step whose [start, end) holds t, or -1 in a rest. `tolerance` (s, e.g. half a
  // tick) absorbs the rounding of clock times so a step of k ticks holds exactly k ticks.
  long step_index_at(double t, double tolerance = 0.0) const noexcept {
    if (!std::isfinite(t)) return -1;
    const double u = t - c_.start_delay + tolerance;
    if (u < 0.0) return -1;
    const double k = std::floor(u / slot());
    if (k >= static_cast<double>(duties_.size())) return -1;
    const double within = u - k * slot();
    return within < c_.step_duration ? static_cast<long>(k) : -1;
  }

  // Signed duty at time t (0 in rests, before the first and after the last step).
  double duty_at(double t, double tolerance = 0.0) const noexcept {
    const long k = step_index_at(t, tolerance);
    return k < 0 ? 0.0 : duties_[static_cast<std::size_t>(k)];
  }

 private:
  PwmSweepConfig c_;
  std::vector<double> duties_;
};

}  // namespace servoflow::control
