#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <trajectory/profile_sample.hpp>

namespace servoflow::trajectory {

struct CosineProfileConfig {
  double amplitude = 0.5;   // a: half the travel [rad]; the profile ends at offset + 2a
  double duration = 1.0;    // T [s], > 0
  double start_time = 0.0;  // t0 [s]
  double offset = 0.0;      // start position [rad]
};

// The two-link paper's reference θ(t) = offset + a − a·cos(π (t − t0) / T) for t0 ≤ t ≤ t0 + T,
// held at offset before t0 and at offset + 2a after t0 + T (velocity and acceleration 0 there).
// The acceleration therefore steps by ±a·π²/T² at both ends; that is the paper's trajectory as
// printed, so it is kept rather than smoothed (use QuinticProfile for a smooth start). The jerk
// −a·(π/T)³·sin(π (t − t0)/T) is continuous (0 at both ends).
// Input: time t [s]. Output: ProfileSample [rad, rad/s, rad/s², rad/s³].
// The constructor throws std::invalid_argument on a non-positive or non-finite duration or a
// non-finite amplitude/start/offset; sample() never allocates or throws. A NaN time returns the
// held start sample, so a bad clock never produces a NaN reference.
class CosineProfile {
 public:
  explicit CosineProfile(const CosineProfileConfig& config) : config_(config) {
    if (!std::isfinite(config.duration) || config.duration <= 0.0) {
      throw std::invalid_argument("CosineProfile: duration must be finite and > 0 (got " +
                                  std::to_string(config.duration) + ")");
    }
    if (!std::isfinite(config.amplitude) || !std::isfinite(config.start_time) ||
        !std::isfinite(config.offset)) {
      throw std::invalid_argument("CosineProfile: amplitude, start_time and offset must be finite");
    }
  }

  ProfileSample sample(double t) const noexcept {
    const double a = config_.amplitude;
    const double tau = t - config_.start_time;
    if (!(tau >= 0.0)) {  // also catches NaN
      return {config_.offset, 0.0, 0.0, 0.0};
    }
    if (tau > config_.duration) {
      return {config_.offset + 2.0 * a, 0.0, 0.0, 0.0};
    }
    const double w = kPi / config_.duration;
    const double c = std::cos(w * tau);
    const double s = std::sin(w * tau);
    return {config_.offset + a - a * c, a * w * s, a * w * w * c, -a * w * w * w * s};
  }

  double final_position() const noexcept { return config_.offset + 2.0 * config_.amplitude; }
  double end_time() const noexcept { return config_.start_time + config_.duration; }
  const CosineProfileConfig& config() const noexcept { return config_; }

 private:
  static constexpr double kPi = 3.14159265358979323846;
  CosineProfileConfig config_;
};

}  // namespace servoflow::trajectory
