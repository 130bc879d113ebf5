#include <cmath>
#include <stdexcept>

#include <Eigen/LU>

#include <gtest/gtest.h>

#include <systems/discretisation.hpp>
#include <systems/state_space.hpp>

namespace {

using namespace servoflow::systems;

// e^M by a Taylor series after scaling by 2^-s (‖M/2^s‖ < 1/2), then squaring back: an
// independent check of the Padé-based exponential.
Eigen::MatrixXd exp_by_series(const Eigen::MatrixXd& m) {
  int s = 0;
  double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  while (norm > 0.5) {
    norm /= 2;
    ++s;
  }
  const Eigen::MatrixXd x = m / std::ldexp(1.0, s);
  Eigen::MatrixXd term = Eigen::MatrixXd::Identity(m.rows(), m.cols());
  Eigen::MatrixXd sum = term;
  for (int k = 1; k < 30; ++k) {
    term = term * x / k;
    sum += term;
  }
  for (int i = 0; i < s; ++i) sum = sum * sum;
  return sum;
}

TEST(Zoh, DoubleIntegratorClosedForm) {
  const double t = 0.01;
  StateSpaceModel m{Eigen::Matrix2d{{0, 1}, {0, 0}}, Eigen::Vector2d(0, 1),
                    Eigen::RowVector2d(1, 0), {}};
  const StateSpaceModel d = discretise_zoh(m, t);
  EXPECT_NEAR((d.a - Eigen::Matrix2d{{1, t}, {0, 1}}).norm(), 0.0, 1e-16);
  EXPECT_NEAR((d.b - Eigen::Vector2d(t * t / 2, t)).norm(), 0.0, 1e-17);
  EXPECT_EQ(d.c, m.c);
  EXPECT_EQ(d.d, Eigen::MatrixXd::Zero(1, 1));
}

TEST(Zoh, FirstOrderLagAndOscillatorClosedForms) {
  const double tau = 0.05, k = 3.0, t = 0.002;
  StateSpaceModel lag{Eigen::MatrixXd::Constant(1, 1, -1 / tau),
                      Eigen::MatrixXd::Constant(1, 1, k / tau), Eigen::MatrixXd::Ones(1, 1), {}};
  const StateSpaceModel d = discretise_zoh(lag, t);
  EXPECT_NEAR(d.a(0, 0), std::exp(-t / tau), 1e-15);
  EXPECT_NEAR(d.b(0, 0), k * -std::expm1(-t / tau), 1e-15);

  const double w = 40.0, wt = w * t;  // ẋ1 = ω x2, ẋ2 = −ω x1 + u
  StateSpaceModel osc{Eigen::Matrix2d{{0, w}, {-w, 0}}, Eigen::Vector2d(0, 1),
                      Eigen::RowVector2d(1, 0), {}};
  const StateSpaceModel e = discretise_zoh(osc, t);
  const Eigen::Matrix2d ad{{std::cos(wt), std::sin(wt)}, {-std::sin(wt), std::cos(wt)}};
  EXPECT_NEAR((e.a - ad).norm(), 0.0, 1e-15);
  const Eigen::Vector2d bd((1 - std::cos(wt)) / w, std::sin(wt) / w);
  EXPECT_NEAR((e.b - bd).norm(), 0.0, 1e-17);
}

TEST(Zoh, AgreesWithTheSeriesExponentialOfTheAugmentedMatrix) {
  Eigen::MatrixXd a(4, 4), b(4, 2);
  a << -2, 1, 0, 0.5, -1, -3, 2, 0, 0, 0.3, -0.5, 4, 1, 0, -4, -1;
  b << 1, 0, 0, 2, -1, 1, 0.5, 0;
  const double t = 0.3;  // ‖A T‖ ≈ 2.7: the Padé path scales and squares here
  const StateSpaceModel d = discretise_zoh({a, b, Eigen::MatrixXd::Identity(4, 4), {}}, t);
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(6, 6);
  aug.topLeftCorner(4, 4) = a * t;
  aug.topRightCorner(4, 2) = b * t;
  const Eigen::MatrixXd e = exp_by_series(aug);
  EXPECT_LT((d.a - e.topLeftCorner(4, 4)).norm(), 1e-13 * e.norm());
  EXPECT_LT((d.b - e.topRightCorner(4, 2)).norm(), 1e-13 * e.norm());
  // Bd = A⁻¹ (Ad − I) B for an invertible A.
  const Eigen::MatrixXd bd = a.fullPivLu().solve((d.a - Eigen::MatrixXd::Identity(4, 4)) * b);
  EXPECT_LT((d.b - bd).norm(), 1e-13 * bd.norm());
}

TEST(Zoh, PreservesTheDcGain) {
  Eigen::MatrixXd a(2, 2);
  a << -1, 2, -3, -4;
  const StateSpaceModel m{a, Eigen::Matrix<double, 2, 2>{{1, 0}, {0.5, 1}},
                          Eigen::RowVector2d(1, -1), Eigen::RowVector2d(0.1, 0)};
  const Eigen::MatrixXd g = continuous_dc_gain(m);
  EXPECT_NEAR((discrete_dc_gain(discretise_zoh(m, 0.1)) - g).norm(), 0.0, 1e-14);
  // D − C A⁻¹ B by hand: A⁻¹ = [−4 −2; 3 −1]/10.
  Eigen::Matrix2d a_inv{{-0.4, -0.2}, {0.3, -0.1}};
  EXPECT_NEAR((g - (m.d - m.c * a_inv * m.b)).norm(), 0.0, 1e-15);
}

TEST(VanLoan, ProcessNoiseClosedForms) {
  // Scalar ẋ = −a x + w: Qd = qc (1 − e^{−2aT}) / (2a).
  const double a = 3.0, qc = 0.7, t = 0.05;
  const Eigen::MatrixXd q1 = discretise_process_noise(Eigen::MatrixXd::Constant(1, 1, -a),
                                                      Eigen::MatrixXd::Constant(1, 1, qc), t);
  const double expected1 = qc * -std::expm1(-2 * a * t) / (2 * a);
  EXPECT_NEAR(q1(0, 0), expected1, 1e-14 * expected1);
  // Double integrator with white acceleration: Qd = qc [T³/3 T²/2; T²/2 T].
  const Eigen::MatrixXd q2 = discretise_process_noise(
      Eigen::Matrix2d{{0, 1}, {0, 0}}, Eigen::Matrix2d{{0, 0}, {0, qc}}, t);
  const Eigen::Matrix2d expected{{t * t * t / 3, t * t / 2}, {t * t / 2, t}};
  EXPECT_LT((q2 - qc * expected).norm(), 1e-16);
  const Eigen::Matrix2d asymmetric{{0, 1}, {0, 0}};
  EXPECT_THROW(discretise_process_noise(Eigen::Matrix2d::Zero(), asymmetric, t),
               std::invalid_argument);
}

TEST(StateSpace, DimensionChecksNameTheMatrix) {
  const auto message = [](const StateSpaceModel& m) {
    try {
      checked(m, "test");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_EQ(message({Eigen::MatrixXd::Zero(2, 3), Eigen::MatrixXd::Zero(2, 1),
                     Eigen::MatrixXd::Zero(1, 2), {}}),
            "test: A is 2x3, expected 2x2");
  EXPECT_EQ(message({Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(3, 1),
                     Eigen::MatrixXd::Zero(1, 2), {}}),
            "test: B is 3x1, expected 2x1");
  EXPECT_EQ(message({Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1),
                     Eigen::MatrixXd::Zero(1, 2), Eigen::MatrixXd::Zero(2, 2)}),
            "test: D is 2x2, expected 1x1");
  EXPECT_EQ(message({Eigen::MatrixXd::Zero(17, 17), Eigen::MatrixXd::Zero(17, 1),
                     Eigen::MatrixXd::Zero(1, 17), {}}),
            "test: 17 states (rows of A), expected 0..16");
  EXPECT_EQ(message({Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 0),
                     Eigen::MatrixXd::Zero(1, 2), {}}),
            "test: 0 inputs (columns of B), expected 1..16");
  StateSpaceModel bad{Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                      Eigen::MatrixXd::Zero(1, 1), {}};
  bad.a(0, 0) = std::nan("");
  EXPECT_EQ(message(bad), "test: A has a non-finite entry");
  EXPECT_THROW(discretise_zoh(bad, 0.1), std::invalid_argument);
  EXPECT_THROW(discretise_zoh({Eigen::MatrixXd::Zero(1, 1), Eigen::MatrixXd::Zero(1, 1),
                               Eigen::MatrixXd::Zero(1, 1), {}}, 0.0),
               std::invalid_argument);
}

}  // namespace
