#include <systems/discretisation.hpp>

#include <Eigen/LU>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <stdexcept>
#include <string>

#include <filters/biquad.hpp>

namespace servoflow::systems {
namespace {

void check_period(double t, const char* who) {
  if (!std::isfinite(t) || t <= 0.0) {
    throw std::invalid_argument(std::string(who) + ": sample period must be finite and > 0 s "
                                "(got " + std::to_string(t) + ")");
  }
}

}  // namespace

StateSpaceModel discretise_zoh(const StateSpaceModel& continuous, double sample_period) {
  StateSpaceModel m = checked(continuous, "discretise_zoh");
  check_period(sample_period, "discretise_zoh");
  const Eigen::Index n = m.a.rows();
  const Eigen::Index inputs = m.b.cols();
  if (n == 0) return m;
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + inputs, n + inputs);
  augmented.topLeftCorner(n, n) = m.a * sample_period;
  augmented.topRightCorner(n, inputs) = m.b * sample_period;
  const Eigen::MatrixXd e = augmented.exp();
  m.a = e.topLeftCorner(n, n);
  m.b = e.topRightCorner(n, inputs);
  return m;
}

StateSpaceModel discretise_tustin(const StateSpaceModel& continuous, double sample_period,
                                  double prewarp_hz) {
  StateSpaceModel m = checked(continuous, "discretise_tustin");
  const double k = filters::tustin_constant(sample_period, prewarp_hz);
  const Eigen::Index n = m.a.rows();
  if (n == 0) return m;
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(k * eye - m.a);
  if (!(lu.rcond() > 1e-12)) {
    throw std::invalid_argument("discretise_tustin: K = " + std::to_string(k) +
                                " is (nearly) an eigenvalue of A; the bilinear map is singular");
  }
  const Eigen::MatrixXd inv = lu.inverse();
  const double scale = std::sqrt(2.0 * k);
  const Eigen::MatrixXd c_inv = m.c * inv;
  StateSpaceModel d;
  d.a = (k * eye + m.a) * inv;
  d.b = scale * inv * m.b;
  d.c = scale * c_inv;
  d.d = m.d + c_inv * m.b;
  return d;
}

Eigen::MatrixXd discretise_process_noise(const Eigen::MatrixXd& a, const Eigen::MatrixXd& qc,
                                         double sample_period) {
  check_period(sample_period, "discretise_process_noise");
  const Eigen::Index n = a.rows();
  if (a.cols() != n || qc.rows() != n || qc.cols() != n || n == 0 || n > kMaxDimension) {
    throw std::invalid_argument("discretise_process_noise: A is " + std::to_string(a.rows()) +
                                "x" + std::to_string(a.cols()) + " and Qc " +
                                std::to_string(qc.rows()) + "x" + std::to_string(qc.cols()) +
                                "; both must be n x n with 1 <= n <= " +
                                std::to_string(kMaxDimension));
  }
  if (!a.allFinite() || !qc.allFinite() ||
      (qc - qc.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + qc.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument("discretise_process_noise: A and Qc must be finite, Qc symmetric");
  }
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  f.topLeftCorner(n, n) = -a * sample_period;
  f.topRightCorner(n, n) = qc * sample_period;
  f.bottomRightCorner(n, n) = a.transpose() * sample_period;
  const Eigen::MatrixXd g = f.exp();
  const Eigen::MatrixXd ad = g.bottomRightCorner(n, n).transpose();
  const Eigen::MatrixXd qd = ad * g.topRightCorner(n, n);
  return 0.5 * (qd + qd.transpose());
}

}  // namespace servoflow::systems
