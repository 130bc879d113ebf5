#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <estimation/encoder.hpp>

namespace {

using servoflow::estimation::Encoder;
using servoflow::estimation::EncoderConfig;
using servoflow::estimation::EncoderEstimate;
using servoflow::estimation::EncoderEstimator;
using servoflow::estimation::EncoderEstimatorConfig;

constexpr double kPi = 3.14159265358979323846;
const double kNan = std::numeric_limits<double>::quiet_NaN();

EncoderEstimatorConfig exact_config(double velocity_hz = 0.0) {
  EncoderEstimatorConfig c;
  c.encoder.exact = true;
  c.velocity_filter_hz = velocity_hz;
  return c;
}

TEST(Encoder, QuantisationStepIsTwoPiOverCpr) {
  const Encoder enc(EncoderConfig{2400, false});
  const double q = 2.0 * kPi / 2400.0;
  EXPECT_DOUBLE_EQ(enc.resolution(), q);
  EXPECT_EQ(enc.quantise(0.0), 0);
  EXPECT_EQ(enc.quantise(0.5 * q), 0);
  EXPECT_EQ(enc.quantise(1.5 * q), 1);
  EXPECT_EQ(enc.quantise(2.0 * kPi), 2400);  // one revolution
  EXPECT_EQ(enc.quantise(-2.0 * kPi), -2400);
  // Floor, not truncation: just below zero reads −1.
  EXPECT_EQ(enc.quantise(-1e-12), -1);
  EXPECT_EQ(enc.quantise(-0.5 * q), -1);
  EXPECT_EQ(enc.quantise(-1.5 * q), -2);
  // Round trip and the bracketing property on every count of ±3 revolutions.
  for (std::int64_t k = -7200; k <= 7200; ++k) {
    const double a = enc.counts_to_angle(k);
    ASSERT_EQ(enc.quantise(a), k);
    ASSERT_EQ(enc.quantise(std::nextafter(a, -1e9)), k - 1);
    ASSERT_NEAR(enc.counts_to_angle(k + 1) - a, q, 1e-12);
  }
  // measure() never reads above the true angle and is less than one count below it.
  for (double a = -10.0; a < 10.0; a += 0.01234) {
    const double m = enc.measure(a);
    ASSERT_LE(m, a);
    ASSERT_LT(a - m, q);
  }
}

TEST(Encoder, ExactModePassesThroughAndNanIsHarmless) {
  const Encoder exact(EncoderConfig{0, true});
  EXPECT_EQ(exact.measure(0.123456789), 0.123456789);
  EXPECT_EQ(exact.measure(-3.5), -3.5);
  const Encoder enc(EncoderConfig{1000, false});
  EXPECT_EQ(enc.quantise(kNan), 0);
  EXPECT_GT(enc.quantise(1e300), 0);  // saturates instead of overflowing
  EXPECT_LT(enc.quantise(-1e300), 0);
}

TEST(EncoderEstimator, RampVelocityIsExactAfterTheFirstSample) {
  for (double hz : {0.0, 15.0}) {  // the filter starts at its first raw value
    EncoderEstimator est(exact_config(hz));
    const double v = 2.75, dt = 1e-3;
    auto out = est.update(0.3, dt);
    EXPECT_EQ(out.velocity, 0.0);
    EXPECT_FALSE(out.velocity_valid);
    for (int k = 1; k < 100; ++k) {
      out = est.update(0.3 + v * k * dt, dt);
      ASSERT_NEAR(out.velocity, v, 1e-10) << k;
      ASSERT_TRUE(out.velocity_valid);
    }
  }
  // Quantised, with a ramp of exactly 3 counts per sample.
  EncoderEstimatorConfig c;
  c.encoder.counts_per_rev = 2400;
  EncoderEstimator est(c);
  const double q = 2.0 * kPi / 2400.0, dt = 1e-3;
  est.update_counts(-50, dt);
  for (int k = 1; k < 50; ++k) {
    ASSERT_NEAR(est.update_counts(-50 + 3 * k, dt).velocity, 3.0 * q / dt, 1e-9);
  }
}

TEST(EncoderEstimator, LowPassStepResponseMatchesClosedForm) {
  const double f = 25.0, dt = 1e-3, v = 1.8;
  EncoderEstimator est(exact_config(f));
  for (int k = 0; k < 5; ++k) est.update(1.0, dt);  // at rest: filter starts at 0
  for (int n = 1; n <= 300; ++n) {
    const auto out = est.update(1.0 + v * n * dt, dt);
    // Velocity steps to v at n = 1; the exact discretisation follows the continuous response.
    ASSERT_NEAR(out.velocity, v * (1.0 - std::exp(-2.0 * kPi * f * n * dt)), 1e-12) << n;
  }
}

TEST(EncoderEstimator, SineVelocityLagsByTheFilterPhase) {
  const double A = 0.4, f_sig = 5.0, fc = 20.0, dt = 1e-3;
  const double w = 2.0 * kPi * f_sig;
  EncoderEstimator est(exact_config(fc));
  // Run 2 s, fit the last 1 s (5 whole periods, 1000 samples: the discrete sums of sin·cos
  // vanish exactly) to v ≈ c_cos·cos(ωt) + c_sin·sin(ωt).
  double s_cos = 0, s_sin = 0;
  int n_fit = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * dt;
    const auto out = est.update(A * std::sin(w * t), dt);
    if (k > 1000) {
      s_cos += out.velocity * std::cos(w * t);
      s_sin += out.velocity * std::sin(w * t);
      ++n_fit;
    }
  }
  ASSERT_EQ(n_fit, 1000);
  const double c_cos = 2.0 * s_cos / n_fit, c_sin = 2.0 * s_sin / n_fit;
  // True velocity A·ω·cos(ωt); the estimate M·cos(ωt − φ) has c_cos = M cos φ, c_sin = M sin φ.
  const double phase = std::atan2(c_sin, c_cos);
  const double gain = std::hypot(c_cos, c_sin) / (A * w);

  // Closed form of the discrete chain: backward difference (half-sample delay, sinc gain) then
  // y_k = (1 − α) y_{k−1} + α x_k with α = 1 − exp(−2π fc dt).
  const double a = 1.0 - std::exp(-2.0 * kPi * fc * dt);
  const double wd = w * dt;
  const double lag_filter = std::atan2((1 - a) * std::sin(wd), 1 - (1 - a) * std::cos(wd));
  const double gain_filter = a / std::hypot(1 - (1 - a) * std::cos(wd), (1 - a) * std::sin(wd));
  const double lag_expected = wd / 2 + lag_filter;
  const double gain_expected = std::sin(wd / 2) / (wd / 2) * gain_filter;
  EXPECT_NEAR(phase, lag_expected, 1e-9);
  EXPECT_NEAR(gain, gain_expected, 1e-9);
  // And close to the continuous first-order filter on the true velocity: lag atan(f/fc), gain
  // 1/√(1 + (f/fc)²) (the difference's half-sample delay cancels the filter's half-sample lead;
  // what remains is O((ω dt)²)).
  EXPECT_NEAR(phase, std::atan(f_sig / fc), 1e-3);
  EXPECT_NEAR(gain, 1.0 / std::sqrt(1.0 + (f_sig / fc) * (f_sig / fc)), 1e-3);
  // The lag is really there: 0.245 rad at f/fc = 1/4, not the 0.016 rad of the difference alone.
  EXPECT_GT(phase, 0.2);
}

TEST(EncoderEstimator, SecondDifferenceRecoversParabolaAcceleration) {
  auto c = exact_config();
  c.estimate_acceleration = true;
  EncoderEstimator est(c);
  const double acc = -3.2, v0 = 0.7;
  // Unequal steps: the three-point formula is still exact for a quadratic.
  const double dts[] = {1e-3, 2e-3, 1e-3, 1.5e-3, 0.5e-3, 1e-3, 3e-3};
  double t = 0.0;
  auto out = est.update(0.0, dts[0]);
  EXPECT_FALSE(out.acceleration_valid);
  for (int k = 0; k < 7; ++k) {
    t += dts[k];
    out = est.update(v0 * t + 0.5 * acc * t * t, dts[k]);
    if (k == 0) {
      EXPECT_FALSE(out.acceleration_valid);
    } else {
      ASSERT_TRUE(out.acceleration_valid);
      ASSERT_NEAR(out.acceleration, acc, 1e-6) << k;
    }
  }
}

TEST(EncoderEstimator, AccelerationFilterStepResponse) {
  auto c = exact_config();
  c.estimate_acceleration = true;
  c.acceleration_filter_hz = 10.0;
  EncoderEstimator est(c);
  const double dt = 1e-3, acc = 2.0;
  for (int k = 0; k < 5; ++k) est.update(0.5, dt);  // at rest: raw acceleration 0
  double t = 0.0;
  for (int n = 1; n <= 200; ++n) {
    t += dt;
    // θ = 0.5 + ½·acc·t² from sample n = 1: the second difference is acc/2 at n = 1 (the kink)
    // and acc after, so compare from n = 2 against the filter driven by that input.
    const auto out = est.update(0.5 + 0.5 * acc * t * t, dt);
    if (n >= 2) {
      const double decay = std::exp(-2.0 * kPi * 10.0 * dt);
      const double after_first = (acc / 2) * (1 - decay);  // y after the half step at n = 1
      const double expected = acc + (after_first - acc) * std::pow(decay, n - 1);
      ASSERT_NEAR(out.acceleration, expected, 1e-8) << n;
    }
  }
}

TEST(EncoderEstimator, NanSampleIsSkippedAndItsTimeCarriedOver) {
  EncoderEstimator est(exact_config());
  const double v = -1.25, dt = 2e-3;
  est.update(0.0, dt);
  est.update(v * dt, dt);
  const auto bad = est.update(kNan, dt);
  EXPECT_TRUE(bad.fault);
  EXPECT_NEAR(bad.velocity, v, 1e-12);  // the last estimate, not NaN
  EXPECT_NEAR(bad.position, v * dt, 1e-15);
  const auto good = est.update(v * 3 * dt, dt);
  EXPECT_FALSE(good.fault);
  EXPECT_NEAR(good.velocity, v, 1e-12);  // difference taken over 2·dt
}

TEST(EncoderEstimator, BadDtRestartsTheDifferencesAndHoldsVelocity) {
  EncoderEstimator est(exact_config());
  est.update(0.0, 1e-3);
  est.update(1e-3, 1e-3);  // 1 rad/s
  for (double bad_dt : {0.0, -1e-3, kNan}) {
    const auto out = est.update(5.0, bad_dt);
    EXPECT_TRUE(out.fault);
    EXPECT_EQ(out.position, 5.0);
    EXPECT_NEAR(out.velocity, 1.0, 1e-12);
    EXPECT_TRUE(std::isfinite(out.velocity));
  }
  // The jump to 5 rad is not differenced; the next difference starts from it.
  EXPECT_NEAR(est.update(5.002, 1e-3).velocity, 2.0, 1e-9);
  est.reset();
  const auto fresh = est.update(7.0, 1e-3);
  EXPECT_EQ(fresh.velocity, 0.0);
  EXPECT_FALSE(fresh.velocity_valid);
}

TEST(EncoderEstimator, RejectsBadConfig) {
  EXPECT_THROW(Encoder(EncoderConfig{0, false}), std::invalid_argument);
  EXPECT_THROW(Encoder(EncoderConfig{-10, false}), std::invalid_argument);
  auto c = exact_config(-1.0);
  EXPECT_THROW(EncoderEstimator{c}, std::invalid_argument);
  c = exact_config();
  c.acceleration_filter_hz = kNan;
  EXPECT_THROW(EncoderEstimator{c}, std::invalid_argument);
  // Counts without a scale are a fault, not a NaN.
  EncoderEstimator exact(exact_config());
  EXPECT_TRUE(exact.update_counts(10, 1e-3).fault);
}

}  // namespace
