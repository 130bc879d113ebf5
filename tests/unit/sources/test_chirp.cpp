#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include <sources/chirp.hpp>

namespace {

using servoflow::sources::Chirp;
using servoflow::sources::ChirpConfig;
using servoflow::sources::ChirpSweep;

constexpr double kPi = 3.14159265358979323846;

ChirpConfig config(double f0, double f1, double duration, ChirpSweep sweep) {
  ChirpConfig c;
  c.start_hz = f0;
  c.end_hz = f1;
  c.duration = duration;
  c.sweep = sweep;
  c.start_time = 1.0;
  return c;
}

// ∫₀^τ f by composite Simpson with n (even) panels: an independent check of the phase formula.
template <class F>
double simpson(F f, double tau, int n) {
  const double h = tau / n;
  double sum = f(0.0) + f(tau);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(i * h);
  return sum * h / 3.0;
}

TEST(Chirp, LinearPhaseAndZeroCrossings) {
  const Chirp chirp(config(2.0, 20.0, 4.0, ChirpSweep::kLinear));
  EXPECT_NEAR(chirp.cycles(5.0), (2.0 + 20.0) * 4.0 / 2.0, 1e-12);
  // c(τ) = n/2 at τ_n = (−f0 + sqrt(f0² + 2 a n)) / (2a), a = (f1 − f0)/(2T): sin is 0 there.
  const double a = (20.0 - 2.0) / (2.0 * 4.0);
  for (int n = 1; n < 88; n += 3) {
    const double tau = (-2.0 + std::sqrt(4.0 + 2.0 * a * n)) / (2.0 * a);
    EXPECT_NEAR(chirp.value(1.0 + tau), 0.0, 1e-11) << n;
  }
}

TEST(Chirp, InstantaneousFrequencyIsThePhaseDerivative) {
  for (auto sweep : {ChirpSweep::kLinear, ChirpSweep::kLogarithmic}) {
    const Chirp chirp(config(3.0, 300.0, 2.0, sweep));
    const double h = 1e-5;
    for (double t = 1.05; t < 3.0; t += 0.1) {
      const double derivative = (chirp.cycles(t + h) - chirp.cycles(t - h)) / (2 * h);
      EXPECT_NEAR(derivative, chirp.frequency(t), 1e-6 * chirp.frequency(t)) << t;
    }
  }
  // Linear: f at mid-sweep is the mean of the ends.
  EXPECT_NEAR(Chirp(config(3.0, 300.0, 2.0, ChirpSweep::kLinear)).frequency(2.0), 151.5, 1e-12);
}

TEST(Chirp, LogarithmicSweepSpendsEqualTimePerDecade) {
  const Chirp chirp(config(1.0, 1000.0, 3.0, ChirpSweep::kLogarithmic));
  EXPECT_NEAR(chirp.frequency(2.0), 10.0, 1e-12);
  EXPECT_NEAR(chirp.frequency(3.0), 100.0, 1e-11);
  // c(T) = T (f1 − f0) / ln(f1/f0), and the phase everywhere against Simpson's rule on f.
  EXPECT_NEAR(chirp.cycles(4.0), 3.0 * 999.0 / std::log(1000.0), 1e-10);
  auto f = [&](double tau) { return chirp.frequency(1.0 + tau); };
  for (double tau : {1e-6, 0.01, 0.5, 1.7, 2.9}) {
    const double expected = simpson(f, tau, 20000);
    EXPECT_NEAR(chirp.cycles(1.0 + tau), expected, 1e-10 * std::max(1.0, expected)) << tau;
  }
}

TEST(Chirp, HoldsBeforeAndContinuesAtTheEndFrequencyAfter) {
  auto c = config(5.0, 1.0, 2.0, ChirpSweep::kLogarithmic);  // a downward sweep
  c.amplitude = 2.0;
  c.phase = 0.4;
  c.offset = 0.5;
  const Chirp chirp(c);
  EXPECT_DOUBLE_EQ(chirp.value(0.0), 0.5 + 2.0 * std::sin(0.4));
  EXPECT_DOUBLE_EQ(chirp.value(1.0), 0.5 + 2.0 * std::sin(0.4));
  const double end = chirp.cycles(3.0);
  EXPECT_NEAR(end, 2.0 * (1.0 - 5.0) / std::log(0.2), 1e-12);
  for (double d : {0.01, 0.3, 7.0}) {
    EXPECT_NEAR(chirp.cycles(3.0 + d), end + 1.0 * d, 1e-12);
    EXPECT_EQ(chirp.frequency(3.0 + d), 1.0);
    EXPECT_NEAR(chirp.value(3.0 + d), 0.5 + 2.0 * std::sin(2 * kPi * (end + d) + 0.4), 1e-12);
  }
  // Phase continuity across the end: no jump between just before and just after.
  EXPECT_NEAR(chirp.value(3.0 - 1e-9), chirp.value(3.0 + 1e-9), 1e-7);
}

TEST(Chirp, EqualEndsAreASineAndBadConfigsThrow) {
  const Chirp flat(config(7.0, 7.0, 1.0, ChirpSweep::kLogarithmic));
  EXPECT_NEAR(flat.cycles(1.3), 7.0 * 0.3, 1e-14);
  EXPECT_THROW(Chirp(config(0.0, 10.0, 1.0, ChirpSweep::kLogarithmic)), std::invalid_argument);
  EXPECT_NO_THROW(Chirp(config(0.0, 10.0, 1.0, ChirpSweep::kLinear)));
  EXPECT_THROW(Chirp(config(1.0, 10.0, 0.0, ChirpSweep::kLinear)), std::invalid_argument);
  EXPECT_THROW(Chirp(config(1.0, -1.0, 1.0, ChirpSweep::kLinear)), std::invalid_argument);
}

}  // namespace
