// The sources family through the harness: every source against its closed form at the ticks'
// times (sine, chirps by their exact phase integrals, Schroeder's flat-spectrum phases), the
// seeded noise against std::mt19937_64 itself (whose sequence the C++ standard fixes), the
// JointState field choice, and no allocation in step().

#include <cmath>
#include <random>

#include "block_test.hpp"
#include "sources/noise.hpp"

namespace servoflow::test {
namespace {

constexpr double kDt = 1e-3;
constexpr double kPi = 3.14159265358979323846;

double out(const BlockHarness& h, int i = 0) { return h.output<ActuatorCommand>("out").value[i]; }

TEST(SourceStep, StepsAtItsOwnTickOnTheChosenJointStateField) {
  auto h = plugin_block("sources.step");
  h.configure("{channels: 2, message: joint_state, field: velocity, start_time: 5ms, initial: -1, final: 2, unit: rad}");
  h.activate();
  EXPECT_EQ(h.output_spec("out").unit, "rad");
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_EQ(h.allocations(), 0);
    const JointState& s = h.output<JointState>("out");
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(s.velocity[i], k >= 5 ? 2.0 : -1.0) << k;
      EXPECT_EQ(s.position[i], 0.0);
      EXPECT_EQ(s.effort[i], 0.0);
    }
  }
}

TEST(SourceRamp, InitialThenSlope) {
  auto h = plugin_block("sources.ramp");
  h.configure("{start_time: 0.002, slope: 3.0, initial: 0.5, unit: V}");
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_NEAR(out(h), k <= 2 ? 0.5 : 0.5 + 3.0 * (k * kDt - 0.002), 1e-15) << k;
  }
}

TEST(SourceSine, ClosedFormWithPerChannelPhases) {
  auto h = plugin_block("sources.sine");
  h.configure("{channels: 2, amplitude: 1.5, frequency: 7, phases: [0.0, 0.5], offset: 0.25}");
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    const double t = k * kDt;
    EXPECT_NEAR(out(h, 0), 0.25 + 1.5 * std::sin(2 * kPi * 7 * t), 1e-13);
    EXPECT_NEAR(out(h, 1), 0.25 + 1.5 * std::sin(2 * kPi * 7 * t + 0.5), 1e-13);
  }
}

TEST(SourceChirp, LinearAndLogarithmicPhasesAreTheExactIntegrals) {
  const double f0 = 2, f1 = 40, T = 0.5, t0 = 0.1;
  auto lin = plugin_block("sources.chirp");
  lin.configure("{start_frequency: 2, end_frequency: 40, duration: 0.5, start_time: 0.1, amplitude: 2}");
  auto log = plugin_block("sources.chirp");
  log.configure("{start_frequency: 2, end_frequency: 40, duration: 0.5, start_time: 0.1, sweep: logarithmic}");
  const double k = f1 / f0;
  for (int n = 0; n < 800; ++n) {
    ASSERT_TRUE(lin.step().is_ok());
    ASSERT_TRUE(log.step().is_ok());
    const double tau = std::clamp(n * kDt - t0, 0.0, T), after = std::max(0.0, n * kDt - t0 - T);
    const double c_lin = f0 * tau + (f1 - f0) * tau * tau / (2 * T) + f1 * after;
    const double c_log = f0 * T * (std::pow(k, tau / T) - 1) / std::log(k) + f1 * after;
    EXPECT_NEAR(out(lin), 2 * std::sin(2 * kPi * c_lin), 1e-9) << n;
    EXPECT_NEAR(out(log), std::sin(2 * kPi * c_log), 1e-9) << n;
  }
  EXPECT_NE(plugin_block("sources.chirp")
                .configure_error("{start_frequency: 0, end_frequency: 10, sweep: logarithmic}")
                .find("needs start_frequency > 0"),
            std::string::npos);
}

TEST(SourceSquare, HighForItsDutyOfEveryPeriod) {
  // 3 Hz sampled at 1 kHz with a phase of half a tick: no tick is near an edge, and 3 s visit
  // every residue of 3k mod 1000 three times, so exactly 0.25 * 3000 ticks are high.
  auto h = plugin_block("sources.square");
  h.configure("{frequency: 3, duty: 0.25, amplitude: 2, offset: 1, phase: 0.0031415926535897933}");
  int high = 0;
  for (int k = 0; k < 3000; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    const bool expect_high = (3 * k) % 1000 < 250;
    EXPECT_EQ(out(h), expect_high ? 3.0 : -1.0) << k;
    high += out(h) == 3.0;
  }
  EXPECT_EQ(high, 750);
  EXPECT_NE(plugin_block("sources.square").configure_error("{duty: 1}").find("key 'duty'"), std::string::npos);
}

TEST(SourceMultiSine, FlatSchroederPhasesAreTheQuadraticLaw) {
  // phi_k = -pi k (k - 1) / n for n equal lines (k from 1), docs/primitives.md.
  auto h = plugin_block("sources.multi_sine");
  h.configure("{frequencies: [1, 2, 3, 4, 5], amplitude: 0.5, offset: 0.1}");
  for (int s = 0; s < 1000; ++s) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    double y = 0.1;
    for (int k = 1; k <= 5; ++k) y += 0.5 * std::sin(2 * kPi * k * s * kDt - kPi * k * (k - 1) / 5.0);
    EXPECT_NEAR(out(h), y, 1e-12) << s;
  }
  EXPECT_NE(plugin_block("sources.multi_sine").configure_error("{frequencies: [1, 2], amplitudes: [1]}"), "");
  EXPECT_NE(plugin_block("sources.multi_sine").configure_error("{}").find("frequencies"), std::string::npos);
}

TEST(SourceUniformNoise, IsMt19937_64WithSeedPlusChannelAndRestartsOnActivate) {
  auto h = plugin_block("sources.uniform_noise");
  h.configure("{channels: 2, lower: -0.5, upper: 1.5, seed: 42}");
  h.activate();
  std::mt19937_64 e0(42), e1(43);
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    EXPECT_EQ(out(h, 0), -0.5 + 2.0 * (static_cast<double>(e0() >> 11) * 0x1.0p-53));
    EXPECT_EQ(out(h, 1), -0.5 + 2.0 * (static_cast<double>(e1() >> 11) * 0x1.0p-53));
  }
  h.activate();
  ASSERT_TRUE(h.step().is_ok());
  std::mt19937_64 again(42);
  EXPECT_EQ(out(h, 0), -0.5 + 2.0 * (static_cast<double>(again() >> 11) * 0x1.0p-53));
}

TEST(SourceGaussianNoise, SeededPerChannelWithItsMoments) {
  auto h = plugin_block("sources.gaussian_noise");
  h.configure("{channels: 2, mean: 1.0, stddev: 0.2, seed: 7}");
  h.activate();
  sources::GaussianNoise ch1({1.0, 0.2, 8});
  const int n = 20000;
  double sum = 0, sq = 0;
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    EXPECT_EQ(out(h, 1), ch1.next());
    sum += out(h, 0);
    sq += (out(h, 0) - 1.0) * (out(h, 0) - 1.0);
  }
  // Mean within 5 standard errors (0.2/sqrt(n)); variance within 5 of its (sqrt(2/n) sigma^2).
  EXPECT_NEAR(sum / n, 1.0, 5 * 0.2 / std::sqrt(n));
  EXPECT_NEAR(sq / n, 0.04, 5 * 0.04 * std::sqrt(2.0 / n));
  EXPECT_NE(plugin_block("sources.gaussian_noise").configure_error("{stddev: -1}").find("key 'stddev'"),
            std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
