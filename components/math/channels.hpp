#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace servoflow::math {

// The channel limit of servoflow's messages (runtime/include/servoflow/messages.hpp).
inline constexpr int kMaxChannels = 16;

// Fixed-capacity storage: never allocates, copies are plain memory copies.
using ChannelVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxChannels, 1>;
using ChannelMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                    kMaxChannels, kMaxChannels>;
// Any contiguous double vector binds to these (VectorXd, ChannelVector, a fixed Vector3d, ...).
using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;

// Throws std::invalid_argument("<who>: <what> has N channels, expected 1..16") unless
// 1 <= n <= kMaxChannels.
inline void check_channel_count(Eigen::Index n, const char* who, const char* what) {
  if (n < 1 || n > kMaxChannels) {
    throw std::invalid_argument(std::string(who) + ": " + what + " has " + std::to_string(n) +
                                " channels, expected 1.." + std::to_string(kMaxChannels));
  }
}

// v itself after check_channel_count(v.size(), ...): for member initialisers, which must not
// build a ChannelVector from more than kMaxChannels entries.
inline const ConstVectorRef& checked_channels(const ConstVectorRef& v, const char* who,
                                              const char* what) {
  check_channel_count(v.size(), who, what);
  return v;
}

}  // namespace servoflow::math
