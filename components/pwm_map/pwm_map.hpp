#pragma once

#include <pwm_map/pwm_tables.hpp>

#include <cstddef>
#include <vector>

namespace servoflow::pwm_map {

// Tables for N motors and the range they were fitted over. The defaults are the paper's.
struct PwmMapConfig {
  std::vector<MotorPwmTable> transient;     // Table 2 rows, one per motor
  std::vector<MotorPwmTable> steady_state;  // Table 3 rows, one per motor
  double max_speed_rpm = kTableMaxSpeedRpm;  // |n| above this is clamped and flagged
  double min_torque = kTableTorqueLow;       // N m; outside [min, max] is flagged (not clamped)
  double max_torque = kTableTorqueHigh;
};

// The paper's Tables 2 and 3 for the six ICaSbot motors.
PwmMapConfig icasbot_pwm_map_config();

struct PwmCommand {
  double percent = 0.0;          // duty in % [0, 100], what Eq. (12) gives after clamping
  double fraction = 0.0;         // the same duty as a fraction [0, 1]
  double signed_fraction = 0.0;  // +fraction winding (kUp), -fraction paying out (kDown)
  Direction direction = Direction::kUp;
  double speed_rpm = 0.0;        // |n| actually used in the polynomial (after clamping)
  double unclamped_percent = 0.0;
  bool speed_clamped = false;       // |n| > max_speed_rpm: n was clamped to max_speed_rpm
  bool pwm_clamped = false;         // the polynomial left [0, 100] %
  bool torque_outside_fit = false;  // tau outside the calibration loads (extrapolated, not clamped)
  bool valid = true;                // false for a bad motor index or non-finite input (duty 0)

  bool clamped() const { return speed_clamped || pwm_clamped; }
};

// Feedforward PWM of the drum motors from the fitted tables, Eq. (12):
//   PWM[%] = d n^3 + e n^2 + f n + a tau + b.
// Inputs are SI: desired drum speed beta_dot (rad/s, > 0 winds the cable in) and load torque tau
// (N m, normally r T, positive for a taut cable). The direction comes from the sign of beta_dot:
// beta_dot >= 0 selects the "upward" equation (zero speed is a hold against the load, which needs
// the winding polarity), beta_dot < 0 the "downward" one. Both directions use |n| in rpm: the
// paper's speed-PWM curves (Figs. 10-11) are plotted against the speed magnitude, the downward
// equations have the same shape and positive f as the upward ones, and evaluating them at n < 0
// would make the PWM fall with speed, which no motor does; the direction itself is carried by the
// driver's polarity (signed_fraction). Outside the fitted range (|n| > 50 rpm, PWM outside
// [0, 100] %) the result is clamped and flagged. evaluate() does not allocate and does not throw;
// the constructor copies the tables and throws std::invalid_argument on inconsistent ones.
class PwmMap {
 public:
  explicit PwmMap(PwmMapConfig config = icasbot_pwm_map_config());

  std::size_t motor_count() const { return config_.steady_state.size(); }
  const PwmMapConfig& config() const { return config_; }
  const PwmPolynomial& equation(std::size_t motor, Direction dir, PwmRegime regime) const;

  PwmCommand evaluate(std::size_t motor, double beta_dot, double torque, PwmRegime regime) const;

 private:
  PwmMapConfig config_;
};

}  // namespace servoflow::pwm_map
