#pragma once

#include <pwm_map/pwm_tables.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

// Header-only (uses only pwm_tables.hpp).

namespace servoflow::pwm_map {

struct PwmRegimeConfig {
  double transient_duration = 0.2;  // s: Table 2 applies this long after a start (Section 4.1)
  double rest_speed = 1e-3;         // rad/s: |desired drum speed| at or below this is "at rest"
};

// Which of the paper's tables a drum's feedforward should use (Section 4.1: Table 2 "for the first
// 0.2 seconds when the motor starts its motion from static condition", Table 3 afterwards).
//
// A start is detected on the DESIRED drum speed (what the feedforward is computed from, and
// available identically in simulation and on hardware): it leaves the rest band |beta_dot_d| <=
// rest_speed, or changes sign without passing through it (between two control steps), which on
// the geared, self-locking motor also means a stop and a restart. From a start at time t_s the
// regime is kTransient while t - t_s < transient_duration (to 1 ns), then kSteadyState.
// At rest the regime is kSteadyState: the hold duty a tau + b of Table 3 is below the Table 2
// breakaway intercept, so a drum that should stay still is not pushed off its gearbox lock.
// update() never allocates or throws; the constructor throws std::invalid_argument on a negative
// duration or rest speed.
class PwmRegimeTracker {
 public:
  explicit PwmRegimeTracker(const PwmRegimeConfig& config = {}) : c_(config) {
    if (!(c_.transient_duration >= 0.0) || !std::isfinite(c_.transient_duration))
      throw std::invalid_argument("PwmRegimeTracker: transient_duration must be finite and >= 0 (s), got " +
                                  std::to_string(c_.transient_duration));
    if (!(c_.rest_speed >= 0.0) || !std::isfinite(c_.rest_speed))
      throw std::invalid_argument("PwmRegimeTracker: rest_speed must be finite and >= 0 (rad/s), got " +
                                  std::to_string(c_.rest_speed));
  }

  void reset() noexcept {
    direction_ = 0;
    start_time_ = 0.0;
  }

  // t: time of this control step (s); desired_speed: beta_dot_d (rad/s). A NaN speed counts as rest.
  PwmRegime update(double t, double desired_speed) noexcept {
    const int dir = desired_speed > c_.rest_speed ? 1 : (desired_speed < -c_.rest_speed ? -1 : 0);
    if (dir == 0) {
      direction_ = 0;
      return PwmRegime::kSteadyState;
    }
    if (dir != direction_) {
      direction_ = dir;
      start_time_ = t;
    }
    // The tolerance absorbs the rounding of clock times (0.21 - 0.01 < 0.2 in doubles).
    return t - start_time_ < c_.transient_duration - kTimeTolerance ? PwmRegime::kTransient : PwmRegime::kSteadyState;
  }

  // +1 / -1 while moving (since the last start), 0 at rest.
  int direction() const noexcept { return direction_; }
  double start_time() const noexcept { return start_time_; }
  static constexpr double kTimeTolerance = 1e-9;  // s
  const PwmRegimeConfig& config() const noexcept { return c_; }

 private:
  PwmRegimeConfig c_;
  int direction_ = 0;
  double start_time_ = 0.0;
};

// Tables from rows of coefficients [d, e, f, a, b] (Eq. 12), one row per motor, as a robot file
// lists them: `up` and `down` must have the same number of rows and 5 numbers per row (a 4-number
// row [e, f, a, b] is Table 2's quadratic form, d = 0). `what` names the table in the error message.
// Allocates; throws std::invalid_argument with the row and what was expected.
inline std::vector<MotorPwmTable> pwm_tables_from_rows(const std::vector<std::vector<double>>& up,
                                                       const std::vector<std::vector<double>>& down,
                                                       const std::string& what) {
  if (up.empty()) throw std::invalid_argument(what + ".up: no rows (one [d, e, f, a, b] per motor expected)");
  if (up.size() != down.size())
    throw std::invalid_argument(what + ": up has " + std::to_string(up.size()) + " motors, down " +
                                std::to_string(down.size()));
  auto poly = [&](const std::vector<double>& r, const std::string& where) {
    PwmPolynomial p;
    if (r.size() == 5) p = {r[0], r[1], r[2], r[3], r[4]};
    else if (r.size() == 4) p = {0.0, r[0], r[1], r[2], r[3]};
    else
      throw std::invalid_argument(where + ": expected [d, e, f, a, b] (or [e, f, a, b]), got " +
                                  std::to_string(r.size()) + " numbers");
    for (double x : r)
      if (!std::isfinite(x)) throw std::invalid_argument(where + ": non-finite coefficient");
    return p;
  };
  std::vector<MotorPwmTable> out(up.size());
  for (std::size_t i = 0; i < up.size(); ++i) {
    out[i].up = poly(up[i], what + ".up[" + std::to_string(i) + "]");
    out[i].down = poly(down[i], what + ".down[" + std::to_string(i) + "]");
  }
  return out;
}

}  // namespace servoflow::pwm_map
