#pragma once

#include <cmath>
#include <stdexcept>

namespace servoflow::sources {

struct RampConfig {
  double start_time = 0.0;  // t0 [s]
  double slope = 1.0;       // [unit/s]
  double initial = 0.0;     // value up to t0 [unit]
};

// A ramp: initial for t <= t0, initial + slope·(t − t0) after (continuous at t0). Units are the
// caller's. The constructor throws std::invalid_argument on a non-finite parameter; value() never
// allocates or throws, and a NaN time gives the initial value.
class Ramp {
 public:
  explicit Ramp(const RampConfig& config) : config_(config) {
    if (!std::isfinite(config.start_time) || !std::isfinite(config.slope) ||
        !std::isfinite(config.initial)) {
      throw std::invalid_argument("Ramp: start_time, slope and initial must be finite");
    }
  }

  double value(double t) const noexcept {
    const double tau = t - config_.start_time;
    return tau > 0.0 ? config_.initial + config_.slope * tau : config_.initial;
  }
  const RampConfig& config() const noexcept { return config_; }

 private:
  RampConfig config_;
};

}  // namespace servoflow::sources
