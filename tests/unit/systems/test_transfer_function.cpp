#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <filters/biquad.hpp>
#include <systems/discretisation.hpp>
#include <systems/state_space.hpp>
#include <systems/transfer_function.hpp>

#include "../kinematics/alloc_counter.hpp"

namespace {

using namespace servoflow::systems;
using Complex = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;

// (s + 3)(s² + 0.4 s + 25) / ((s + 1)(s + 10)(s² + 2 s + 100)) and a biproper cousin.
const TransferFunction kFourthOrder{{1, 3.4, 26.2, 75}, {1, 13, 132, 1120, 1000},
                                    Domain::kContinuous};
const TransferFunction kBiproper{{2, 1, 7}, {1, 3, 5}, Domain::kContinuous};

TEST(TransferFunction, RealisationReproducesTheRationalFunction) {
  for (const TransferFunction& tf : {kFourthOrder, kBiproper}) {
    const StateSpaceModel m = realise(tf);
    for (double f : {0.0, 0.1, 1.0, 1.6, 3.3, 10.0, 100.0}) {
      const Complex direct = frequency_response(tf, f);  // Horner on num and den
      const Complex via_ss = continuous_frequency_response(m, f)(0, 0);
      EXPECT_LE(std::abs(via_ss - direct), 2e-14 * std::abs(direct)) << f;
    }
  }
  const StateSpaceModel b = realise(kBiproper);
  EXPECT_EQ(b.d(0, 0), 2.0);
  // Leading zeros and a non-monic denominator: 0·s² + 4 over 2 s + 4 is 2/(s + 2).
  const StateSpaceModel c = realise({{0, 0, 4}, {0, 2, 4}, Domain::kContinuous});
  EXPECT_EQ(c.a, Eigen::MatrixXd::Constant(1, 1, -2.0));
  EXPECT_EQ(c.c(0, 0) * c.b(0, 0), 2.0);
}

TEST(TransferFunction, DcGainIsTheRatioOfConstantTerms) {
  EXPECT_NEAR(continuous_dc_gain(realise(kFourthOrder))(0, 0), 75.0 / 1000.0, 1e-15);
  EXPECT_NEAR(discrete_dc_gain(discretise(kFourthOrder, 1e-3))(0, 0), 0.075, 1e-13);
  // A static gain realises with no states.
  const StateSpaceModel g = realise({{3.0}, {2.0}, Domain::kContinuous});
  EXPECT_EQ(g.a.rows(), 0);
  EXPECT_EQ(continuous_dc_gain(g)(0, 0), 1.5);
}

TEST(TransferFunction, ZohStepResponseIsTheContinuousOneAtTheSamples) {
  // ωn² / (s² + 2ζωn s + ωn²): y(t) = 1 − e^{−ζωn t} (cos ωd t + ζ/√(1−ζ²) sin ωd t).
  const double wn = 30.0, zeta = 0.25, t = 1e-3, wd = wn * std::sqrt(1 - zeta * zeta);
  const TransferFunction tf{{wn * wn}, {1, 2 * zeta * wn, wn * wn}, Domain::kContinuous};
  DiscreteStateSpace sys(discretise(tf, t));
  EXPECT_FALSE(sys.has_direct_feedthrough());
  Eigen::VectorXd y(1);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sys.step(Eigen::VectorXd::Ones(1), y);
    const double tk = k * t;
    const double expected =
        1 - std::exp(-zeta * wn * tk) *
                (std::cos(wd * tk) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * tk));
    worst = std::max(worst, std::abs(y(0) - expected));
  }
  EXPECT_LT(worst, 5e-14);  // measured 4e-15
}

TEST(TransferFunction, TustinIsTheBilinearMapOfTheTransferFunction) {
  const double t = 1e-3, prewarp = 15.0;
  const double k = servoflow::filters::tustin_constant(t, prewarp);
  const StateSpaceModel d = discretise(kFourthOrder, t, Discretisation::kTustin, prewarp);
  EXPECT_LE(std::abs(discrete_frequency_response(d, t, prewarp)(0, 0) -
                     frequency_response(kFourthOrder, prewarp)),
            1e-12 * std::abs(frequency_response(kFourthOrder, prewarp)));
  for (double f : {0.3, 2.0, 40.0, 200.0, 450.0}) {
    const Complex z = std::polar(1.0, 2 * kPi * f * t);
    const Complex expected = evaluate(kFourthOrder, k * (z - 1.0) / (z + 1.0));
    EXPECT_LE(std::abs(discrete_frequency_response(d, t, f)(0, 0) - expected),
              1e-12 * std::abs(expected)) << f;
  }
}

TEST(TransferFunction, DiscreteDomainAndDelay) {
  // 1/(z − 0.5): y_k = 0.5 y_{k−1} + u_{k−1}; a unit impulse gives 0, 1, 0.5, 0.25, ...
  const TransferFunction tf{{1.0}, {1.0, -0.5}, Domain::kDiscrete};
  DiscreteStateSpace sys(discretise(tf, 0.01));
  Eigen::VectorXd y(1);
  const double expected[] = {0.0, 1.0, 0.5, 0.25, 0.125};
  for (int k = 0; k < 5; ++k) {
    sys.step(Eigen::VectorXd::Constant(1, k == 0 ? 1.0 : 0.0), y);
    EXPECT_EQ(y(0), expected[k]);
  }
  for (double f : {0.0, 3.0, 25.0, 49.0}) {
    EXPECT_LE(std::abs(discrete_frequency_response(realise(tf), 0.01, f)(0, 0) -
                       frequency_response(tf, f, 0.01)),
              1e-14);
  }
}

TEST(TransferFunction, BadFunctionsThrow) {
  EXPECT_THROW(realise({{1, 0, 0}, {1, 1}, Domain::kContinuous}), std::invalid_argument);
  EXPECT_THROW(realise({{1}, {0, 0}, Domain::kContinuous}), std::invalid_argument);
  EXPECT_THROW(realise({{1}, {}, Domain::kContinuous}), std::invalid_argument);
  EXPECT_THROW(realise({{1}, std::vector<double>(18, 1.0), Domain::kContinuous}),
               std::invalid_argument);
  EXPECT_THROW(realise({{NAN}, {1, 1}, Domain::kContinuous}), std::invalid_argument);
  EXPECT_THROW(frequency_response({{1}, {1, 1}, Domain::kDiscrete}, 1.0), std::invalid_argument);
  EXPECT_THROW(continuous_dc_gain(realise({{1}, {1, 0}, Domain::kContinuous})),
               std::invalid_argument);  // an integrator
}

TEST(DiscreteStateSpace, SteadyStateNanAndNoAllocation) {
  Eigen::MatrixXd a(2, 2), b(2, 2), c(3, 2), dd(3, 2);
  a << 0.9, 0.1, -0.2, 0.7;
  b << 1, 0, 0.5, 1;
  c << 1, 0, 0, 1, 1, 1;
  dd << 0, 0, 0.1, 0, 0, 0.2;
  const StateSpaceModel m{a, b, c, dd};
  DiscreteStateSpace sys(m);
  EXPECT_TRUE(sys.has_direct_feedthrough());
  const Eigen::Vector2d u(1.0, -2.0);
  const Eigen::VectorXd expected = discrete_dc_gain(m) * u;
  ASSERT_TRUE(sys.set_steady_state(u));
  Eigen::VectorXd y(3);
  for (int k = 0; k < 20; ++k) {
    sys.step(u, y);
    EXPECT_LT((y - expected).norm(), 1e-13);
  }
  const Eigen::VectorXd x = sys.state();
  EXPECT_FALSE(sys.step(Eigen::Vector2d(NAN, 0.0), y));
  EXPECT_TRUE(std::isnan(y(0)));
  EXPECT_EQ(sys.state(), x);
  // An integrator has no equilibrium.
  DiscreteStateSpace integ({Eigen::MatrixXd::Ones(1, 1), Eigen::MatrixXd::Ones(1, 1),
                            Eigen::MatrixXd::Ones(1, 1), {}});
  EXPECT_FALSE(integ.set_steady_state(Eigen::VectorXd::Ones(1)));

  StateSpaceModel big{Eigen::MatrixXd::Identity(16, 16) * 0.5, Eigen::MatrixXd::Ones(16, 16),
                      Eigen::MatrixXd::Ones(16, 16), Eigen::MatrixXd::Ones(16, 16)};
  DiscreteStateSpace large(big);
  Eigen::VectorXd u16 = Eigen::VectorXd::Ones(16), y16(16);
  servoflow_test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    sys.step(u, y);
    large.step(u16, y16);
  }
  large.set_steady_state(u16);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
