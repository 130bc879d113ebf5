#include <control/dual_pid.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::control {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

double output_scale(PwmGainUnit u) { return u == PwmGainUnit::kPercent ? 0.01 : 1.0; }
// A gain per degree acts on an error in rad as gain x (180/pi) per rad.
double angle_scale(AngleGainUnit u) { return u == AngleGainUnit::kDeg ? kRadToDeg : 1.0; }

}  // namespace

PidConfig DualPid::speed_config(const DualPidConfig& c) {
  if (!(c.output_min < c.output_max) || !std::isfinite(c.output_min) || !std::isfinite(c.output_max))
    throw std::invalid_argument("DualPid: need finite output_min < output_max (got " + std::to_string(c.output_min) +
                                ", " + std::to_string(c.output_max) + ")");
  const double s = output_scale(c.pwm_unit) * angle_scale(c.angle_unit);
  PidConfig p;
  p.kp = c.kp * s;
  p.ki = c.ki * s;
  p.kd = c.kd * s;
  p.output_min = c.output_min;
  p.output_max = c.output_max;
  p.derivative_on = DerivativeOn::kError;
  p.anti_windup = c.anti_windup;
  return p;
}

PidConfig DualPid::torque_config(const DualPidConfig& c) {
  if (!(c.torque_limit > 0.0) || !std::isfinite(c.torque_limit))
    throw std::invalid_argument("DualPid: torque_limit must be finite and > 0 (fraction), got " +
                                std::to_string(c.torque_limit));
  if (!(c.drum_radius > 0.0) || !std::isfinite(c.drum_radius))
    throw std::invalid_argument("DualPid: drum_radius must be > 0 (m)");
  const double s = output_scale(c.pwm_unit);
  PidConfig p;
  p.kp = c.torque_kp * s;
  p.ki = c.torque_ki * s;
  p.kd = c.torque_kd * s;
  p.output_min = -c.torque_limit;
  p.output_max = c.torque_limit;
  p.integral_min = -c.torque_limit;
  p.integral_max = c.torque_limit;
  p.derivative_on = DerivativeOn::kError;
  p.derivative_filter_hz = c.torque_derivative_filter_hz;
  p.anti_windup = AntiWindup::kClamp;
  return p;
}

DualPid::DualPid(const DualPidConfig& config)
    : config_(config), speed_(speed_config(config)), torque_(torque_config(config)) {
  torque_on_ = config.torque_kp != 0.0 || config.torque_ki != 0.0 || config.torque_kd != 0.0;
}

void DualPid::reset() noexcept {
  speed_.reset();
  torque_.reset();
}

DualPidOutput DualPid::step(const DualPidInput& in, double dt) noexcept {
  DualPidOutput out;
  double trim = 0.0;
  if (torque_on_) {
    PidInput t;
    t.reference = config_.drum_radius * in.tension_ref;
    t.measured = config_.drum_radius * in.tension;
    const PidOutput o = torque_.step(t, dt);
    if (o.fault) {
      out.fault = true;
      return out;
    }
    trim = o.output;
  }
  PidInput s;
  s.reference = in.angle_ref;
  s.measured = in.angle;
  s.reference_rate = in.speed_ref;
  s.measured_rate = in.speed;
  s.feedforward = in.feedforward + trim;
  const PidOutput o = speed_.step(s, dt);
  if (o.fault) {
    out.fault = true;
    return out;
  }
  out.output = o.output;
  out.speed_term = o.p + o.i + o.d;
  out.torque_term = trim;
  out.saturated = o.saturated;
  return out;
}

}  // namespace servoflow::control
