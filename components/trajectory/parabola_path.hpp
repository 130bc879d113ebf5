#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <trajectory/task_sample.hpp>

namespace servoflow::trajectory {

// Eq. (20) of the ICaSbot paper, with its numbers as defaults:
//   X = (5/5.69 t) 0.01,  Y = 0,  Z = ((5/5.69 t)^2 + 85) 0.01,  0 <= t <= 5.69.
// Written with u(t) = x_travel_cm (t - t0) / duration (cm):  x = scale u,  z = scale (u^2 + z_offset_cm).
// The paper mixes units (u^2 in "cm"); scale = 0.01 m per cm reproduces its 0.85 m -> 1.10 m descent.
// z_up = false (the default z_axis: down, docs/papers.md) publishes z as printed (+0.85 -> +1.10 m,
// below the anchors at Z = 0); z_up = true publishes -z (the platform hangs at negative z).
// Before t0 the start pose is held, after t0 + duration the end pose; rates are 0 there. The
// printed path has a velocity step at both ends (x starts at 5/5.69 cm/s, z stops at 8.8 cm/s):
// kept as printed. y and the angles stay 0.
struct ParabolaPathConfig {
  double duration = 5.69;     // s
  double x_travel_cm = 5.0;   // the "5" of 5/5.69: x travel (and u at the end), cm
  double z_offset_cm = 85.0;  // cm
  double scale = 0.01;        // m per cm
  double start_time = 0.0;    // t0, s
  bool z_up = false;
};

// Input: time t (s). Output: TaskSample (m, rad; m/s; m/s^2). The constructor throws
// std::invalid_argument on a non-positive duration or non-finite numbers; sample() never allocates
// or throws; a NaN time returns the held start.
class ParabolaPath {
 public:
  explicit ParabolaPath(const ParabolaPathConfig& config = {}) : c_(config) {
    if (!std::isfinite(c_.duration) || !(c_.duration > 0.0))
      throw std::invalid_argument("ParabolaPath: duration must be finite and > 0 (got " + std::to_string(c_.duration) + ")");
    if (!std::isfinite(c_.x_travel_cm) || !std::isfinite(c_.z_offset_cm) || !std::isfinite(c_.scale) ||
        !std::isfinite(c_.start_time))
      throw std::invalid_argument("ParabolaPath: x_travel_cm, z_offset_cm, scale and start_time must be finite");
    if (!(c_.scale > 0.0)) throw std::invalid_argument("ParabolaPath: scale must be > 0 (m per cm)");
  }

  TaskSample sample(double t) const noexcept {
    double tau = t - c_.start_time;
    const bool moving = tau > 0.0 && tau < c_.duration;
    if (!(tau > 0.0)) tau = 0.0;  // also NaN
    if (tau > c_.duration) tau = c_.duration;
    const double k = c_.x_travel_cm / c_.duration;  // cm/s
    const double u = k * tau;
    const double sz = c_.z_up ? -1.0 : 1.0;
    TaskSample s;
    s.pose[0] = c_.scale * u;
    s.pose[2] = sz * c_.scale * (u * u + c_.z_offset_cm);
    if (moving) {
      s.twist[0] = c_.scale * k;
      s.twist[2] = sz * c_.scale * 2.0 * k * u;
      s.acceleration[2] = sz * c_.scale * 2.0 * k * k;
    }
    return s;
  }

  double end_time() const noexcept { return c_.start_time + c_.duration; }
  const ParabolaPathConfig& config() const noexcept { return c_; }

 private:
  ParabolaPathConfig c_;
};

}  // namespace servoflow::trajectory
