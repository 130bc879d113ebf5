#include <math/quantiser.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::math {

Quantiser::Quantiser(const QuantiserConfig& config) : config_(config) {
  if (!std::isfinite(config.interval) || config.interval <= 0.0) {
    throw std::invalid_argument("Quantiser: interval must be finite and > 0 (got " +
                                std::to_string(config.interval) + ")");
  }
  if (!std::isfinite(config.offset)) {
    throw std::invalid_argument("Quantiser: offset must be finite");
  }
}

double Quantiser::level(double x) const noexcept {
  const double v = (x - config_.offset) / config_.interval;
  switch (config_.rounding) {
    case Rounding::kNearestTiesAway:
      return std::round(v);
    case Rounding::kNearestTiesEven: {
      const double r = std::round(v);
      // std::round went away from zero on a tie; step back when that landed on an odd integer.
      if (std::abs(v - std::trunc(v)) == 0.5 && std::fmod(r, 2.0) != 0.0) {
        return r - std::copysign(1.0, v);
      }
      return r;
    }
    case Rounding::kFloor:
      return std::floor(v);
    case Rounding::kTowardZero:
      return std::trunc(v);
  }
  return v;
}

}  // namespace servoflow::math
