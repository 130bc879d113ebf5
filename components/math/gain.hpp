#pragma once

#include <Eigen/Core>

#include <math/channels.hpp>

namespace servoflow::math {

// A linear gain y = K u, either per channel (K diagonal, given as a vector: y_i = k_i u_i) or a
// full matrix (rows = output channels, columns = input channels). Sizes are 1..16 on each side.
// A gain from rad to V is in V/rad: the unit bookkeeping is the caller's. The factories throw
// std::invalid_argument on an empty or oversized K or a non-finite entry; apply() never
// allocates or throws (in and out must not be the same vector for a matrix gain).
class Gain {
 public:
  static Gain per_channel(const ConstVectorRef& k);
  static Gain matrix(const Eigen::Ref<const Eigen::MatrixXd>& k);

  void apply(const ConstVectorRef& in, VectorRef out) const noexcept;
  Eigen::Index inputs() const noexcept { return diagonal_ ? k_.rows() : k_.cols(); }
  Eigen::Index outputs() const noexcept { return k_.rows(); }
  bool is_per_channel() const noexcept { return diagonal_; }
  // The gain as a full outputs() x inputs() matrix.
  Eigen::MatrixXd as_matrix() const;

 private:
  Gain(const ChannelMatrix& k, bool diagonal) : k_(k), diagonal_(diagonal) {}

  ChannelMatrix k_;  // per channel: a column vector of the k_i
  bool diagonal_ = false;
};

}  // namespace servoflow::math
