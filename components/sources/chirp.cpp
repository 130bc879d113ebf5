#include <sources/chirp.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include <sources/cycles.hpp>

namespace servoflow::sources {
namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("Chirp: " + what);
}

}  // namespace

Chirp::Chirp(const ChirpConfig& config) : config_(config) {
  require(std::isfinite(config.duration) && config.duration > 0.0,
          "duration must be finite and > 0 (got " + std::to_string(config.duration) + ")");
  require(std::isfinite(config.start_hz) && std::isfinite(config.end_hz) &&
              config.start_hz >= 0.0 && config.end_hz >= 0.0,
          "start_hz and end_hz must be finite and >= 0 (got " +
              std::to_string(config.start_hz) + ", " + std::to_string(config.end_hz) + ")");
  require(std::isfinite(config.amplitude) && std::isfinite(config.start_time) &&
              std::isfinite(config.phase) && std::isfinite(config.offset),
          "amplitude, start_time, phase and offset must be finite");
  if (config.sweep == ChirpSweep::kLogarithmic) {
    require(config.start_hz > 0.0 && config.end_hz > 0.0,
            "a logarithmic sweep needs start_hz > 0 and end_hz > 0 (got " +
                std::to_string(config.start_hz) + ", " + std::to_string(config.end_hz) + ")");
    log_ratio_ = std::log(config.end_hz / config.start_hz);
  }
  end_cycles_ = sweep_cycles(config.duration);
}

double Chirp::sweep_cycles(double tau) const noexcept {
  const double f0 = config_.start_hz;
  const double f1 = config_.end_hz;
  const double T = config_.duration;
  if (config_.sweep == ChirpSweep::kLinear) return f0 * tau + 0.5 * (f1 - f0) * tau * tau / T;
  if (log_ratio_ == 0.0) return f0 * tau;
  // expm1 keeps the small-τ phase accurate (k^(τ/T) − 1 would cancel).
  return f0 * T * std::expm1(log_ratio_ * tau / T) / log_ratio_;
}

double Chirp::cycles(double t) const noexcept {
  const double tau = t - config_.start_time;
  if (!(tau > 0.0)) return 0.0;
  if (tau <= config_.duration) return sweep_cycles(tau);
  return end_cycles_ + config_.end_hz * (tau - config_.duration);
}

double Chirp::frequency(double t) const noexcept {
  const double tau = t - config_.start_time;
  if (!(tau > 0.0)) return config_.start_hz;
  if (tau >= config_.duration) return config_.end_hz;
  const double s = tau / config_.duration;
  if (config_.sweep == ChirpSweep::kLinear) {
    return config_.start_hz + (config_.end_hz - config_.start_hz) * s;
  }
  return config_.start_hz * std::exp(log_ratio_ * s);
}

double Chirp::value(double t) const noexcept {
  return config_.offset + config_.amplitude * sin_of_cycles(cycles(t), config_.phase);
}

}  // namespace servoflow::sources
