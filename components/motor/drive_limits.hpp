#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace servoflow::motor {

struct DriveLimitsConfig {
  // Command range, in the driver's unit (V or PWM duty fraction). No defaults on purpose: a
  // driver without a stated range is a configuration error. min <= 0 <= max, so that the safe
  // output 0 is always reachable.
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  // Commands with |command| < dead_band give 0 (a stage that cannot produce small outputs).
  double dead_band = 0.0;
  // Largest change of the applied value per second (unit/s); 0 = no slew limit.
  double slew_rate = 0.0;
};

struct DriveOutput {
  double applied = 0.0;       // what the driver puts out [V or duty]
  bool clamped = false;       // the command was outside [min, max]
  bool slew_limited = false;  // the slew limit held the change back
  bool dead_band = false;     // the command fell inside the dead band
  bool fault = false;         // non-finite command (or bad dt with a slew limit): applied = 0
};

// The sim driver's maths: dead band, then range clamp, then slew limit, applied to a scalar
// command. A NaN/Inf command is never passed on: the output drops straight to the safe value 0
// (ignoring the slew limit, since stopping is the point) and the fault flag is set.
// apply(command, dt): command in the driver unit, dt [s] since the previous apply (used only by
// the slew limit). Construction throws std::invalid_argument on a bad range, dead band or slew
// rate; apply() never allocates or throws. Holds one value of state (the last applied output).
class DriveLimits {
 public:
  explicit DriveLimits(const DriveLimitsConfig& config) : config_(config) {
    if (!std::isfinite(config.min) || !std::isfinite(config.max) || !(config.min < config.max)) {
      throw std::invalid_argument("DriveLimits: min and max must be set, finite and min < max (got " +
                                  std::to_string(config.min) + ", " + std::to_string(config.max) +
                                  ")");
    }
    if (config.min > 0.0 || config.max < 0.0) {
      throw std::invalid_argument("DriveLimits: the range [min, max] must contain the safe output 0");
    }
    if (!std::isfinite(config.dead_band) || config.dead_band < 0.0) {
      throw std::invalid_argument("DriveLimits: dead_band must be finite and >= 0");
    }
    if (!std::isfinite(config.slew_rate) || config.slew_rate < 0.0) {
      throw std::invalid_argument("DriveLimits: slew_rate must be finite and >= 0 (0 = none)");
    }
  }

  DriveOutput apply(double command, double dt) noexcept {
    DriveOutput out;
    const bool slew = config_.slew_rate > 0.0;
    if (!std::isfinite(command) || (slew && !(std::isfinite(dt) && dt > 0.0))) {
      out.fault = true;
      last_applied_ = 0.0;
      return out;
    }
    double u = command;
    if (std::abs(u) < config_.dead_band) {
      u = 0.0;
      out.dead_band = true;
    }
    const double clamped = std::clamp(u, config_.min, config_.max);
    out.clamped = clamped != u;
    u = clamped;
    if (slew) {
      const double step = config_.slew_rate * dt;
      const double limited = std::clamp(u, last_applied_ - step, last_applied_ + step);
      out.slew_limited = limited != u;
      u = limited;
    }
    out.applied = u;
    last_applied_ = u;
    return out;
  }

  // Sets the value the slew limit starts from (e.g. 0 on activate).
  void reset(double applied = 0.0) noexcept {
    last_applied_ = std::isfinite(applied) ? std::clamp(applied, config_.min, config_.max) : 0.0;
  }
  double last_applied() const noexcept { return last_applied_; }
  const DriveLimitsConfig& config() const noexcept { return config_; }

 private:
  DriveLimitsConfig config_;
  double last_applied_ = 0.0;
};

}  // namespace servoflow::motor
