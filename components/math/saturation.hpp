#pragma once

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>

#include <math/channels.hpp>

namespace servoflow::math {

// Per-channel limits: out_i = min(max(in_i, lower_i), upper_i). A NaN input stays NaN (so the
// runtime's NaN guard still sees it); ±inf limits mean "unbounded on that side". Units are the
// signal's. The constructor throws std::invalid_argument on a channel count outside 1..16,
// mismatched sizes, a NaN limit or lower_i > upper_i; apply() never allocates or throws and
// returns true when any channel was limited.
class Saturation {
 public:
  Saturation(const ConstVectorRef& lower, const ConstVectorRef& upper)
      : lower_(checked_channels(lower, "Saturation", "lower")),
        upper_(checked_channels(upper, "Saturation", "upper")) {
    if (upper.size() != lower.size()) {
      throw std::invalid_argument("Saturation: lower has " + std::to_string(lower.size()) +
                                  " channels, upper " + std::to_string(upper.size()));
    }
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      if (std::isnan(lower(i)) || std::isnan(upper(i)) || lower(i) > upper(i)) {
        throw std::invalid_argument("Saturation: channel " + std::to_string(i) +
                                    " needs lower <= upper (got " + std::to_string(lower(i)) +
                                    ", " + std::to_string(upper(i)) + ")");
      }
    }
  }

  // in and out have channels() entries and may be the same vector.
  bool apply(const ConstVectorRef& in, VectorRef out) const noexcept {
    bool limited = false;
    for (Eigen::Index i = 0; i < lower_.size(); ++i) {
      const double x = in(i);
      if (x < lower_(i)) {
        out(i) = lower_(i);
        limited = true;
      } else if (x > upper_(i)) {
        out(i) = upper_(i);
        limited = true;
      } else {
        out(i) = x;  // also NaN
      }
    }
    return limited;
  }
  Eigen::Index channels() const noexcept { return lower_.size(); }
  const ChannelVector& lower() const noexcept { return lower_; }
  const ChannelVector& upper() const noexcept { return upper_; }

 private:
  ChannelVector lower_;
  ChannelVector upper_;
};

}  // namespace servoflow::math
