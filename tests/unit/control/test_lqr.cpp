#include <control/lqr.hpp>
#include <motor/third_order_motor.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

namespace {

using servoflow::control::lqr;
using servoflow::control::solve_continuous_lyapunov;

double riccati_relative_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                                 const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                 const Eigen::MatrixXd& p) {
  // Recomputed here rather than trusting the solver's own figure.
  const Eigen::MatrixXd psp = p * b * r.inverse() * b.transpose() * p;
  const Eigen::MatrixXd atp = a.transpose() * p;
  return (atp + p * a - psp + q).norm() / (atp.norm() + (p * a).norm() + psp.norm() + q.norm());
}

double expect_valid_lqr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  const auto res = lqr(a, b, q, r);
  const double residual = riccati_relative_residual(a, b, q, r, res.p);
  EXPECT_LT(residual, 1e-9);
  EXPECT_LT((res.p - res.p.transpose()).norm(), 1e-12 * (1.0 + res.p.norm()));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(res.p);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  const Eigen::MatrixXd k_expected = r.inverse() * b.transpose() * res.p;
  EXPECT_LT((res.k - k_expected).norm(), 1e-9 * (1.0 + k_expected.norm()));
  Eigen::EigenSolver<Eigen::MatrixXd> cl(a - b * res.k, false);
  EXPECT_LT(cl.eigenvalues().real().maxCoeff(), 0.0);
  return residual;
}

TEST(Lqr, ScalarClosedForm) {
  // a p + p a - p² b²/r + q = 0  =>  p = r (a + sqrt(a² + b² q / r)) / b².
  for (double a : {-2.0, 0.0, 1.5, 10.0}) {
    const double b = 2.0;
    const double q = 3.0;
    const double r = 0.5;
    const double p = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    const auto res = lqr(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                         Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    EXPECT_NEAR(res.p(0, 0), p, 1e-12 * p) << "a=" << a;
    EXPECT_NEAR(res.k(0, 0), b * p / r, 1e-12 * b * p / r) << "a=" << a;
    EXPECT_NEAR(res.poles(0).real(), -std::sqrt(a * a + b * b * q / r), 1e-10) << "a=" << a;
  }
}

TEST(Lqr, DoubleIntegratorClosedForm) {
  // ẍ = u, Q = I, R = 1: P = [[√3, 1], [1, √3]], k = [1, √3].
  Eigen::MatrixXd a(2, 2);
  a << 0, 1, 0, 0;
  Eigen::MatrixXd b(2, 1);
  b << 0, 1;
  const auto res = lqr(a, b, Eigen::MatrixXd::Identity(2, 2), Eigen::MatrixXd::Identity(1, 1));
  const double s3 = std::sqrt(3.0);
  EXPECT_NEAR(res.p(0, 0), s3, 1e-12);
  EXPECT_NEAR(res.p(0, 1), 1.0, 1e-12);
  EXPECT_NEAR(res.p(1, 0), 1.0, 1e-12);
  EXPECT_NEAR(res.p(1, 1), s3, 1e-12);
  EXPECT_NEAR(res.k(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(res.k(0, 1), s3, 1e-12);
}

TEST(Lqr, PaperMotorModel) {
  // The third-order motor of Eq. (20) has a pole at the origin; LQR must move it left.
  const servoflow::motor::ThirdOrderMotor motor;
  const Eigen::MatrixXd a = motor.a();
  const Eigen::MatrixXd b = motor.b();
  const Eigen::MatrixXd q = Eigen::Vector3d(1e4, 1.0, 1e-4).asDiagonal();
  expect_valid_lqr(a, b, q, Eigen::MatrixXd::Constant(1, 1, 1.0));
  expect_valid_lqr(a, b, q, Eigen::MatrixXd::Constant(1, 1, 1e-6));
}

TEST(Lqr, RandomMultiInputSystems) {
  std::mt19937 rng(2718);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 7;
    const int m = 1 + trial % 3;
    Eigen::MatrixXd a(n, n), b(n, m), lq(n, n), lr(m, m);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a(i, j) = 1.5 * normal(rng);  // typically unstable
      for (int j = 0; j < m; ++j) b(i, j) = normal(rng);
      for (int j = 0; j < n; ++j) lq(i, j) = normal(rng);
    }
    for (int i = 0; i < m; ++i) {
      for (int j = 0; j < m; ++j) lr(i, j) = normal(rng);
    }
    const Eigen::MatrixXd q = lq * lq.transpose() + 1e-3 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd r = lr * lr.transpose() + 0.1 * Eigen::MatrixXd::Identity(m, m);
    SCOPED_TRACE("trial " + std::to_string(trial));
    worst = std::max(worst, expect_valid_lqr(a, b, q, r));
  }
  std::cout << "[ lqr      ] worst relative Riccati residual over 30 random systems: " << worst
            << "\n";
}

TEST(Lqr, LyapunovSolverResidual) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int n = 1; n <= 8; ++n) {
    Eigen::MatrixXd f(n, n), c(n, n);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        f(i, j) = normal(rng);
        c(i, j) = normal(rng);
      }
    }
    // Shift to make F stable; C symmetric.
    f -= (Eigen::EigenSolver<Eigen::MatrixXd>(f, false).eigenvalues().real().maxCoeff() + 0.5) *
         Eigen::MatrixXd::Identity(n, n);
    c = (c + c.transpose()).eval();  // eval: transpose aliases c
    const Eigen::MatrixXd x = solve_continuous_lyapunov(f, c);
    const Eigen::MatrixXd res = f.transpose() * x + x * f + c;
    EXPECT_LT(res.norm(), 1e-10 * (1.0 + c.norm() + f.norm() * x.norm())) << "n=" << n;
  }
}

TEST(Lqr, RejectsUnstabilisableAndBadInputs) {
  // Unstable mode (eigenvalue +1) that the input cannot reach.
  Eigen::MatrixXd a(2, 2);
  a << 1, 0, 0, -1;
  Eigen::MatrixXd b(2, 1);
  b << 0, 1;
  const Eigen::MatrixXd q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd r = Eigen::MatrixXd::Identity(1, 1);
  EXPECT_THROW(lqr(a, b, q, r), std::invalid_argument);

  // Marginal mode, unobservable in Q and uncontrollable: the Hamiltonian is singular.
  EXPECT_THROW(lqr(Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                   Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Identity(1, 1)),
               std::invalid_argument);

  Eigen::MatrixXd a_ok(2, 2);
  a_ok << 0, 1, 0, 0;
  EXPECT_THROW(lqr(a_ok, b, q, -r), std::invalid_argument);             // R not positive
  EXPECT_THROW(lqr(a_ok, b, Eigen::MatrixXd::Identity(3, 3), r), std::invalid_argument);
  Eigen::MatrixXd q_asym = q;
  q_asym(0, 1) = 0.5;
  EXPECT_THROW(lqr(a_ok, b, q_asym, r), std::invalid_argument);
}

}  // namespace
