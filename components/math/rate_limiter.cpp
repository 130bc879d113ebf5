#include <math/rate_limiter.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::math {

RateLimiter::RateLimiter(const ConstVectorRef& rising, const ConstVectorRef& falling)
    : rising_(checked_channels(rising, "RateLimiter", "rising")),
      falling_(checked_channels(falling, "RateLimiter", "falling")),
      previous_(ChannelVector::Zero(rising.size())) {
  if (falling.size() != rising.size()) {
    throw std::invalid_argument("RateLimiter: rising has " + std::to_string(rising.size()) +
                                " channels, falling " + std::to_string(falling.size()));
  }
  for (Eigen::Index i = 0; i < rising.size(); ++i) {
    if (!(rising(i) > 0.0) || !(falling(i) > 0.0)) {
      throw std::invalid_argument("RateLimiter: channel " + std::to_string(i) +
                                  " needs rising and falling rates > 0 (got " +
                                  std::to_string(rising(i)) + ", " + std::to_string(falling(i)) +
                                  "); use inf for no limit");
    }
  }
}

bool RateLimiter::step(const ConstVectorRef& in, double dt, VectorRef out) noexcept {
  const bool good_dt = std::isfinite(dt) && dt > 0.0;
  for (Eigen::Index i = 0; i < rising_.size(); ++i) {
    const double x = in(i);
    if (std::isnan(x)) {
      out(i) = x;
      continue;
    }
    const auto k = static_cast<std::size_t>(i);
    if (!has_previous_[k]) {
      previous_(i) = x;
      has_previous_[k] = true;
    } else if (good_dt) {
      // Within the limits the input is taken as it is (not previous + difference, which
      // rounds); inf·dt stays inf, so an unlimited side passes the input exactly.
      const double delta = x - previous_(i);
      if (delta > rising_(i) * dt) {
        previous_(i) += rising_(i) * dt;
      } else if (delta < -falling_(i) * dt) {
        previous_(i) -= falling_(i) * dt;
      } else {
        previous_(i) = x;
      }
    }
    out(i) = previous_(i);
  }
  return good_dt;
}

void RateLimiter::reset() noexcept { has_previous_.fill(false); }

void RateLimiter::reset(const ConstVectorRef& initial) noexcept {
  previous_ = initial;
  has_previous_.fill(true);
}

}  // namespace servoflow::math
