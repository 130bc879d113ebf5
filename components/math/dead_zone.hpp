#pragma once

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>

#include <math/channels.hpp>

namespace servoflow::math {

// Dead zone, continuous form: 0 inside [lower, upper], in − upper above it, in − lower below it,
// so the output has no jump at the band's edges (Simulink's Dead Zone). A NaN input stays NaN.
inline double dead_zone(double x, double lower, double upper) noexcept {
  if (x > upper) return x - upper;
  if (x < lower) return x - lower;
  return std::isnan(x) ? x : 0.0;
}

// dead_zone() per channel with its own band. The constructor throws std::invalid_argument on a
// channel count outside 1..16, mismatched sizes, a non-finite bound or lower_i > upper_i;
// apply() never allocates or throws. Units are the signal's.
class DeadZone {
 public:
  DeadZone(const ConstVectorRef& lower, const ConstVectorRef& upper)
      : lower_(checked_channels(lower, "DeadZone", "lower")),
        upper_(checked_channels(upper, "DeadZone", "upper")) {
    if (upper.size() != lower.size()) {
      throw std::invalid_argument("DeadZone: lower has " + std::to_string(lower.size()) +
                                  " channels, upper " + std::to_string(upper.size()));
    }
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      if (!std::isfinite(lower(i)) || !std::isfinite(upper(i)) || lower(i) > upper(i)) {
        throw std::invalid_argument("DeadZone: channel " + std::to_string(i) +
                                    " needs finite lower <= upper (got " +
                                    std::to_string(lower(i)) + ", " + std::to_string(upper(i)) +
                                    ")");
      }
    }
  }

  // in and out have channels() entries and may be the same vector.
  void apply(const ConstVectorRef& in, VectorRef out) const noexcept {
    for (Eigen::Index i = 0; i < lower_.size(); ++i) {
      out(i) = dead_zone(in(i), lower_(i), upper_(i));
    }
  }
  Eigen::Index channels() const noexcept { return lower_.size(); }

 private:
  ChannelVector lower_;
  ChannelVector upper_;
};

}  // namespace servoflow::math
