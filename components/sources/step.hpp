#pragma once

#include <cmath>
#include <stdexcept>

namespace servoflow::sources {

struct StepConfig {
  double start_time = 0.0;   // t0 [s]
  double initial = 0.0;      // value before t0 [the signal's unit]
  double final_value = 1.0;  // value from t0 on
};

// A step: initial for t < t0, final_value for t >= t0 (the step belongs to its own instant, so a
// block ticking at t0 already sees the new value). Units are the caller's. The constructor throws
// std::invalid_argument on a non-finite parameter; value() never allocates or throws, and a NaN
// time gives the initial value.
class Step {
 public:
  explicit Step(const StepConfig& config) : config_(config) {
    if (!std::isfinite(config.start_time) || !std::isfinite(config.initial) ||
        !std::isfinite(config.final_value)) {
      throw std::invalid_argument("Step: start_time, initial and final_value must be finite");
    }
  }

  double value(double t) const noexcept {
    return t >= config_.start_time ? config_.final_value : config_.initial;
  }
  const StepConfig& config() const noexcept { return config_; }

 private:
  StepConfig config_;
};

}  // namespace servoflow::sources
