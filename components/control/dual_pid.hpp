#pragma once

#include <control/pid.hpp>

namespace servoflow::control {

// The units the paper's Table 4 gains are read in (the paper gives none; docs/papers.md:
// fraction per rad is the reading that behaves like the paper).
enum class PwmGainUnit { kFraction, kPercent };  // output side of every gain
enum class AngleGainUnit { kRad, kDeg };          // input side of the speed-loop gains

struct DualPidConfig {
  // Eq. (18): P and I on the drum-angle error, D on the drum-speed error, in
  // pwm_unit per angle_unit (kp, kd: per angle_unit and per angle_unit/s; ki: per angle_unit*s).
  double kp = 0.035, ki = 0.02, kd = 0.004;  // Table 4, "final employed gain"
  PwmGainUnit pwm_unit = PwmGainUnit::kFraction;
  AngleGainUnit angle_unit = AngleGainUnit::kRad;
  // Eq. (19)'s second PID, on the drum torque r T_d - r T (N m), in pwm_unit per N m (per N m s for
  // ki, per N m/s for kd). Not published; 0 = off.
  double torque_kp = 0.0, torque_ki = 0.0, torque_kd = 0.0;
  double torque_derivative_filter_hz = 0.0;  // low-pass on the torque D term (load cells are noisy)
  double torque_limit = 0.1;  // |torque-loop contribution| <= this, fraction; also bounds its integral
  double drum_radius = 0.015;  // m: tension -> drum torque
  double output_min = -1.0, output_max = 1.0;  // signed duty (fraction), + winds
  AntiWindup anti_windup = AntiWindup::kClamp;
};

struct DualPidInput {
  double angle_ref = 0.0, angle = 0.0;  // beta_d, beta (rad)
  double speed_ref = 0.0, speed = 0.0;  // beta_dot_d, beta_dot (rad/s)
  double tension_ref = 0.0, tension = 0.0;  // T_d (inverse dynamics), T (load cell), N
  double feedforward = 0.0;  // PWM_f, signed fraction (Eq. 12 through the PWM map)
};

struct DualPidOutput {
  double output = 0.0;       // signed duty (fraction), limited; 0 on a fault
  double speed_term = 0.0;   // P + I + D of Eq. (18), fraction
  double torque_term = 0.0;  // the torque PID of Eq. (19), fraction (after torque_limit)
  bool saturated = false;
  bool fault = false;        // non-finite input or dt <= 0: output 0, integrators kept
};

// The ICaSbot motor controller of Eq. (19), one drum:
//   PWM = PWM_f + kd (beta_dot_d - beta_dot) + kp (beta_d - beta) + ki Int(beta_d - beta)
//               + kd2 d/dt(tau_d - tau) + kp2 (tau_d - tau) + ki2 Int(tau_d - tau),  tau = r T.
// With the torque gains 0 it is Eq. (18); with PWM_f = 0 as well, the "traditional" encoder PID.
// Built from two control::Pid: the torque loop is a bounded trim (output and integral within
// +-torque_limit, its own clamp anti-windup, D by filtered differencing of the error since load
// cells give no rate); the speed loop gets PWM_f plus that trim as its feedforward and owns the
// output limits, so its integrator stops winding up when the total duty saturates. The speed
// loop's D uses the given rates (beta_dot_d, beta_dot), not a difference of angles.
// Gains are converted once to fraction/rad (percent: x 0.01; deg: x 180/pi per angle unit).
// Construction throws std::invalid_argument on bad gains or limits; step() never allocates or throws.
class DualPid {
 public:
  explicit DualPid(const DualPidConfig& config);

  DualPidOutput step(const DualPidInput& in, double dt) noexcept;
  void reset() noexcept;

  const DualPidConfig& config() const noexcept { return config_; }
  // The gains actually used, in fraction per rad (speed loop) and fraction per N m (torque loop).
  double kp_si() const noexcept { return speed_.config().kp; }
  double ki_si() const noexcept { return speed_.config().ki; }
  double kd_si() const noexcept { return speed_.config().kd; }
  double torque_kp_si() const noexcept { return torque_.config().kp; }
  bool torque_loop() const noexcept { return torque_on_; }

 private:
  static PidConfig speed_config(const DualPidConfig& c);
  static PidConfig torque_config(const DualPidConfig& c);

  DualPidConfig config_;
  Pid speed_;
  Pid torque_;
  bool torque_on_ = false;
};

}  // namespace servoflow::control
