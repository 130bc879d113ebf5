#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <trajectory/profile_sample.hpp>

namespace servoflow::trajectory {

struct QuinticProfileConfig {
  double start_position = 0.0;  // q0 [rad]
  double end_position = 1.0;    // q1 [rad]
  double duration = 1.0;        // T [s], > 0
  double start_time = 0.0;      // t0 [s]
};

// Point-to-point move from q0 to q1 in T seconds starting at t0, with zero velocity and zero
// acceleration at both ends: q = q0 + (q1 − q0)·(10 s³ − 15 s⁴ + 6 s⁵), s = (t − t0)/T. Held at q0
// before t0 and at q1 after t0 + T, so position, velocity and acceleration are all continuous
// (only the jerk steps, from 60 Δ/T³ at both ends to 0 outside), unlike CosineProfile.
// Input: time t [s]. Output: ProfileSample [rad, rad/s, rad/s², rad/s³].
// The constructor throws std::invalid_argument on a non-positive or non-finite duration or a
// non-finite position/start; sample() never allocates or throws; a NaN time returns the start.
class QuinticProfile {
 public:
  explicit QuinticProfile(const QuinticProfileConfig& config) : config_(config) {
    if (!std::isfinite(config.duration) || config.duration <= 0.0) {
      throw std::invalid_argument("QuinticProfile: duration must be finite and > 0 (got " +
                                  std::to_string(config.duration) + ")");
    }
    if (!std::isfinite(config.start_position) || !std::isfinite(config.end_position) ||
        !std::isfinite(config.start_time)) {
      throw std::invalid_argument(
          "QuinticProfile: start_position, end_position and start_time must be finite");
    }
  }

  ProfileSample sample(double t) const noexcept {
    const double tau = t - config_.start_time;
    if (!(tau > 0.0)) {  // also catches NaN
      return {config_.start_position, 0.0, 0.0, 0.0};
    }
    if (tau >= config_.duration) {
      return {config_.end_position, 0.0, 0.0, 0.0};
    }
    const double T = config_.duration;
    const double d = config_.end_position - config_.start_position;
    const double s = tau / T;
    const double s2 = s * s;
    const double s3 = s2 * s;
    // Horner-like factorisations keep the end values exact to rounding.
    const double shape = s3 * (10.0 + s * (-15.0 + 6.0 * s));
    const double dshape = 30.0 * s2 * (1.0 - s) * (1.0 - s);
    const double ddshape = 60.0 * s * (1.0 + s * (-3.0 + 2.0 * s));
    const double dddshape = 60.0 * (1.0 + s * (-6.0 + 6.0 * s));
    return {config_.start_position + d * shape, d * dshape / T, d * ddshape / (T * T),
            d * dddshape / (T * T * T)};
  }

  double end_time() const noexcept { return config_.start_time + config_.duration; }
  const QuinticProfileConfig& config() const noexcept { return config_; }

 private:
  QuinticProfileConfig config_;
};

}  // namespace servoflow::trajectory
