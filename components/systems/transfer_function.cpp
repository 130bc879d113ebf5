#include <systems/transfer_function.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include <systems/discretisation.hpp>

namespace servoflow::systems {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> strip_leading_zeros(const std::vector<double>& p, const char* name) {
  for (double c : p) {
    if (!std::isfinite(c)) {
      throw std::invalid_argument(std::string("TransferFunction: the ") + name +
                                  " has a non-finite coefficient");
    }
  }
  std::size_t first = 0;
  while (first < p.size() && p[first] == 0.0) ++first;
  return std::vector<double>(p.begin() + static_cast<std::ptrdiff_t>(first), p.end());
}

std::complex<double> horner(const std::vector<double>& p, std::complex<double> x) {
  std::complex<double> v = 0.0;
  for (double c : p) v = v * x + c;
  return v;
}

}  // namespace

std::complex<double> evaluate(const TransferFunction& tf, std::complex<double> x) {
  return horner(tf.numerator, x) / horner(tf.denominator, x);
}

std::complex<double> frequency_response(const TransferFunction& tf, double frequency_hz,
                                        double sample_period) {
  if (tf.domain == Domain::kContinuous) return evaluate(tf, {0.0, 2.0 * kPi * frequency_hz});
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw std::invalid_argument("frequency_response: a discrete transfer function needs its "
                                "sample period (> 0 s)");
  }
  return evaluate(tf, std::polar(1.0, 2.0 * kPi * frequency_hz * sample_period));
}

StateSpaceModel realise(const TransferFunction& tf) {
  const std::vector<double> den = strip_leading_zeros(tf.denominator, "denominator");
  const std::vector<double> num = strip_leading_zeros(tf.numerator, "numerator");
  if (den.empty()) {
    throw std::invalid_argument("TransferFunction: the denominator is empty or all zero");
  }
  const std::size_t n = den.size() - 1;
  if (num.size() > den.size()) {
    throw std::invalid_argument("TransferFunction: improper (numerator degree " +
                                std::to_string(num.size() - 1) + " above the denominator's " +
                                std::to_string(n) + "); it cannot be realised causally");
  }
  if (n > static_cast<std::size_t>(kMaxDimension)) {
    throw std::invalid_argument("TransferFunction: order " + std::to_string(n) +
                                " exceeds " + std::to_string(kMaxDimension) +
                                "; split it into a cascade of lower-order blocks");
  }
  // b right-aligned to the denominator's length, both divided by its leading coefficient.
  std::vector<double> b(n + 1, 0.0);
  for (std::size_t i = 0; i < num.size(); ++i) b[n + 1 - num.size() + i] = num[i] / den[0];
  StateSpaceModel m;
  const auto ni = static_cast<Eigen::Index>(n);
  m.a = Eigen::MatrixXd::Zero(ni, ni);
  m.b = Eigen::MatrixXd::Zero(ni, 1);
  m.c = Eigen::MatrixXd::Zero(1, ni);
  m.d = Eigen::MatrixXd::Constant(1, 1, b[0]);
  for (Eigen::Index i = 0; i < ni; ++i) {
    const double ai = den[static_cast<std::size_t>(i) + 1] / den[0];
    m.a(0, i) = -ai;
    if (i > 0) m.a(i, i - 1) = 1.0;
    m.c(0, i) = b[static_cast<std::size_t>(i) + 1] - b[0] * ai;
  }
  if (ni > 0) m.b(0, 0) = 1.0;
  return m;
}

StateSpaceModel discretise(const TransferFunction& tf, double sample_period,
                           Discretisation method, double prewarp_hz) {
  const StateSpaceModel m = realise(tf);
  if (tf.domain == Domain::kDiscrete) return m;
  if (method == Discretisation::kTustin) return discretise_tustin(m, sample_period, prewarp_hz);
  return discretise_zoh(m, sample_period);
}

}  // namespace servoflow::systems
