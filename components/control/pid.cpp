#include <control/pid.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::control {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

bool finite_or_absent(const std::optional<double>& x) { return !x || std::isfinite(*x); }

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("Pid: " + what);
}

}  // namespace

Pid::Pid(const PidConfig& config) : config_(config) {
  require(std::isfinite(config.kp) && std::isfinite(config.ki) && std::isfinite(config.kd),
          "kp, ki and kd must be finite");
  require(!std::isnan(config.output_min) && !std::isnan(config.output_max) &&
              config.output_min < config.output_max,
          "output_min must be < output_max (got " + std::to_string(config.output_min) + ", " +
              std::to_string(config.output_max) + ")");
  require(!config.integral_min || !std::isnan(*config.integral_min), "integral_min is NaN");
  require(!config.integral_max || !std::isnan(*config.integral_max), "integral_max is NaN");
  require(!(config.integral_min && config.integral_max) ||
              *config.integral_min <= *config.integral_max,
          "integral_min must be <= integral_max");
  require(std::isfinite(config.derivative_filter_hz) && config.derivative_filter_hz >= 0.0,
          "derivative_filter_hz must be >= 0 (0 = no filter)");
  require(std::isfinite(config.back_calculation_gain) && config.back_calculation_gain >= 0.0,
          "back_calculation_gain must be finite and >= 0");
}

void Pid::reset() noexcept {
  integral_ = 0.0;
  d_filtered_ = 0.0;
  prev_reference_ = 0.0;
  prev_measured_ = 0.0;
  has_previous_ = false;
}

void Pid::set_integral(double value) noexcept {
  if (std::isfinite(value)) integral_ = clamp_integral(value);
}

double Pid::clamp_integral(double value) const noexcept {
  if (config_.integral_min) value = std::max(value, *config_.integral_min);
  if (config_.integral_max) value = std::min(value, *config_.integral_max);
  return value;
}

PidOutput Pid::step(const PidInput& in, double dt) noexcept {
  PidOutput out;
  if (!std::isfinite(in.reference) || !std::isfinite(in.measured) ||
      !std::isfinite(in.feedforward) || !finite_or_absent(in.reference_rate) ||
      !finite_or_absent(in.measured_rate) || !std::isfinite(dt) || dt <= 0.0) {
    has_previous_ = false;
    out.fault = true;
    return out;
  }

  const double error = in.reference - in.measured;

  // Rates: given ones are used as they are; missing ones are backward differences, 0 on the
  // first step so that the first output has no derivative kick.
  const double measured_rate =
      in.measured_rate ? *in.measured_rate
                       : (has_previous_ ? (in.measured - prev_measured_) / dt : 0.0);
  double rate_error = -measured_rate;
  if (config_.derivative_on == DerivativeOn::kError) {
    const double reference_rate =
        in.reference_rate ? *in.reference_rate
                          : (has_previous_ ? (in.reference - prev_reference_) / dt : 0.0);
    rate_error += reference_rate;
  }
  const double d_raw = config_.kd * rate_error;
  double d = d_raw;
  if (config_.derivative_filter_hz > 0.0) {
    if (has_previous_) {
      const double alpha = 1.0 - std::exp(-kTwoPi * config_.derivative_filter_hz * dt);
      d = d_filtered_ + alpha * (d_raw - d_filtered_);
    }
    // On the first step the filter starts at the raw value (0 unless rates were given), so a
    // measured rate is not dragged up from zero.
  }

  const double p = config_.kp * error;
  const double lo = config_.output_min;
  const double hi = config_.output_max;
  const double increment = config_.ki * error * dt;
  double integral = clamp_integral(integral_ + increment);
  const double unsat = p + integral + d + in.feedforward;

  if (config_.anti_windup == AntiWindup::kNone) {
    // Keep the integral as computed.
  } else if (config_.anti_windup == AntiWindup::kClamp) {
    // Conditional integration: keep the old integral when this step's increment pushes a
    // saturated output further out; an increment that pulls back in is always taken.
    if ((unsat > hi && increment > 0.0) || (unsat < lo && increment < 0.0)) {
      integral = clamp_integral(integral_);
    }
  } else {
    const double excess = std::clamp(unsat, lo, hi) - unsat;
    integral = clamp_integral(integral + config_.back_calculation_gain * dt * excess);
  }

  const double command = p + integral + d + in.feedforward;
  out.p = p;
  out.i = integral;
  out.d = d;
  out.saturated = command > hi || command < lo || unsat > hi || unsat < lo;
  out.output = std::clamp(command, lo, hi);

  if (!std::isfinite(out.output)) {
    // Finite inputs can still overflow (huge gains); refuse to publish or keep such a state.
    out = PidOutput{};
    has_previous_ = false;
    out.fault = true;
    return out;
  }

  integral_ = integral;
  d_filtered_ = d;
  prev_reference_ = in.reference;
  prev_measured_ = in.measured;
  has_previous_ = true;
  return out;
}

}  // namespace servoflow::control
