// The sources family through the harness: every source against its closed form at the ticks'
// times (sine, chirps by their exact phase integrals, Schroeder's flat-spectrum phases), the
// seeded noise against std::mt19937_64 itself (whose sequence the C++ standard fixes), the
// JointState field choice, and no allocation in step(); sources.playback on a hand-written CSV
// recording (its zero-order hold at the recorded stamps, column choice, every input error).

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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

// A recording folder of hand-written CSVs, one per test process.
std::filesystem::path playback_folder() {
  const auto dir = std::filesystem::temp_directory_path() / ("servoflow_playback_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "mcap");
  std::ofstream(dir / "rig.command.csv") << "t,seq,value.0,value.1\n0.001000000,1,1.5,-2\n0.002500000,2,0.25,4e-3\n"
                                            "0.004000000,3,-7,1e300\n0.004000000,4,0,0\n";
  std::ofstream(dir / "rig.state.csv") << "t,seq,position.0,velocity.0\n0.000000000,1,0.5,2\n0.003000000,2,0.75,-1\n";
  std::ofstream(dir / "rig.bad.csv") << "t,seq,value.0\n0.000000000,1,1\n0.001000000,2,x1\n";
  std::ofstream(dir / "mcap" / "run.mcap") << "";
  return dir;
}

TEST(SourcePlayback, HoldsEachRecordedSampleFromItsStampOn) {
  const auto dir = playback_folder();
  auto h = plugin_block("sources.playback");
  h.configure("{recording: " + dir.string() + ", topic: /rig/command, channels: 2, unit: V}");
  h.activate();
  EXPECT_EQ(h.output_spec("out").unit, "V");
  // Ticks at 0..5 ms: 0 before the first stamp (1 ms), then the latest row at or before t (of
  // the two rows at 4 ms, the first: the second stands for a stopping driver's safe state).
  const double expect0[] = {0, 1.5, 1.5, 0.25, -7, -7}, expect1[] = {0, -2, -2, 4e-3, 1e300, 1e300};
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    EXPECT_EQ(out(h, 0), expect0[k]) << k;
    EXPECT_EQ(out(h, 1), expect1[k]) << k;
  }
  // activate() rewinds; columns pick and order the channels.
  EXPECT_NE(plugin_block("sources.playback").configure_error("{recording: " + dir.string() + ", topic: /rig/command, columns: \"value.1, value.0\"}")
                .find("2 columns for 1 channels"),
            std::string::npos);
  auto c = plugin_block("sources.playback");
  c.configure("{recording: " + dir.string() + ", topic: /rig/command, channels: 2, columns: \"value.1, value.0\"}");
  c.activate();
  c.step(0.003, kDt);
  EXPECT_EQ(c.output<ActuatorCommand>("out").value[0], 4e-3);
  EXPECT_EQ(c.output<ActuatorCommand>("out").value[1], 0.25);
  c.activate();
  c.step(0.0015, kDt);
  EXPECT_EQ(c.output<ActuatorCommand>("out").value[0], -2.0);
}

TEST(SourcePlayback, AJointStateTakesTheFieldsTheRecordingHas) {
  const auto dir = playback_folder();
  auto h = plugin_block("sources.playback");
  h.configure("{recording: " + dir.string() + ", topic: /rig/state, message: joint_state, unit: rad}");
  h.activate();
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    const JointState& s = h.output<JointState>("out");
    EXPECT_EQ(s.position[0], k < 3 ? 0.5 : 0.75) << k;
    EXPECT_EQ(s.velocity[0], k < 3 ? 2.0 : -1.0) << k;
    EXPECT_EQ(s.acceleration[0], 0.0);
    EXPECT_EQ(s.effort[0], 0.0);
  }
}

TEST(SourcePlayback, MissingFolderTopicFieldOrBadCellsAreNamed) {
  const auto dir = playback_folder();
  const std::string rec = "{recording: " + dir.string();
  auto error = [](const std::string& yaml) { return plugin_block("sources.playback").configure_error(yaml); };
  EXPECT_NE(error("{recording: /nonexistent/rec, topic: /a}").find("'/nonexistent/rec': no such folder"), std::string::npos);
  const std::string topic = error(rec + ", topic: /rig/comand}");
  EXPECT_NE(topic.find("topic /rig/comand was not recorded (no rig.comand.csv)"), std::string::npos) << topic;
  EXPECT_NE(topic.find("recorded: /rig/bad, /rig/command, /rig/state"), std::string::npos) << topic;
  const std::string field = error(rec + ", topic: /rig/state}");
  EXPECT_NE(field.find("has no field 'value.0'; the topic has: position.0, velocity.0"), std::string::npos) << field;
  EXPECT_NE(error(rec + ", topic: /rig/command, message: joint_state}").find("no field position.0, velocity.0"),
            std::string::npos);
  EXPECT_NE(error(rec + ", topic: /rig/bad}").find("rig.bad.csv:3: column value.0 is not a number: 'x1'"), std::string::npos);
  EXPECT_NE(error("{recording: " + (dir / "mcap").string() + ", topic: /a}").find("reads CSV recordings"), std::string::npos);
  EXPECT_NE(error("{topic: /a}").find("recording"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
