#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <gtest/gtest.h>

#include <motor/dc_motor.hpp>

namespace {

using servoflow::motor::DcMotor;
using servoflow::motor::DcMotorParams;
using servoflow::motor::DcMotorState;

// The two-link paper's motor, spelled out so the test does not depend on the struct defaults.
DcMotorParams paper_motor() {
  DcMotorParams p;
  p.resistance = 0.1;
  p.inductance = 1e-3;
  p.torque_constant = 0.02;
  p.back_emf_constant = 0.02;
  p.rotor_inertia = 1e-4;
  p.viscous_damping = 1e-3;
  p.gear_ratio = 0.02;
  return p;
}

DcMotorState simulate(const DcMotor& m, DcMotorState x, double v, double tau, double t_end,
                      double h) {
  const int n = static_cast<int>(std::lround(t_end / h));
  for (int k = 0; k < n; ++k) x = m.step(x, v, tau, h);
  return x;
}

TEST(DcMotor, SteadyStateSpeedMatchesClosedForm) {
  const DcMotor m(paper_motor());
  const double v = 12.0, tau = 0.5;
  // Closed form for the paper motor: ωm = (0.02 v − 0.1·0.02 τ) / (0.02² + 0.1·1e-3)
  //                                      = 40 v − 4 τ = 478 rad/s.
  const double w_expected = (0.02 * v - 0.1 * 0.02 * tau) / (0.02 * 0.02 + 0.1 * 1e-3);
  EXPECT_NEAR(w_expected, 478.0, 1e-12);
  const auto x = simulate(m, DcMotorState{}, v, tau, 1.0, 1e-5);
  EXPECT_NEAR(x.motor_speed, w_expected, 1e-8 * w_expected);
  EXPECT_NEAR(x.current, (v - 0.02 * w_expected) / 0.1, 1e-8);
  EXPECT_NEAR(m.load_speed(x), 0.02 * w_expected, 1e-9);
  // Load-side Eq. (17) at rest: (R Bm + Km Kb) θ̇ = r Km v − r² R τ  →  θ̇ = 0.8 v − 0.08 τ.
  EXPECT_NEAR(m.load_speed(x), 0.8 * v - 0.08 * tau, 1e-9);
  const auto ss = m.steady_state(v, tau);
  EXPECT_NEAR(ss.motor_speed, w_expected, 1e-12);
  EXPECT_NEAR(ss.current, x.current, 1e-8);
  EXPECT_NEAR(ss.load_speed, m.load_speed(x), 1e-9);
}

TEST(DcMotor, LockedRotorCurrentRisesWithElectricalTimeConstant) {
  auto p = paper_motor();
  p.rotor_inertia = 1e9;  // the rotor cannot move in 10 ms: back-emf stays ~0
  const DcMotor m(p);
  EXPECT_DOUBLE_EQ(m.electrical_time_constant(), 0.01);
  const double v = 6.0, h = 1e-5;
  DcMotorState x;
  for (int k = 1; k <= 3000; ++k) {
    x = m.step(x, v, 0.0, h);
    if (k % 1000 == 0) {
      const double t = k * h;
      const double expected = v / 0.1 * (1.0 - std::exp(-t / 0.01));
      ASSERT_NEAR(x.current, expected, 1e-9 * 60.0) << "t=" << t;
    }
  }
}

TEST(DcMotor, ZeroInductanceMakesCurrentAlgebraicAndSpeedFirstOrder) {
  auto p = paper_motor();
  p.inductance = 0.0;
  const DcMotor m(p);
  ASSERT_TRUE(m.current_is_algebraic());
  // τm = Jm R / (Km Kb + R Bm) = 1e-5 / 5e-4 = 0.02 s.
  EXPECT_NEAR(m.mechanical_time_constant(), 0.02, 1e-15);
  const double v = 5.0, h = 1e-4;
  const double w_ss = 40.0 * v;
  DcMotorState x;
  for (int k = 1; k <= 1000; ++k) {
    x = m.step(x, v, 0.0, h);
    const double t = k * h;
    ASSERT_NEAR(x.motor_speed, w_ss * (1.0 - std::exp(-t / 0.02)), 1e-9 * w_ss) << t;
    ASSERT_NEAR(x.current, (v - 0.02 * x.motor_speed) / 0.1, 1e-12);
  }
  EXPECT_EQ(m.derivative(x, v, 0.0).current_rate, 0.0);

  // A small inductance approaches the L = 0 model (difference of order L/R / τm = 5e-4).
  auto p_small = paper_motor();
  p_small.inductance = 1e-5;
  const DcMotor m_small(p_small);
  const auto a = simulate(m, DcMotorState{}, v, 0.0, 0.05, 1e-6);
  const auto b = simulate(m_small, DcMotorState{}, v, 0.0, 0.05, 1e-6);
  EXPECT_NEAR(a.motor_speed, b.motor_speed, 1e-3 * w_ss);
  EXPECT_GT(std::abs(a.motor_speed - b.motor_speed), 0.0);
}

TEST(DcMotor, Rk4IsFourthOrder) {
  const DcMotor m(paper_motor());
  const double v = 10.0, tau = 0.3, t_end = 0.1;
  const auto ref = simulate(m, DcMotorState{}, v, tau, t_end, 1e-6);
  auto error = [&](double h) {
    const auto x = simulate(m, DcMotorState{}, v, tau, t_end, h);
    // Each component relative to its scale at the end.
    return std::max({std::abs(x.current - ref.current) / std::abs(ref.current),
                     std::abs(x.motor_angle - ref.motor_angle) / std::abs(ref.motor_angle),
                     std::abs(x.motor_speed - ref.motor_speed) / std::abs(ref.motor_speed)});
  };
  const double e1 = error(1e-3), e2 = error(5e-4), e3 = error(2.5e-4);
  EXPECT_GT(e1, 1e-9);  // coarse enough that the error is not rounding
  EXPECT_NEAR(e1 / e2, 16.0, 1.5) << e1 << " " << e2;
  EXPECT_NEAR(e2 / e3, 16.0, 1.5) << e2 << " " << e3;
}

TEST(DcMotor, LoadSideThirdOrderDynamicsMatchEq17) {
  const DcMotor m(paper_motor());
  // Eq. (17) coefficients, computed here from the paper's numbers:
  // θ⃛ = −(R Bm + Km Kb)/(Jm L)·θ̇ − (Jm R + L Bm)/(Jm L)·θ̈ + r Km/(Jm L)·v
  //      − r² R/(Jm L)·τ − r² L/(Jm L)·τ̇
  const double JL = 1e-4 * 1e-3;
  const double a1 = (0.1 * 1e-3 + 0.02 * 0.02) / JL;
  const double a2 = (1e-4 * 0.1 + 1e-3 * 1e-3) / JL;
  const double bv = 0.02 * 0.02 / JL;
  const double c_tau = 0.02 * 0.02 * 0.1 / JL;
  const double c_taudot = 0.02 * 0.02 * 1e-3 / JL;
  // Closed forms of the paper's state space (docs/papers.md): A row 3 = [0, −5000, −110], u = 4000 v, d3 = −(400τ + 4τ̇).
  EXPECT_NEAR(a1, 5000.0, 1e-9);
  EXPECT_NEAR(a2, 110.0, 1e-10);
  EXPECT_NEAR(bv, 4000.0, 1e-9);
  EXPECT_NEAR(c_tau, 400.0, 1e-10);
  EXPECT_NEAR(c_taudot, 4.0, 1e-12);

  // At varied states and inputs, take the model's load acceleration θ̈(x, v, τ) and its time
  // derivative along the motion (a directional central difference: exact for a linear model up
  // to rounding), then check Eq. (17) holds.
  const double states[][6] = {
      // i, θm, ωm, v, τ, τ̇
      {0.0, 0.0, 0.0, 12.0, 0.0, 0.0},     {3.0, 1.0, 100.0, -5.0, 0.7, 2.0},
      {-20.0, -4.0, -300.0, 24.0, -1.5, -30.0}, {50.0, 10.0, 900.0, 0.0, 2.5, 0.5},
      {1.0, 0.0, -50.0, 3.0, 9.81, 100.0}};
  for (const auto& s : states) {
    const DcMotorState x{s[0], s[1], s[2]};
    const double v = s[3], tau = s[4], tau_dot = s[5];
    const auto dx = m.derivative(x, v, tau);
    const double eps = 1e-6;
    auto shifted = [&](double e) {
      return DcMotorState{x.current + e * dx.current_rate, x.motor_angle + e * dx.motor_speed,
                          x.motor_speed + e * dx.motor_acceleration};
    };
    const double jerk = (m.load_acceleration(shifted(eps), v, tau + eps * tau_dot) -
                         m.load_acceleration(shifted(-eps), v, tau - eps * tau_dot)) /
                        (2 * eps);
    const double th_d = m.load_speed(x);
    const double th_dd = m.load_acceleration(x, v, tau);
    const double rhs = -a1 * th_d - a2 * th_dd + bv * v - c_tau * tau - c_taudot * tau_dot;
    const double scale = std::abs(a1 * th_d) + std::abs(a2 * th_dd) + std::abs(bv * v) +
                         std::abs(c_tau * tau) + std::abs(c_taudot * tau_dot) + 1.0;
    EXPECT_NEAR(jerk, rhs, 1e-7 * scale) << "state i=" << s[0] << " w=" << s[2];
  }
}

TEST(DcMotor, TimeResponseMatchesEq17SolvedByMatrixExponential) {
  const DcMotor m(paper_motor());
  const double v = 8.0, tau = 1.2;
  // Eq. (17) in state form x = (θ, θ̇, θ̈), constant τ: ẋ = A x + b·(4000 v − 400 τ).
  Eigen::Matrix4d Z = Eigen::Matrix4d::Zero();
  Z(0, 1) = 1.0;
  Z(1, 2) = 1.0;
  Z(2, 1) = -5000.0;
  Z(2, 2) = -110.0;
  Z(2, 3) = 4000.0 * v - 400.0 * tau;
  // From rest with i = 0 the load acceleration is −r² τ / Jm = −4 τ.
  const Eigen::Vector4d z0(0.0, 0.0, -4.0 * tau, 1.0);
  DcMotorState x;
  const double h = 1e-5;
  int k = 0;
  for (double t_check : {0.01, 0.05, 0.2}) {
    for (; k < std::lround(t_check / h); ++k) x = m.step(x, v, tau, h);
    const Eigen::Matrix4d Phi = (Z * t_check).exp();
    const Eigen::Vector4d z = Phi * z0;
    EXPECT_NEAR(m.load_angle(x), z(0), 1e-9 * (1.0 + std::abs(z(0)))) << t_check;
    EXPECT_NEAR(m.load_speed(x), z(1), 1e-9 * (1.0 + std::abs(z(1)))) << t_check;
    EXPECT_NEAR(m.load_acceleration(x, v, tau), z(2), 1e-8 * (1.0 + std::abs(z(2)))) << t_check;
  }
}

TEST(DcMotor, PowerBalancesInstantaneouslyAndOverARun) {
  const DcMotor m(paper_motor());
  const double R = 0.1, L = 1e-3, Jm = 1e-4, Bm = 1e-3, r = 0.02;
  // Pointwise: v i = R i² + L i di/dt + Jm ω ω̇ + Bm ω² + r τ ω (Km = Kb).
  const double cases[][5] = {{2.0, 0.0, 150.0, 12.0, 0.4}, {-7.0, 1.0, -40.0, -3.0, 2.0},
                             {0.3, 5.0, 600.0, 24.0, -1.0}};
  for (const auto& c : cases) {
    const DcMotorState x{c[0], c[1], c[2]};
    const double v = c[3], tau = c[4];
    const auto dx = m.derivative(x, v, tau);
    const double p_in = v * x.current;
    const double p_out = R * x.current * x.current + L * x.current * dx.current_rate +
                         Jm * x.motor_speed * dx.motor_acceleration +
                         Bm * x.motor_speed * x.motor_speed + r * tau * x.motor_speed;
    EXPECT_NEAR(p_in, p_out, 1e-10 * (std::abs(p_in) + 1.0));
  }

  // Integrated over a run with a varying voltage and load (trapezoid on the step ends; the
  // inputs are held per step): energy in = heat + friction + load work + stored energy change.
  const double h = 1e-5;
  DcMotorState x;
  double e_in = 0, e_heat = 0, e_fric = 0, e_load = 0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * h;
    const double v = 12.0 * std::sin(30.0 * t) + 3.0;
    const double tau = 0.5 * std::cos(11.0 * t);
    const auto y = m.step(x, v, tau, h);
    e_in += 0.5 * h * v * (x.current + y.current);
    e_heat += 0.5 * h * R * (x.current * x.current + y.current * y.current);
    e_fric += 0.5 * h * Bm * (x.motor_speed * x.motor_speed + y.motor_speed * y.motor_speed);
    e_load += 0.5 * h * r * tau * (x.motor_speed + y.motor_speed);
    x = y;
  }
  const double stored = 0.5 * L * x.current * x.current + 0.5 * Jm * x.motor_speed * x.motor_speed;
  EXPECT_GT(e_in, 1.0);
  EXPECT_NEAR(e_in, e_heat + e_fric + e_load + stored, 1e-7 * e_in);
}

TEST(DcMotor, LoadSideIsGearRatioTimesMotorSide) {
  const DcMotor m(paper_motor());
  const DcMotorState x{1.0, 50.0, -25.0};
  EXPECT_DOUBLE_EQ(m.load_angle(x), 1.0);
  EXPECT_DOUBLE_EQ(m.load_speed(x), -0.5);
  EXPECT_DOUBLE_EQ(m.motor_torque(x), 0.02);
}

TEST(DcMotor, BadInputsLeaveStateUnchanged) {
  const DcMotor m(paper_motor());
  const DcMotorState x{1.0, 2.0, 3.0};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& y : {m.step(x, nan, 0.0, 1e-4), m.step(x, 1.0, nan, 1e-4),
                        m.step(x, 1.0, 0.0, 0.0), m.step(x, 1.0, 0.0, -1e-4),
                        m.step(x, std::numeric_limits<double>::infinity(), 0.0, 1e-4)}) {
    EXPECT_EQ(y.current, x.current);
    EXPECT_EQ(y.motor_angle, x.motor_angle);
    EXPECT_EQ(y.motor_speed, x.motor_speed);
  }
}

TEST(DcMotor, RejectsNonPhysicalParameters) {
  auto bad = [](auto mutate) {
    auto p = paper_motor();
    mutate(p);
    return p;
  };
  EXPECT_THROW(DcMotor(bad([](DcMotorParams& p) { p.resistance = 0.0; })), std::invalid_argument);
  EXPECT_THROW(DcMotor(bad([](DcMotorParams& p) { p.inductance = -1e-3; })),
               std::invalid_argument);
  EXPECT_THROW(DcMotor(bad([](DcMotorParams& p) { p.rotor_inertia = 0.0; })),
               std::invalid_argument);
  EXPECT_THROW(DcMotor(bad([](DcMotorParams& p) { p.torque_constant = std::nan(""); })),
               std::invalid_argument);
  EXPECT_THROW(DcMotor(bad([](DcMotorParams& p) { p.gear_ratio = 0.0; })), std::invalid_argument);
  EXPECT_THROW(DcMotor(bad([](DcMotorParams& p) { p.viscous_damping = -1.0; })),
               std::invalid_argument);
  EXPECT_NO_THROW(DcMotor(bad([](DcMotorParams& p) { p.inductance = 0.0; })));
}

}  // namespace
