#include <estimation/kalman_filter.hpp>

#include <Eigen/Eigenvalues>

#include <stdexcept>
#include <string>

#include <systems/discretisation.hpp>

namespace servoflow::estimation {
namespace {

void expect(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* who,
            const char* name) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string(who) + ": " + name + " is " +
                                std::to_string(m.rows()) + "x" + std::to_string(m.cols()) +
                                ", expected " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  }
  if (!m.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": " + name + " has a non-finite entry");
  }
}

// Symmetric (to rounding) and with eigenvalues >= −tol·scale (semidefinite) or > 0 (definite).
void expect_covariance(const Eigen::MatrixXd& m, bool definite, const char* who,
                       const char* name) {
  const double scale = 1.0 + m.cwiseAbs().maxCoeff();
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    throw std::invalid_argument(std::string(who) + ": " + name + " must be symmetric");
  }
  const double lowest =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (definite ? !(lowest > 0.0) : lowest < -1e-12 * scale) {
    throw std::invalid_argument(std::string(who) + ": " + name + " must be positive " +
                                (definite ? "definite" : "semidefinite") +
                                " (smallest eigenvalue " + std::to_string(lowest) + ")");
  }
}

}  // namespace

KalmanModel checked(const KalmanModel& model, const char* who) {
  KalmanModel m = model;
  const Eigen::Index n = m.a.rows();
  if (n == 0) throw std::invalid_argument(std::string(who) + ": A is empty");
  if (m.b.size() == 0) m.b.resize(n, 0);
  const Eigen::Index p = m.c.rows();
  if (p == 0) throw std::invalid_argument(std::string(who) + ": C has no rows (no measurement)");
  expect(m.a, n, n, who, "A");
  expect(m.b, n, m.b.cols(), who, "B");
  expect(m.c, p, n, who, "C");
  expect(m.q, n, n, who, "Q");
  expect(m.r, p, p, who, "R");
  expect_covariance(m.q, false, who, "Q");
  expect_covariance(m.r, true, who, "R");
  return m;
}

KalmanModel discretise(const ContinuousKalmanModel& model, double sample_period) {
  // Qc has Q's shape and properties, so the same checks apply (reported as "Q").
  const KalmanModel m = checked({model.a, model.b, model.c, model.qc, model.r},
                                "discretise(ContinuousKalmanModel)");
  const Eigen::Index n = m.a.rows();
  const bool has_inputs = m.b.cols() > 0;
  // The state-space discretisation wants >= 1 input: a zero column stands in for none.
  const systems::StateSpaceModel zoh = systems::discretise_zoh(
      {m.a, has_inputs ? m.b : Eigen::MatrixXd::Zero(n, 1), m.c, {}}, sample_period);
  KalmanModel d;
  d.a = zoh.a;
  d.b = has_inputs ? zoh.b : Eigen::MatrixXd(n, 0);
  d.c = m.c;
  d.q = systems::discretise_process_noise(m.a, m.q, sample_period);
  d.r = m.r;
  return d;
}

}  // namespace servoflow::estimation
