#include <math/gain.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::math {
namespace {

void check_finite(const Eigen::Ref<const Eigen::MatrixXd>& k, const char* who) {
  for (Eigen::Index j = 0; j < k.cols(); ++j) {
    for (Eigen::Index i = 0; i < k.rows(); ++i) {
      if (!std::isfinite(k(i, j))) {
        throw std::invalid_argument(std::string(who) + ": entry (" + std::to_string(i) + ", " +
                                    std::to_string(j) + ") is not finite");
      }
    }
  }
}

}  // namespace

Gain Gain::per_channel(const ConstVectorRef& k) {
  check_channel_count(k.size(), "Gain::per_channel", "the gain vector");
  check_finite(k, "Gain::per_channel");
  return Gain(ChannelMatrix(k), true);
}

Gain Gain::matrix(const Eigen::Ref<const Eigen::MatrixXd>& k) {
  check_channel_count(k.rows(), "Gain::matrix", "the output side (rows)");
  check_channel_count(k.cols(), "Gain::matrix", "the input side (columns)");
  check_finite(k, "Gain::matrix");
  return Gain(ChannelMatrix(k), false);
}

void Gain::apply(const ConstVectorRef& in, VectorRef out) const noexcept {
  if (diagonal_) {
    out = k_.col(0).cwiseProduct(in);
  } else {
    out.noalias() = k_ * in;
  }
}

Eigen::MatrixXd Gain::as_matrix() const {
  if (diagonal_) return k_.col(0).asDiagonal();
  return k_;
}

}  // namespace servoflow::math
