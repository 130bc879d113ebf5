#include <estimation/encoder.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::estimation {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kMaxCounts = 4611686018427387904.0;  // 2^62: far from int64 overflow

double low_pass_alpha(double hz, double dt) { return 1.0 - std::exp(-kTwoPi * hz * dt); }

}  // namespace

Encoder::Encoder(const EncoderConfig& config) : config_(config) {
  if (config.counts_per_rev <= 0 && !config.exact) {
    throw std::invalid_argument("Encoder: counts_per_rev must be > 0 (got " +
                                std::to_string(config.counts_per_rev) +
                                "); set exact = true for an unquantised sensor");
  }
  if (config.counts_per_rev > 0) {
    resolution_ = kTwoPi / static_cast<double>(config.counts_per_rev);
  }
}

double Encoder::counts_to_angle(std::int64_t counts) const noexcept {
  if (config_.counts_per_rev <= 0) return 0.0;
  // Dividing first makes whole revolutions land exactly on multiples of 2π (k/cpr is then an
  // integer), and keeps the map strictly increasing.
  return static_cast<double>(counts) / static_cast<double>(config_.counts_per_rev) * kTwoPi;
}

std::int64_t Encoder::quantise(double angle) const noexcept {
  if (std::isnan(angle) || resolution_ == 0.0) return 0;
  const double x = std::floor(angle / kTwoPi * static_cast<double>(config_.counts_per_rev));
  if (x >= kMaxCounts) return static_cast<std::int64_t>(kMaxCounts);
  if (x <= -kMaxCounts) return -static_cast<std::int64_t>(kMaxCounts);
  auto n = static_cast<std::int64_t>(x);
  // The product above can round across a count boundary; settle on the definition
  // counts_to_angle(n) <= angle < counts_to_angle(n + 1) so that quantise inverts
  // counts_to_angle exactly.
  if (counts_to_angle(n) > angle) --n;
  else if (counts_to_angle(n + 1) <= angle) ++n;
  return n;
}

double Encoder::measure(double angle) const noexcept {
  if (config_.exact) return angle;
  return counts_to_angle(quantise(angle));
}

EncoderEstimator::EncoderEstimator(const EncoderEstimatorConfig& config)
    : config_(config), encoder_(config.encoder) {
  if (!std::isfinite(config.velocity_filter_hz) || config.velocity_filter_hz < 0.0) {
    throw std::invalid_argument("EncoderEstimator: velocity_filter_hz must be >= 0 (0 = none)");
  }
  if (!std::isfinite(config.acceleration_filter_hz) || config.acceleration_filter_hz < 0.0) {
    throw std::invalid_argument(
        "EncoderEstimator: acceleration_filter_hz must be >= 0 (0 = none)");
  }
}

void EncoderEstimator::reset() noexcept {
  last_ = EncoderEstimate{};
  prev_angle_ = 0.0;
  prev_raw_velocity_ = 0.0;
  prev_dt_ = 0.0;
  pending_dt_ = 0.0;
  history_ = 0;
}

EncoderEstimate EncoderEstimator::update_counts(std::int64_t counts, double dt) noexcept {
  if (encoder_.resolution() == 0.0) {  // exact mode without a count scale
    EncoderEstimate out = last_;
    out.fault = true;
    return out;
  }
  return update(encoder_.counts_to_angle(counts), dt);
}

EncoderEstimate EncoderEstimator::update(double angle, double dt) noexcept {
  const bool dt_ok = std::isfinite(dt) && dt > 0.0;
  if (!std::isfinite(angle)) {
    if (history_ > 0) {
      if (dt_ok) {
        pending_dt_ += dt;
      } else {
        history_ = 0;
        pending_dt_ = 0.0;
      }
    }
    EncoderEstimate out = last_;
    out.fault = true;
    return out;
  }

  EncoderEstimate out = last_;
  out.position = angle;
  out.fault = false;
  if (history_ > 0 && !dt_ok) {
    // The time since the previous sample is unknown: this sample becomes a new first one and
    // the last velocity/acceleration are held.
    out.fault = true;
    history_ = 0;
  }

  if (history_ == 0) {
    history_ = 1;
  } else {
    const double h = dt + pending_dt_;
    const double raw_v = (angle - prev_angle_) / h;
    if (!last_.velocity_valid || config_.velocity_filter_hz <= 0.0) {
      out.velocity = raw_v;
    } else {
      out.velocity = last_.velocity +
                     low_pass_alpha(config_.velocity_filter_hz, h) * (raw_v - last_.velocity);
    }
    out.velocity_valid = true;

    if (config_.estimate_acceleration && history_ >= 2) {
      // Three-point second difference for unequal steps: exact for a parabola.
      const double raw_a = 2.0 * (raw_v - prev_raw_velocity_) / (h + prev_dt_);
      if (!last_.acceleration_valid || config_.acceleration_filter_hz <= 0.0) {
        out.acceleration = raw_a;
      } else {
        out.acceleration =
            last_.acceleration +
            low_pass_alpha(config_.acceleration_filter_hz, h) * (raw_a - last_.acceleration);
      }
      out.acceleration_valid = true;
    }
    prev_raw_velocity_ = raw_v;
    prev_dt_ = h;
    if (history_ < 2) ++history_;
  }
  pending_dt_ = 0.0;
  prev_angle_ = angle;
  last_ = out;
  return out;
}

}  // namespace servoflow::estimation
