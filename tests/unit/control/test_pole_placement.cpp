#include <control/pole_placement.hpp>
#include <motor/third_order_motor.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <random>
#include <vector>

namespace {

using servoflow::control::place_poles;
using Complex = std::complex<double>;

std::vector<Complex> eigenvalues(const Eigen::MatrixXd& m) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(m);
  const Eigen::VectorXcd ev = es.eigenvalues();
  return std::vector<Complex>(ev.data(), ev.data() + ev.size());
}

// Largest distance between the requested poles and the matrix's eigenvalues under a greedy
// nearest-neighbour matching, relative to the poles' magnitude.
double max_pole_mismatch(const std::vector<Complex>& wanted, std::vector<Complex> got) {
  double worst = 0.0;
  for (const Complex& p : wanted) {
    auto it = std::min_element(got.begin(), got.end(), [&](Complex a, Complex b) {
      return std::abs(a - p) < std::abs(b - p);
    });
    worst = std::max(worst, std::abs(*it - p) / (1.0 + std::abs(p)));
    got.erase(it);
  }
  return worst;
}

TEST(PolePlacement, RecoversThePaperGainsFromTheirPoles) {
  const servoflow::motor::ThirdOrderMotor motor;
  const Eigen::MatrixXd a = motor.a();
  const Eigen::VectorXd b = motor.b();
  const Eigen::Vector3d k_paper(100.0, 16.0, 0.0);

  // Exact closed-loop poles of the paper's design -> the same k back.
  const std::vector<Complex> poles = eigenvalues(a - b * k_paper.transpose());
  const Eigen::VectorXd k = place_poles(a, b, poles);
  ASSERT_EQ(k.size(), 3);
  EXPECT_NEAR(k(0), 100.0, 1e-6);
  EXPECT_NEAR(k(1), 16.0, 1e-6);
  EXPECT_NEAR(k(2), 0.0, 1e-9);

  // The poles as printed in the paper (4-5 significant digits) give k to that precision:
  // k0 = -λ1|λ2|² is 0.3 % uncertain from the rounding of λ1 alone.
  const std::vector<Complex> printed = {{-0.0199, 0.0}, {-54.99, 44.6083}, {-54.99, -44.6083}};
  const Eigen::VectorXd kp = place_poles(a, b, printed);
  EXPECT_NEAR(kp(0), 100.0, 0.5);
  EXPECT_NEAR(kp(1), 16.0, 1.0);
  EXPECT_NEAR(kp(2), 0.0, 0.02);
}

TEST(PolePlacement, RandomControllableSystemsGetTheRequestedPoles) {
  std::mt19937 rng(31337);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.2, 5.0);
  double worst = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 6;
    Eigen::MatrixXd a(n, n);
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) {
      b(i) = normal(rng);
      for (int j = 0; j < n; ++j) a(i, j) = normal(rng);
    }
    std::vector<Complex> poles;
    while (static_cast<int>(poles.size()) < n) {
      if (n - static_cast<int>(poles.size()) >= 2 && (trial + poles.size()) % 2 == 0) {
        const Complex p(-uni(rng), uni(rng));
        poles.push_back(p);
        poles.push_back(std::conj(p));
      } else {
        poles.emplace_back(-uni(rng), 0.0);
      }
    }
    const Eigen::VectorXd k = place_poles(a, b, poles);
    worst = std::max(worst, max_pole_mismatch(poles, eigenvalues(a - b * k.transpose())));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST(PolePlacement, RejectsUncontrollableSystems) {
  // The second mode has no input.
  Eigen::MatrixXd a(2, 2);
  a << -1.0, 0.0, 0.0, -2.0;
  Eigen::VectorXd b(2);
  b << 1.0, 0.0;
  const std::vector<Complex> poles = {{-3.0, 0.0}, {-4.0, 0.0}};
  EXPECT_THROW(place_poles(a, b, poles), std::invalid_argument);

  // Two identical modes driven by the same input cannot be separated either.
  Eigen::MatrixXd a2 = Eigen::MatrixXd::Identity(2, 2);
  Eigen::VectorXd b2(2);
  b2 << 1.0, 1.0;
  EXPECT_THROW(place_poles(a2, b2, poles), std::invalid_argument);
}

TEST(PolePlacement, RejectsBadPoleSetsAndSizes) {
  const servoflow::motor::ThirdOrderMotor motor;
  const Eigen::MatrixXd a = motor.a();
  const Eigen::VectorXd b = motor.b();
  // A complex pole without its conjugate.
  EXPECT_THROW(place_poles(a, b, {{-1.0, 0.0}, {-2.0, 1.0}, {-2.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(place_poles(a, b, {{-1.0, 0.0}, {-2.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(place_poles(a, Eigen::VectorXd::Ones(2), {{-1.0, 0.0}, {-2.0, 0.0}, {-3.0, 0.0}}),
               std::invalid_argument);
}

}  // namespace
