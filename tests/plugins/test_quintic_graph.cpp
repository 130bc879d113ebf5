// trajectory.quintic in a graph: motor_pid with its cosine replaced by a quintic point-to-point
// move. The recorded reference must be the 10-15-6 polynomial at every stamp (closed form, to
// rounding), continuous in position, velocity and acceleration, and the PID must bring the motor
// to the end position.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "graph_csv.hpp"
#include "servoflow/runner.hpp"

namespace fs = std::filesystem;

namespace {

constexpr double kQ0 = -0.2, kQ1 = 0.8, kT = 0.8, kT0 = 0.25;

// q(t) = q0 + (q1 - q0)(10 s^3 - 15 s^4 + 6 s^5), s = (t - t0)/T, held outside [t0, t0 + T].
double closed_form(double t, int derivative) {
  const double s = std::clamp((t - kT0) / kT, 0.0, 1.0), d = kQ1 - kQ0;
  if (derivative == 0) return kQ0 + d * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
  if (s <= 0.0 || s >= 1.0) return 0.0;
  if (derivative == 1) return d / kT * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4));
  return d / (kT * kT) * (60 * s - 180 * s * s + 120 * std::pow(s, 3));
}

TEST(QuinticGraph, ReferenceIsTheClosedFormAndTheMotorArrives) {
  const fs::path dir = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "quintic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string graph;
  {
    std::ifstream in(SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml");
    graph.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string cosine =
      "    plugin: trajectory.cosine\n    params: {amplitude: 0.5, duration: 1.0, start_time: 0.5}\n";
  const auto at = graph.find(cosine);
  ASSERT_NE(at, std::string::npos) << "motor_pid.yaml's trajectory node changed; update this test";
  graph.replace(at, cosine.size(),
                "    plugin: trajectory.quintic\n    params: {start: [-0.2], end: [0.8], duration: 0.8, start_time: 0.25}\n");
  fs::copy_file(SERVOFLOW_SOURCE_DIR "/graphs/examples/motor.yaml", dir / "motor.yaml");
  std::ofstream(dir / "quintic.yaml") << graph;

  servoflow::RunOptions o;
  o.graph_file = (dir / "quintic.yaml").string();
  o.domain = 85;
  o.progress = false;
  o.duration_s = 2.0;
  o.record_dir = (dir / "out").string();
  o.record_topics = {"/motor/reference", "/motor/estimate"};
  const servoflow::RunReport report = servoflow::run_graph(o);
  ASSERT_EQ(report.exit_code, servoflow::kExitOk) << report.message;

  const auto ref = servoflow::test::read_graph_csv(dir / "out" / "motor.reference.csv");
  ASSERT_EQ(ref.t.size(), 2001u);
  double worst[3] = {0, 0, 0};
  const char* fields[3] = {"position.0", "velocity.0", "acceleration.0"};
  for (std::size_t i = 0; i < ref.t.size(); ++i)
    for (int k = 0; k < 3; ++k) worst[k] = std::max(worst[k], std::abs(ref.v(fields[k], i) - closed_form(ref.t[i], k)));
  EXPECT_LT(worst[0], 1e-12);
  EXPECT_LT(worst[1], 1e-11);
  EXPECT_LT(worst[2], 1e-10);
  // Continuity: no sample-to-sample jump larger than the derivative allows (peak rates x 1 ms).
  const double peak_v = 1.875 * (kQ1 - kQ0) / kT, peak_a = 5.7735 * (kQ1 - kQ0) / (kT * kT);
  for (std::size_t i = 1; i < ref.t.size(); ++i) {
    EXPECT_LE(std::abs(ref.v("position.0", i) - ref.v("position.0", i - 1)), peak_v * 1e-3 * 1.001) << ref.t[i];
    EXPECT_LE(std::abs(ref.v("velocity.0", i) - ref.v("velocity.0", i - 1)), peak_a * 1e-3 * 1.001) << ref.t[i];
  }
  EXPECT_EQ(ref.v("position.0", 0), kQ0);
  EXPECT_EQ(ref.v("position.0", ref.t.size() - 1), kQ1);

  // Closed loop: at rest at the end position within 2 encoder counts, 0.95 s after the move ended.
  const auto est = servoflow::test::read_graph_csv(dir / "out" / "motor.estimate.csv");
  EXPECT_NEAR(est.v("position.0", est.t.size() - 1), kQ1, 2 * 2 * M_PI / 4096);
}

}  // namespace
