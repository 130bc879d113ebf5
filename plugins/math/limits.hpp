#pragma once
// Per-channel bounds shared by math.saturation and math.dead_zone: `lower` and `upper` for every
// channel, or `lowers` and `uppers` one per channel, checked lower <= upper in bounds().

#include <limits>
#include <string>
#include <vector>

#include "servoflow/sdk/block.hpp"

namespace servoflow {

struct ChannelBounds {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  double lower = -1.0, upper = 1.0;
  std::vector<double> lowers, uppers;

  void declare(ParamSchema& s, const char* what, bool allow_infinite) {
    // Each validator right away: a later add() may move the entries.
    auto limit = [&](ParamEntry& e) {
      if (allow_infinite) e.range(-kInf, kInf);  // refuses NaN
      else e.finite();
    };
    limit(s.add("lower", &lower, std::string("lower ") + what + " of every channel", "<unit>"));
    limit(s.add("upper", &upper, std::string("upper ") + what + " of every channel", "<unit>"));
    limit(s.add("lowers", &lowers, std::string("per-channel lower ") + what + " (replaces lower)", "<unit>")
              .size_of("channels")
              .or_empty());
    limit(s.add("uppers", &uppers, std::string("per-channel upper ") + what + " (replaces upper)", "<unit>")
              .size_of("channels")
              .or_empty());
  }
  // The bounds of `channels` channels; throws ConfigError naming the channel when lower > upper.
  void bounds(int channels, Eigen::VectorXd& lo, Eigen::VectorXd& hi) const {
    lo.resize(channels);
    hi.resize(channels);
    for (int i = 0; i < channels; ++i) {
      const auto k = static_cast<std::size_t>(i);
      lo(i) = lowers.empty() ? lower : lowers[k];
      hi(i) = uppers.empty() ? upper : uppers[k];
      if (!(lo(i) <= hi(i)))
        throw ConfigError("channel " + std::to_string(i) + ": lower " + std::to_string(lo(i)) + " is above upper " +
                          std::to_string(hi(i)));
    }
  }
};

}  // namespace servoflow
