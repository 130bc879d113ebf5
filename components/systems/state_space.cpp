#include <systems/state_space.hpp>

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace servoflow::systems {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string size_of(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void expect_size(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* who,
                 const char* name) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string(who) + ": " + name + " is " + size_of(m) +
                                ", expected " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  }
  if (!m.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": " + name + " has a non-finite entry");
  }
}

void expect_dimension(Eigen::Index k, Eigen::Index lowest, const char* who, const char* what) {
  if (k < lowest || k > kMaxDimension) {
    throw std::invalid_argument(std::string(who) + ": " + std::to_string(k) + " " + what +
                                ", expected " + std::to_string(lowest) + ".." +
                                std::to_string(kMaxDimension));
  }
}

// LU of a square matrix that refuses (near-)singular ones: rcond below 1e-12 means the
// requested inverse is meaningless in double precision.
template <class Matrix>
Eigen::PartialPivLU<Matrix> checked_lu(const Matrix& m, const char* who, const char* what) {
  Eigen::PartialPivLU<Matrix> lu(m);  // callers handle the empty case first
  if (!(lu.rcond() > 1e-12)) {
    throw std::invalid_argument(std::string(who) + ": " + what + " is singular (rcond " +
                                std::to_string(lu.rcond()) + ")");
  }
  return lu;
}

}  // namespace

StateSpaceModel checked(const StateSpaceModel& model, const char* who) {
  StateSpaceModel m = model;
  const Eigen::Index n = m.a.rows();
  expect_dimension(n, 0, who, "states (rows of A)");
  Eigen::Index inputs = m.b.cols();
  Eigen::Index outputs = m.c.rows();
  if (n == 0) {
    // A static gain: B and C have no entries, so the sizes come from D.
    if (m.d.size() == 0) {
      throw std::invalid_argument(std::string(who) + ": a model without states needs D");
    }
    inputs = m.d.cols();
    outputs = m.d.rows();
    m.a.resize(0, 0);
    m.b.resize(0, inputs);
    m.c.resize(outputs, 0);
  }
  expect_dimension(inputs, 1, who, "inputs (columns of B)");
  expect_dimension(outputs, 1, who, "outputs (rows of C)");
  expect_size(m.a, n, n, who, "A");
  expect_size(m.b, n, inputs, who, "B");
  expect_size(m.c, outputs, n, who, "C");
  if (m.d.size() == 0) m.d = Eigen::MatrixXd::Zero(outputs, inputs);
  expect_size(m.d, outputs, inputs, who, "D");
  return m;
}

Eigen::MatrixXcd transfer_matrix(const StateSpaceModel& model, std::complex<double> s) {
  const StateSpaceModel m = checked(model, "transfer_matrix");
  const Eigen::Index n = m.a.rows();
  if (n == 0) return m.d.cast<std::complex<double>>();
  const Eigen::MatrixXcd resolvent =
      s * Eigen::MatrixXcd::Identity(n, n) - m.a.cast<std::complex<double>>();
  const auto lu = checked_lu(resolvent, "transfer_matrix", "sI − A (s is a pole)");
  return m.c.cast<std::complex<double>>() * lu.solve(m.b.cast<std::complex<double>>()) +
         m.d.cast<std::complex<double>>();
}

Eigen::MatrixXcd continuous_frequency_response(const StateSpaceModel& model,
                                               double frequency_hz) {
  return transfer_matrix(model, {0.0, 2.0 * kPi * frequency_hz});
}

Eigen::MatrixXcd discrete_frequency_response(const StateSpaceModel& model, double sample_period,
                                             double frequency_hz) {
  if (!(sample_period > 0.0) || !std::isfinite(sample_period)) {
    throw std::invalid_argument("discrete_frequency_response: sample period must be > 0 s");
  }
  return transfer_matrix(model, std::polar(1.0, 2.0 * kPi * frequency_hz * sample_period));
}

Eigen::MatrixXd continuous_dc_gain(const StateSpaceModel& model) {
  const StateSpaceModel m = checked(model, "continuous_dc_gain");
  if (m.a.rows() == 0) return m.d;
  const auto lu = checked_lu(m.a, "continuous_dc_gain", "A (an integrator has no DC gain)");
  return m.d - m.c * lu.solve(m.b);
}

Eigen::MatrixXd discrete_dc_gain(const StateSpaceModel& model) {
  const StateSpaceModel m = checked(model, "discrete_dc_gain");
  const Eigen::Index n = m.a.rows();
  if (n == 0) return m.d;
  const Eigen::MatrixXd i_minus_a = Eigen::MatrixXd::Identity(n, n) - m.a;
  const auto lu = checked_lu(i_minus_a, "discrete_dc_gain", "I − A (a pole at z = 1)");
  return m.c * lu.solve(m.b) + m.d;
}

DiscreteStateSpace::DiscreteStateSpace(const StateSpaceModel& discrete_model) {
  const StateSpaceModel m = checked(discrete_model, "DiscreteStateSpace");
  a_ = m.a;
  b_ = m.b;
  c_ = m.c;
  d_ = m.d;
  const Eigen::Index n = a_.rows();
  x_ = BoundedVector::Zero(n);
  x_next_ = BoundedVector::Zero(n);
  equilibrium_ = Eigen::MatrixXd::Zero(n, m.b.cols());
  has_equilibrium_ = true;
  if (n > 0) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(n, n) - m.a);
    has_equilibrium_ = lu.rcond() > 1e-12;
    if (has_equilibrium_) equilibrium_ = lu.solve(m.b);
  }
}

bool DiscreteStateSpace::step(const Eigen::Ref<const Eigen::VectorXd>& u,
                              Eigen::Ref<Eigen::VectorXd> y) noexcept {
  if (!u.allFinite()) {
    y.setConstant(std::numeric_limits<double>::quiet_NaN());
    return false;
  }
  y.noalias() = c_ * x_;
  y.noalias() += d_ * u;
  x_next_.noalias() = a_ * x_;
  x_next_.noalias() += b_ * u;
  x_ = x_next_;
  return true;
}

bool DiscreteStateSpace::set_steady_state(const Eigen::Ref<const Eigen::VectorXd>& u) noexcept {
  if (!has_equilibrium_ || !u.allFinite()) return false;
  x_.noalias() = equilibrium_ * u;
  return true;
}

}  // namespace servoflow::systems
