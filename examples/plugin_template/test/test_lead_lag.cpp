// mylib.lead_lag through servoflow's block harness, from the built plugin (build/plugins), against
// the closed forms of the Tustin lead-lag: its DC gain, its first sample after a step, and its gain
// and phase at a frequency, which equal the analog compensator's at the prewarped frequency.
#include <gtest/gtest.h>

#include <cmath>

#include "mylib/filters.hpp"
#include "servoflow/testing/block_harness.hpp"

using servoflow::ActuatorCommand;
using servoflow::testing::BlockHarness;

namespace {

constexpr double kT = 1e-3;  // the node's period

BlockHarness lead_lag(const std::string& params) {
  BlockHarness h = BlockHarness::load("mylib.lead_lag", {MYLIB_PLUGIN_DIR});
  h.configure(params, kT);
  h.activate();
  return h;
}

double step_with(BlockHarness& h, double u) {
  ActuatorCommand in = h.message<ActuatorCommand>("in");
  in.value[0] = u;
  h.set_input("in", in);
  EXPECT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0) << "step() must not allocate";
  return h.output<ActuatorCommand>("out").value[0];
}

TEST(LeadLag, DcGainIsTheGain) {
  BlockHarness h = lead_lag("{gain: 2.5, zero_hz: 3, pole_hz: 30}");
  double y = 0;
  for (int k = 0; k < 2000; ++k) y = step_with(h, 0.4);
  EXPECT_NEAR(y, 2.5 * 0.4, 1e-12);
}

TEST(LeadLag, FirstSampleOfAStepIsTheHighFrequencyGainOfTheBilinearMap) {
  const double wz = mylib::kTwoPi * 3, wp = mylib::kTwoPi * 30, c = 2 / kT;
  BlockHarness h = lead_lag("{gain: 2.5, zero_hz: 3, pole_hz: 30}");
  EXPECT_NEAR(step_with(h, 1.0), 2.5 * (1 + c / wz) / (1 + c / wp), 1e-12);
}

TEST(LeadLag, GainAndPhaseAtAFrequencyAreTheAnalogOnesPrewarped) {
  const double f = 8.0, w = mylib::kTwoPi * f;
  const double wz = mylib::kTwoPi * 3, wp = mylib::kTwoPi * 30, wa = 2 / kT * std::tan(w * kT / 2);
  const double gain = 2.5 * std::hypot(1, wa / wz) / std::hypot(1, wa / wp);
  const double phase = std::atan(wa / wz) - std::atan(wa / wp);
  BlockHarness h = lead_lag("{gain: 2.5, zero_hz: 3, pole_hz: 30}");
  // Settle for 1 s (the pole decays by 0.83 per sample), then fit y = A sin(wt) + B cos(wt) over
  // 1 s, 8 whole periods: A = |C| cos(phase), B = |C| sin(phase).
  for (int k = 0; k < 1000; ++k) step_with(h, std::sin(w * k * kT));
  double ss = 0, cc = 0, sc = 0, ys = 0, yc = 0;
  for (int k = 1000; k < 2000; ++k) {
    const double s = std::sin(w * k * kT), co = std::cos(w * k * kT), y = step_with(h, s);
    ss += s * s, cc += co * co, sc += s * co, ys += y * s, yc += y * co;
  }
  const double det = ss * cc - sc * sc, a = (ys * cc - yc * sc) / det, b = (yc * ss - ys * sc) / det;
  EXPECT_NEAR(std::hypot(a, b), gain, 1e-9);
  EXPECT_NEAR(std::atan2(b, a), phase, 1e-9);
  EXPECT_GT(phase, 0.9) << "a lead: about 54 degrees at 8 Hz";
  // The difference equation's own response says the same.
  const std::complex<double> r = mylib::LeadLag(2.5, 3, 30, kT).response(f);
  EXPECT_NEAR(std::abs(r), gain, 1e-12);
  EXPECT_NEAR(std::arg(r), phase, 1e-12);
}

TEST(LeadLag, ParametersAreChecked) {
  BlockHarness h = BlockHarness::load("mylib.lead_lag", {MYLIB_PLUGIN_DIR});
  EXPECT_EQ(h.configure_error("{zero_hz: 0}"),
            "<params>:1:11: error: node 'mylib.lead_lag': key 'zero_hz': expected number > 0 (Hz), found 0\n");
  EXPECT_EQ(h.configure_error("{channels: 3, unit: '1'}"), "");
  EXPECT_EQ(h.output_spec("out").size, 3);
  EXPECT_EQ(h.output_spec("out").unit, "1");
}

}  // namespace
