#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include <estimation/dare.hpp>

namespace {

using namespace servoflow::estimation;

// The plain Riccati recursion X ← AᵀXA − AᵀXB(R + BᵀXB)⁻¹BᵀXA + Q, iterated from X = Q: a
// second, independent (linearly convergent) method.
Eigen::MatrixXd riccati_recursion(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                  const Eigen::MatrixXd& q, const Eigen::MatrixXd& r, int steps) {
  Eigen::MatrixXd x = q;
  for (int i = 0; i < steps; ++i) {
    const Eigen::MatrixXd btxa = b.transpose() * x * a;
    x = a.transpose() * x * a - btxa.transpose() * (r + b.transpose() * x * b).inverse() * btxa + q;
    x = (0.5 * (x + x.transpose())).eval();
  }
  return x;
}

TEST(Dare, ScalarControlClosedForm) {
  // x = a² r x / (r + b² x) + q  ⇔  b² x² + (r(1 − a²) − q b²) x − q r = 0 (positive root).
  const double a = 1.2, b = 0.5, q = 2.0, r = 0.3;
  const double beta = r * (1 - a * a) - q * b * b;
  const double x = (-beta + std::sqrt(beta * beta + 4 * b * b * q * r)) / (2 * b * b);
  const DareResult res = solve_dare(Eigen::MatrixXd::Constant(1, 1, a),
                                    Eigen::MatrixXd::Constant(1, 1, b),
                                    Eigen::MatrixXd::Constant(1, 1, q),
                                    Eigen::MatrixXd::Constant(1, 1, r));
  ASSERT_TRUE(res.converged) << res.message;
  EXPECT_NEAR(res.x(0, 0), x, 1e-13 * x);
  EXPECT_NEAR(res.gain(0, 0), b * x * a / (r + b * b * x), 1e-13);
  EXPECT_LT(res.spectral_radius, 1.0);
  EXPECT_LT(res.relative_residual, 1e-15);
}

TEST(Dare, AgreesWithTheRiccatiRecursion) {
  Eigen::MatrixXd a(3, 3), b(3, 2), q(3, 3), r(2, 2);
  a << 1.1, 0.2, 0.0, -0.1, 0.9, 0.3, 0.05, 0.0, 1.02;
  b << 1, 0, 0.2, 1, 0, 0.5;
  q << 2, 0.3, 0, 0.3, 1, 0.1, 0, 0.1, 0.5;
  r << 1, 0.2, 0.2, 0.5;
  const DareResult res = solve_dare(a, b, q, r);
  ASSERT_TRUE(res.converged) << res.message;
  const Eigen::MatrixXd x = riccati_recursion(a, b, q, r, 5000);
  EXPECT_LT((res.x - x).norm(), 1e-14 * x.norm());  // measured 2.5e-16
  EXPECT_LT(res.relative_residual, 1e-15);          // measured 6e-17
  EXPECT_LE(res.iterations, 12);  // quadratic: a handful of doublings
  RecordProperty("doublings", res.iterations);
  RecordProperty("relative_residual", testing::PrintToString(res.relative_residual));
  RecordProperty("difference_to_recursion", testing::PrintToString((res.x - x).norm() / x.norm()));
}

TEST(Dare, ReportsWhatDoesNotConverge) {
  // An unstable mode B cannot reach: no stabilising solution.
  Eigen::MatrixXd a = Eigen::Vector2d(2.0, 0.5).asDiagonal();
  DareResult res = solve_dare(a, Eigen::Vector2d(0.0, 1.0), Eigen::MatrixXd::Identity(2, 2),
                              Eigen::MatrixXd::Identity(1, 1));
  EXPECT_FALSE(res.converged);
  EXPECT_FALSE(res.message.empty());
  // Q = 0 with an unstable A: the iteration stays at X = 0, which does not stabilise.
  res = solve_dare(Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Ones(1, 1),
                   Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Ones(1, 1));
  EXPECT_FALSE(res.converged);
  EXPECT_NE(res.message.find("not stabilising"), std::string::npos) << res.message;
  EXPECT_THROW(solve_dare(a, Eigen::Vector3d::Ones(), Eigen::MatrixXd::Identity(2, 2),
                          Eigen::MatrixXd::Identity(1, 1)),
               std::invalid_argument);
  EXPECT_THROW(solve_dare(a, Eigen::Vector2d::Ones(), Eigen::MatrixXd::Identity(2, 2),
                          -Eigen::MatrixXd::Identity(1, 1)),
               std::invalid_argument);
}

TEST(SteadyStateKalman, ScalarRandomWalkClosedForm) {
  // x⁺ = x + w, y = x + v: P = P − P²/(P + r) + q  ⇔  P² − q P − q r = 0.
  const double q = 0.1, r = 2.0;
  const double p = (q + std::sqrt(q * q + 4 * q * r)) / 2;
  const SteadyStateKalman k = steady_state_kalman(
      Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Constant(1, 1, q),
      Eigen::MatrixXd::Constant(1, 1, r));
  EXPECT_NEAR(k.prior_covariance(0, 0), p, 1e-14);
  EXPECT_NEAR(k.gain(0, 0), p / (p + r), 1e-14);
  EXPECT_NEAR(k.innovation_covariance(0, 0), p + r, 1e-14);
  EXPECT_NEAR(k.posterior_covariance(0, 0), p - q, 1e-14);  // P = M + q for A = 1
  EXPECT_NEAR(k.posterior_covariance(0, 0), p * r / (p + r), 1e-14);
}

TEST(SteadyStateKalman, UndetectableModelThrows) {
  // The unstable first state never reaches the measurement.
  const Eigen::MatrixXd a = Eigen::Vector2d(1.5, 0.5).asDiagonal();
  Eigen::MatrixXd c(1, 2);
  c << 0, 1;
  EXPECT_THROW(steady_state_kalman(a, c, Eigen::MatrixXd::Identity(2, 2),
                                   Eigen::MatrixXd::Identity(1, 1)),
               std::invalid_argument);
}

}  // namespace
