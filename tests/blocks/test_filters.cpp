// The filters family through the harness, against closed forms: the first-order low-pass's
// Tustin step response, and each design's gain and phase at its prewarp frequency (where Tustin
// matches the analog response exactly) measured from the block's own steady-state output to a
// sine, by projection over whole periods: Butterworth's 1/sqrt(2) at the cutoff, a notch's depth
// at its centre, a lead's maximum phase asin((a - 1)/(a + 1)) at sqrt(fz fp).

#include <cmath>
#include <complex>

#include "block_test.hpp"
#include "filters/digital_filter.hpp"

namespace servoflow::test {
namespace {

constexpr double kDt = 1e-3;
constexpr double kPi = 3.14159265358979323846;

double out(const BlockHarness& h) { return h.output<ActuatorCommand>("out").value[0]; }

// The complex gain of the block at f [Hz] (20 ticks per period at most: f divides 1 kHz): drives
// sin(2 pi f t) for `settle` s, then projects the output on sin and cos over one second.
std::complex<double> measured_response(BlockHarness& h, double f, double settle = 2.0) {
  h.activate();
  const int skip = static_cast<int>(std::lround(settle / kDt)), n = 1000;
  double s = 0, c = 0;
  for (int k = 0; k < skip + n; ++k) {
    const double t = k * kDt;
    h.set_input("in", actuator(h, "in", {std::sin(2 * kPi * f * t)}));
    EXPECT_TRUE(h.step(t, kDt).is_ok());
    if (k >= skip) {
      s += out(h) * std::sin(2 * kPi * f * t);
      c += out(h) * std::cos(2 * kPi * f * t);
    }
  }
  EXPECT_EQ(h.allocations(), 0);
  return {2 * s / n, 2 * c / n};  // y = Re(H) sin + Im(H) cos for an input sin
}

TEST(FilterLowPass, FirstOrderStepIsTheTustinClosedForm) {
  // wc/(s + wc) with s = K (z - 1)/(z + 1), K = wc / tan(wc T / 2): pole p = (K - wc)/(K + wc),
  // b0 = wc/(K + wc), unit step y_n = 1 - (1 - b0) p^n; within (wc T)^2 of the continuous
  // 1 - exp(-wc (n + 1/2) T) (the half-sample of the bilinear map).
  auto h = plugin_block("filters.low_pass");
  h.configure("{cutoff: 20}");
  h.activate();
  const double wc = 2 * kPi * 20, K = wc / std::tan(wc * kDt / 2), p = (K - wc) / (K + wc), b0 = wc / (K + wc);
  double worst = 0;
  for (int n = 0; n < 200; ++n) {
    h.set_input("in", actuator(h, "in", {1.0}));
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    EXPECT_NEAR(out(h), 1 - (1 - b0) * std::pow(p, n), 1e-14) << n;
    worst = std::max(worst, std::abs(out(h) - (1 - std::exp(-wc * (n + 0.5) * kDt))));
  }
  EXPECT_LT(worst, (wc * kDt) * (wc * kDt));
}

TEST(FilterLowPass, InitialInputStartsAtEquilibriumOnEveryJointStateField) {
  auto h = plugin_block("filters.low_pass");
  h.configure("{order: 2, cutoff: 30, damping: 0.5, message: joint_state, initial: input, unit: rad}");
  h.activate();
  JointState x = h.message<JointState>("in");
  fill(x.position, {0.7});
  fill(x.velocity, {-2.0});
  fill(x.effort, {5.0});
  h.set_input("in", x);
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    const JointState& y = h.output<JointState>("out");
    EXPECT_NEAR(y.position[0], 0.7, 1e-14);
    EXPECT_NEAR(y.velocity[0], -2.0, 1e-14);
    EXPECT_NEAR(y.effort[0], 5.0, 1e-13);
  }
}

TEST(FilterHighPass, SecondOrderGainAtTheNaturalFrequencyIsOneOverTwoZeta) {
  auto h = plugin_block("filters.high_pass");
  h.configure("{order: 2, cutoff: 50, damping: 0.25}");
  // s^2/(s^2 + 2 zeta wn s + wn^2) at s = j wn: -wn^2 / (2 j zeta wn^2) = j / (2 zeta).
  const std::complex<double> H = measured_response(h, 50);
  EXPECT_NEAR(H.real(), 0.0, 1e-9);
  EXPECT_NEAR(H.imag(), 2.0, 1e-9);
}

TEST(FilterNotch, DepthAtTheCentre) {
  for (double depth : {0.0, 0.1}) {
    auto h = plugin_block("filters.notch");
    h.configure("{centre: 50, quality: 2, depth: " + std::to_string(depth) + "}");
    const std::complex<double> H = measured_response(h, 50);
    EXPECT_NEAR(H.real(), depth, 1e-9);  // H(j w0) = d: real, exactly at the prewarped centre
    EXPECT_NEAR(H.imag(), 0.0, 1e-9);
  }
  EXPECT_NE(plugin_block("filters.notch").configure_error("{depth: 1}").find("key 'depth'"), std::string::npos);
}

TEST(FilterButterworth, MinusThreeDecibelsAtTheCutoffForEveryOrder) {
  for (int order : {1, 2, 3, 4, 7}) {
    auto h = plugin_block("filters.butterworth");
    h.configure("{order: " + std::to_string(order) + ", cutoff: 25}");
    EXPECT_NEAR(std::abs(measured_response(h, 25)), 1 / std::sqrt(2.0), 1e-9) << order;
  }
  auto hp = plugin_block("filters.butterworth");
  hp.configure("{order: 3, cutoff: 25, type: high_pass}");
  EXPECT_NEAR(std::abs(measured_response(hp, 25)), 1 / std::sqrt(2.0), 1e-9);
  // An order-4 low-pass one octave above its cutoff: 1/sqrt(1 + 2^8), with Tustin's warping of
  // 50 Hz at a 1 kHz rate undone: the analog response at (K / 2 pi) tan(pi f T).
  auto lp = plugin_block("filters.butterworth");
  lp.configure("{order: 4, cutoff: 25}");
  const double wc = 2 * kPi * 25, K = wc / std::tan(wc * kDt / 2), w = K * std::tan(kPi * 50 * kDt);
  EXPECT_NEAR(std::abs(measured_response(lp, 50)), 1 / std::sqrt(1 + std::pow(w / wc, 8)), 1e-9);
  EXPECT_NE(plugin_block("filters.butterworth").configure_error("{order: 17}").find("key 'order'"), std::string::npos);
}

TEST(FilterLeadLag, DcGainAndMaximumPhaseLead) {
  auto h = plugin_block("filters.lead_lag");
  h.configure("{gain: 2.5, zero: 5, pole: 80, initial: input}");
  h.activate();
  h.set_input("in", actuator(h, "in", {0.4}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_NEAR(out(h), 2.5 * 0.4, 1e-14);
  // At sqrt(fz fp) = 20 Hz (the default prewarp): phase asin((a - 1)/(a + 1)), a = 16, and gain
  // 2.5 sqrt(a) (|1 + j sqrt(a)| / |1 + j / sqrt(a)|).
  const std::complex<double> H = measured_response(h, 20);
  EXPECT_NEAR(std::arg(H), std::asin(15.0 / 17.0), 1e-9);
  EXPECT_NEAR(std::abs(H), 2.5 * 4.0, 1e-8);
}

}  // namespace
}  // namespace servoflow::test
