#include <motor/third_order_motor.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <complex>
#include <random>
#include <vector>

namespace {

using servoflow::motor::ThirdOrderMotor;
using servoflow::motor::ThirdOrderMotorParams;
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

std::vector<std::complex<double>> sorted_eigenvalues(const Matrix3& m) {
  Eigen::EigenSolver<Matrix3> es(m);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(), es.eigenvalues().data() + 3);
  std::sort(ev.begin(), ev.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return ev;
}

TEST(ThirdOrderMotor, PaperStateMatrixAndEigenvalues) {
  const ThirdOrderMotor motor;  // Table I
  const Matrix3& a = motor.a();
  EXPECT_DOUBLE_EQ(a(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(a(1, 2), 1.0);
  EXPECT_NEAR(a(2, 0), 0.0, 1e-12);
  EXPECT_NEAR(a(2, 1), -5000.0, 1e-9);
  EXPECT_NEAR(a(2, 2), -110.0, 1e-11);
  EXPECT_EQ(motor.b(), Vector3::UnitZ());

  // Paper: 0, -55 ± 44.441j (printed to 3 decimals).
  const auto ev = sorted_eigenvalues(a);
  EXPECT_NEAR(std::abs(ev[0]), 0.0, 1e-9);
  EXPECT_NEAR(ev[1].real(), -55.0, 1e-9);
  EXPECT_NEAR(ev[1].imag(), 44.441, 5e-4);
  EXPECT_NEAR(ev[2].real(), -55.0, 1e-9);
  EXPECT_NEAR(ev[2].imag(), -44.441, 5e-4);
}

TEST(ThirdOrderMotor, ControllabilityMatrixMatchesPaper) {
  const ThirdOrderMotor motor;
  const Matrix3 c = motor.controllability_matrix();
  Matrix3 paper;
  paper << 0, 0, 1, 0, 1, -110, 1, -110, 7100;
  EXPECT_LT((c - paper).norm(), 1e-9);
  EXPECT_NEAR(c.determinant(), -1.0, 1e-9);
}

TEST(ThirdOrderMotor, PaperClosedLoopPolesWithGainsOnInput) {
  const ThirdOrderMotor motor;
  const Vector3 k(100.0, 16.0, 0.0);
  const Matrix3 acl = motor.a() - motor.b() * k.transpose();
  EXPECT_NEAR(acl(2, 0), -100.0, 1e-12);
  EXPECT_NEAR(acl(2, 1), -5016.0, 1e-9);
  // Paper: -0.0199, -54.99 ± 44.6083j.
  const auto ev = sorted_eigenvalues(acl);
  EXPECT_NEAR(ev[0].real(), -0.0199, 5e-5);
  EXPECT_NEAR(ev[0].imag(), 0.0, 1e-12);
  EXPECT_NEAR(ev[1].real(), -54.99, 5e-3);
  EXPECT_NEAR(ev[1].imag(), 44.6083, 5e-4);
  EXPECT_NEAR(ev[2].imag(), -44.6083, 5e-4);
}

TEST(ThirdOrderMotor, InputGainAndDisturbanceClosedForms) {
  const ThirdOrderMotor motor;
  EXPECT_NEAR(motor.input_gain(), 4000.0, 1e-9);
  EXPECT_NEAR(motor.volts_to_input(2.5), 10000.0, 1e-8);
  EXPECT_NEAR(motor.input_to_volts(4000.0), 1.0, 1e-12);
  // d3 = -(400 τ + 4 τ̇).
  EXPECT_NEAR(motor.torque_gain(), -400.0, 1e-9);
  EXPECT_NEAR(motor.torque_rate_gain(), -4.0, 1e-12);
  EXPECT_NEAR(motor.disturbance3(2.0, -3.0), -(800.0 - 12.0), 1e-9);
  const Vector3 d = motor.disturbance(1.0, 1.0);
  EXPECT_EQ(d(0), 0.0);
  EXPECT_EQ(d(1), 0.0);
  EXPECT_NEAR(d(2), -404.0, 1e-9);
}

// Second derivation: from the motor's own mechanical and electrical equations (motor side),
//   Jm ω̇m + Bm ωm = Km i - r τ,   L di/dt = v - R i - Kb ωm,   θ = r θm,
// differentiate θ̈ once more and compare with the third row of A x + b u + d.
TEST(ThirdOrderMotor, MatchesMotorSideEquations) {
  ThirdOrderMotorParams p;
  p.R = 0.7;
  p.L = 2.3e-3;
  p.Jm = 3e-5;
  p.Bm = 4e-4;
  p.Km = 0.05;
  p.Kb = 0.045;  // Km != Kb so a swapped constant shows
  p.r = 0.1;
  const ThirdOrderMotor motor(p);
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int n = 0; n < 100; ++n) {
    const double theta = u(rng);
    const double omega = u(rng);   // load speed
    const double i = u(rng);       // armature current
    const double v = 5.0 * u(rng);
    const double tau = u(rng);
    const double tau_dot = 10.0 * u(rng);

    const double wm = omega / p.r;
    const double dwm = (p.Km * i - p.r * tau - p.Bm * wm) / p.Jm;
    const double di = (v - p.R * i - p.Kb * wm) / p.L;
    const double ddwm = (p.Km * di - p.r * tau_dot - p.Bm * dwm) / p.Jm;
    const Vector3 x(theta, omega, p.r * dwm);

    const Vector3 dx = motor.derivative(x, v, tau, tau_dot);
    EXPECT_NEAR(dx(0), x(1), 1e-12);
    EXPECT_NEAR(dx(1), x(2), 1e-12);
    EXPECT_NEAR(dx(2), p.r * ddwm, 1e-8 * std::abs(p.r * ddwm) + 1e-8);
    EXPECT_NEAR(motor.current(x, tau), i, 1e-10);
  }
}

TEST(ThirdOrderMotor, RejectsBadParameters) {
  ThirdOrderMotorParams p;
  p.L = 0.0;
  EXPECT_THROW(ThirdOrderMotor{p}, std::invalid_argument);
  p = ThirdOrderMotorParams{};
  p.Bm = -1.0;
  EXPECT_THROW(ThirdOrderMotor{p}, std::invalid_argument);
  p = ThirdOrderMotorParams{};
  p.Bm = 0.0;  // an undamped rotor is a valid model
  EXPECT_NO_THROW(ThirdOrderMotor{p});
}

}  // namespace
