#pragma once

#include <Eigen/Core>

#include <array>

#include <math/channels.hpp>

namespace servoflow::math {

// Per-channel slew-rate limit: y_k = y_{k−1} + clamp(x_k − y_{k−1}, −falling·dt, rising·dt),
// rates in [unit/s] (> 0, +inf = unlimited on that side), dt in s. A channel's first sample
// after construction or reset() passes through (there is no previous output to limit from)
// unless reset(initial) set one. A NaN input gives NaN on its channel and leaves that channel's
// state unchanged, so one bad sample does not poison later outputs; a non-finite or non-positive
// dt holds every started channel at its previous output (step returns false). The constructor
// throws std::invalid_argument on a channel count outside 1..16, mismatched sizes or a rate that
// is not > 0; step() and reset() never allocate or throw.
class RateLimiter {
 public:
  RateLimiter(const ConstVectorRef& rising, const ConstVectorRef& falling);

  // in and out have channels() entries and may be the same vector. Returns false on a bad dt.
  bool step(const ConstVectorRef& in, double dt, VectorRef out) noexcept;
  void reset() noexcept;
  // Starts from `initial` (channels() entries): the next step is limited relative to it.
  void reset(const ConstVectorRef& initial) noexcept;
  Eigen::Index channels() const noexcept { return rising_.size(); }

 private:
  ChannelVector rising_;
  ChannelVector falling_;
  ChannelVector previous_;
  std::array<bool, kMaxChannels> has_previous_{};  // per channel: a NaN first sample is no start
};

}  // namespace servoflow::math
