#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <control/pid.hpp>

namespace {

using servoflow::control::AntiWindup;
using servoflow::control::DerivativeOn;
using servoflow::control::Pid;
using servoflow::control::PidConfig;
using servoflow::control::PidInput;
using servoflow::control::PidOutput;

constexpr double kPi = 3.14159265358979323846;
const double kNan = std::numeric_limits<double>::quiet_NaN();

PidConfig gains(double kp, double ki, double kd) {
  PidConfig c;
  c.kp = kp;
  c.ki = ki;
  c.kd = kd;
  return c;
}

PidInput in(double r, double y) {
  PidInput i;
  i.reference = r;
  i.measured = y;
  return i;
}

TEST(Pid, ProportionalAndIntegralTerms) {
  Pid pid(gains(2.0, 3.0, 0.0));
  const double dt = 0.01;
  double expected_i = 0.0;
  for (int k = 1; k <= 50; ++k) {
    const double e = 0.5 - 0.01 * k;
    expected_i += 3.0 * e * dt;
    const auto out = pid.step(in(0.5, 0.01 * k), dt);
    ASSERT_FALSE(out.fault);
    EXPECT_NEAR(out.p, 2.0 * e, 1e-15);
    EXPECT_NEAR(out.i, expected_i, 1e-14);
    EXPECT_NEAR(out.output, out.p + out.i, 1e-15);
  }
}

TEST(Pid, FirstStepHasNoDerivativeKick) {
  for (auto on : {DerivativeOn::kError, DerivativeOn::kMeasurement}) {
    auto c = gains(0.0, 0.0, 10.0);
    c.derivative_on = on;
    Pid pid(c);
    const auto first = pid.step(in(1.0, 0.3), 0.001);
    EXPECT_EQ(first.d, 0.0);
    EXPECT_EQ(first.output, 0.0);
    const auto second = pid.step(in(1.0, 0.3), 0.001);
    EXPECT_EQ(second.d, 0.0);
    // After a reset the next step is again a first step.
    pid.step(in(2.0, 0.5), 0.001);
    pid.reset();
    EXPECT_EQ(pid.step(in(5.0, -1.0), 0.001).d, 0.0);
  }
}

TEST(Pid, DerivativeOnMeasurementIgnoresReferenceSteps) {
  auto c = gains(0.0, 0.0, 2.0);
  c.derivative_on = DerivativeOn::kMeasurement;
  Pid pid(c);
  const double dt = 0.01;
  pid.step(in(0.0, 0.0), dt);
  EXPECT_EQ(pid.step(in(1.0, 0.0), dt).d, 0.0);    // reference step: no kick
  EXPECT_NEAR(pid.step(in(1.0, 0.05), dt).d, -2.0 * 0.05 / dt, 1e-12);

  c.derivative_on = DerivativeOn::kError;
  Pid pid_e(c);
  pid_e.step(in(0.0, 0.0), dt);
  EXPECT_NEAR(pid_e.step(in(1.0, 0.0), dt).d, 2.0 * 1.0 / dt, 1e-12);
  EXPECT_NEAR(pid_e.step(in(1.0, 0.05), dt).d, -2.0 * 0.05 / dt, 1e-12);
}

TEST(Pid, GivenRatesAreUsedDirectlyAsInEq18) {
  // Eq. 18: D = kd·(β'_d − β'_a); with the rates given the signals are not differenced, so even
  // the first step carries the full derivative term.
  auto c = gains(0.035, 0.02, 0.004);
  c.derivative_on = DerivativeOn::kError;
  Pid pid(c);
  PidInput i = in(1.0, 0.4);
  i.reference_rate = 3.0;
  i.measured_rate = 2.5;
  i.feedforward = 0.1;
  const auto out = pid.step(i, 0.2);
  EXPECT_NEAR(out.d, 0.004 * 0.5, 1e-15);
  EXPECT_NEAR(out.p, 0.035 * 0.6, 1e-15);
  EXPECT_NEAR(out.i, 0.02 * 0.6 * 0.2, 1e-15);
  EXPECT_NEAR(out.output, 0.1 + 0.004 * 0.5 + 0.035 * 0.6 + 0.02 * 0.6 * 0.2, 1e-15);

  // Only the measured rate given: the reference rate comes from differencing the reference.
  Pid pid2(c);
  PidInput j = in(0.0, 0.0);
  j.measured_rate = 1.0;
  pid2.step(j, 0.1);
  j.reference = 0.3;
  EXPECT_NEAR(pid2.step(j, 0.1).d, 0.004 * (0.3 / 0.1 - 1.0), 1e-15);
}

TEST(Pid, DerivativeFilterStepResponseMatchesClosedForm) {
  const double f = 20.0, dt = 0.001, kd = 0.5, slope = 2.0;
  auto c = gains(0.0, 0.0, kd);
  c.derivative_filter_hz = f;
  Pid pid(c);
  pid.step(in(0.0, 0.0), dt);
  pid.step(in(0.0, 0.0), dt);
  // The measurement starts a ramp: the raw derivative steps to −kd·slope, and the filtered one
  // must follow −kd·slope·(1 − exp(−2π f t)) at the sample instants.
  for (int n = 1; n <= 200; ++n) {
    const auto out = pid.step(in(0.0, slope * n * dt), dt);
    const double expected = -kd * slope * (1.0 - std::exp(-2.0 * kPi * f * n * dt));
    ASSERT_NEAR(out.d, expected, 1e-12) << n;
  }
}

TEST(Pid, OutputLimitsAndSaturatedFlag) {
  auto c = gains(10.0, 0.0, 0.0);
  c.output_min = -1.0;
  c.output_max = 2.0;
  Pid pid(c);
  auto out = pid.step(in(1.0, 0.0), 0.01);
  EXPECT_EQ(out.output, 2.0);
  EXPECT_TRUE(out.saturated);
  out = pid.step(in(-1.0, 0.0), 0.01);
  EXPECT_EQ(out.output, -1.0);
  EXPECT_TRUE(out.saturated);
  out = pid.step(in(0.05, 0.0), 0.01);
  EXPECT_NEAR(out.output, 0.5, 1e-15);
  EXPECT_FALSE(out.saturated);
}

// Holds a large error for a while (saturated), then reverses it; returns the number of steps
// after the reversal until the output leaves the upper limit.
int steps_to_leave_saturation(AntiWindup aw, double* integral_at_end_of_saturation) {
  auto c = gains(1.0, 5.0, 0.0);
  c.output_min = -1.0;
  c.output_max = 1.0;
  c.anti_windup = aw;
  c.back_calculation_gain = 50.0;
  Pid pid(c);
  const double dt = 0.01;
  for (int k = 0; k < 300; ++k) pid.step(in(2.0, 0.0), dt);
  *integral_at_end_of_saturation = pid.integral();
  for (int k = 1; k < 10000; ++k) {
    if (pid.step(in(-0.2, 0.0), dt).output < 1.0) return k;
  }
  return -1;
}

TEST(Pid, ClampAntiWindupStopsIntegratingIntoSaturation) {
  double i_none = 0, i_clamp = 0, i_back = 0;
  const int n_none = steps_to_leave_saturation(AntiWindup::kNone, &i_none);
  const int n_clamp = steps_to_leave_saturation(AntiWindup::kClamp, &i_clamp);
  const int n_back = steps_to_leave_saturation(AntiWindup::kBackCalculation, &i_back);
  // Without anti-windup: 300 steps · ki·e·dt = 300·5·2·0.01 = 30.
  EXPECT_NEAR(i_none, 30.0, 1e-9);
  // Clamp: P alone (2) saturates from the first step, so the integral never grows.
  EXPECT_EQ(i_clamp, 0.0);
  EXPECT_EQ(n_clamp, 1);
  // Unwinding 30 at ki·e·dt = 0.01 per step until −0.2 + I < 1: about 2880 steps.
  EXPECT_NEAR(n_none, 2880, 1);
  EXPECT_LT(n_back, 5);
}

// The same at the lower limit, with an integral that is allowed to pull back: the clamp must act
// on both sides (only the upper side was ever exercised, so removing the lower test survived).
TEST(Pid, ClampAntiWindupActsAtTheLowerLimitToo) {
  PidConfig c = gains(1.0, 5.0, 0.0);
  c.output_min = -1.0;
  c.output_max = 1.0;
  c.anti_windup = AntiWindup::kClamp;
  Pid pid(c);
  // Error -2 for 300 steps: P alone (-2) saturates at -1, so the integral must stay at 0.
  for (int k = 0; k < 300; ++k) {
    const PidOutput o = pid.step(in(0.0, 2.0), 0.01);
    EXPECT_DOUBLE_EQ(o.output, -1.0);
    EXPECT_TRUE(o.saturated);
  }
  EXPECT_EQ(pid.integral(), 0.0);
  // Error +0.5: unsaturated at once (0.5 + 5·0.5·0.01 = 0.525), no wound-up integral to unwind.
  const PidOutput back = pid.step(in(0.5, 0.0), 0.01);
  EXPECT_NEAR(back.output, 0.525, 1e-12);
  // A preloaded integral is kept while the increment would push the output further below.
  Pid pid2(c);
  pid2.set_integral(-0.5);
  const PidOutput o2 = pid2.step(in(0.0, 0.8), 0.01);  // P -0.8, I -0.5 + 5·(-0.8)·0.01: pushes further
  EXPECT_DOUBLE_EQ(o2.output, -1.0);
  EXPECT_DOUBLE_EQ(pid2.integral(), -0.5);
}

TEST(Pid, BackCalculationSettlesAtItsFixedPoint) {
  // In steady saturation the discrete update I ← I + ki·e·dt + kb·dt·(hi − (p + I + ki·e·dt + ff))
  // has the fixed point I* = hi − p − ff − ki·e·dt + ki·e/kb.
  const double kp = 1.0, ki = 5.0, kb = 20.0, hi = 1.0, e = 2.0, ff = 0.25, dt = 0.001;
  auto c = gains(kp, ki, 0.0);
  c.output_max = hi;
  c.anti_windup = AntiWindup::kBackCalculation;
  c.back_calculation_gain = kb;
  Pid pid(c);
  PidInput i = in(e, 0.0);
  i.feedforward = ff;
  PidOutput out;
  for (int k = 0; k < 5000; ++k) out = pid.step(i, dt);
  const double expected = hi - kp * e - ff - ki * e * dt + ki * e / kb;
  EXPECT_NEAR(out.i, expected, 1e-9);
  EXPECT_EQ(out.output, hi);
  EXPECT_TRUE(out.saturated);
}

TEST(Pid, IntegralLimits) {
  auto c = gains(0.0, 1.0, 0.0);
  c.integral_min = -0.2;
  c.integral_max = 0.3;
  Pid pid(c);
  for (int k = 0; k < 100; ++k) pid.step(in(1.0, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.3);
  for (int k = 0; k < 100; ++k) pid.step(in(-1.0, 0.0), 0.1);
  EXPECT_DOUBLE_EQ(pid.integral(), -0.2);
  pid.set_integral(5.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.3);
}

TEST(Pid, NanOrBadDtGivesZeroOutputAndFaultWithoutCorruptingState) {
  Pid pid(gains(1.0, 2.0, 0.0));
  Pid twin(gains(1.0, 2.0, 0.0));
  for (int k = 0; k < 5; ++k) {
    pid.step(in(1.0, 0.1 * k), 0.01);
    twin.step(in(1.0, 0.1 * k), 0.01);
  }
  PidInput bad_rate = in(1.0, 0.5);
  bad_rate.measured_rate = kNan;
  PidInput bad_ff = in(1.0, 0.5);
  bad_ff.feedforward = std::numeric_limits<double>::infinity();
  for (const auto& bad : {in(kNan, 0.5), in(1.0, kNan), bad_rate, bad_ff}) {
    const auto out = pid.step(bad, 0.01);
    EXPECT_TRUE(out.fault);
    EXPECT_EQ(out.output, 0.0);
    EXPECT_EQ(out.p, 0.0);
    EXPECT_EQ(out.i, 0.0);
  }
  for (double dt : {0.0, -0.01, kNan}) {
    const auto out = pid.step(in(1.0, 0.5), dt);
    EXPECT_TRUE(out.fault);
    EXPECT_EQ(out.output, 0.0);
  }
  const auto a = pid.step(in(1.0, 0.5), 0.01);
  const auto b = twin.step(in(1.0, 0.5), 0.01);
  EXPECT_FALSE(a.fault);
  EXPECT_TRUE(std::isfinite(a.output));
  EXPECT_EQ(a.output, b.output);
  EXPECT_EQ(a.i, b.i);
}

TEST(Pid, DerivativeRestartsWithoutKickAfterAFault) {
  Pid pid(gains(0.0, 0.0, 1.0));
  pid.step(in(0.0, 0.0), 0.01);
  pid.step(in(0.0, kNan), 0.01);
  EXPECT_EQ(pid.step(in(0.0, 3.0), 0.01).d, 0.0);
}

TEST(Pid, PiLoopRemovesSteadyStateErrorOnFirstOrderPlant) {
  // Plant y' = (−y + K·u)/τ integrated exactly over each step (zero-order hold). P alone leaves
  // the error 1/(1 + K·kp); PI must drive it to zero.
  const double K = 2.0, tau = 0.1, dt = 0.001;
  const double phi = std::exp(-dt / tau);
  auto run = [&](double ki) {
    Pid pid(gains(1.5, ki, 0.0));
    double y = 0.0;
    for (int k = 0; k < 5000; ++k) {
      const double u = pid.step(in(1.0, y), dt).output;
      y = phi * y + (1.0 - phi) * K * u;
    }
    return 1.0 - y;
  };
  EXPECT_NEAR(run(0.0), 1.0 / (1.0 + K * 1.5), 1e-9);
  EXPECT_LT(std::abs(run(10.0)), 1e-6);
}

TEST(Pid, ResetReproducesTheSameRun) {
  auto c = gains(1.0, 2.0, 0.3);
  c.derivative_filter_hz = 30.0;
  c.output_max = 0.8;
  Pid pid(c);
  double first[100], second[100];
  for (int pass = 0; pass < 2; ++pass) {
    double* out = pass == 0 ? first : second;
    for (int k = 0; k < 100; ++k) out[k] = pid.step(in(1.0, std::sin(0.1 * k)), 0.01).output;
    pid.reset();
  }
  for (int k = 0; k < 100; ++k) EXPECT_EQ(first[k], second[k]);
}

TEST(Pid, RejectsBadConfig) {
  auto c = gains(1.0, 0.0, 0.0);
  c.output_min = 1.0;
  c.output_max = 1.0;
  EXPECT_THROW(Pid{c}, std::invalid_argument);
  c = gains(kNan, 0.0, 0.0);
  EXPECT_THROW(Pid{c}, std::invalid_argument);
  c = gains(1.0, 0.0, 0.0);
  c.integral_min = 1.0;
  c.integral_max = 0.0;
  EXPECT_THROW(Pid{c}, std::invalid_argument);
  c = gains(1.0, 0.0, 0.0);
  c.derivative_filter_hz = -1.0;
  EXPECT_THROW(Pid{c}, std::invalid_argument);
  c = gains(1.0, 0.0, 0.0);
  c.back_calculation_gain = -1.0;
  EXPECT_THROW(Pid{c}, std::invalid_argument);
}

}  // namespace
