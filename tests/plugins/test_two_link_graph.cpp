// graphs/two_link/hybrid.yaml through the real runtime (plugins loaded from the build, DDS
// topics, lockstep clock, recorder), then checks on the recorded CSVs:
//   - the paper's ablation: each variant's max joint-1 tracking error against the component-level
//     closed loop (tests/unit/plants, controller evaluated at every RK4 stage), and the hybrid
//     law far below all three ablations;
//   - no run needs more than the 24 V supply (the controller never saturates);
//   - sampled control (1 kHz, encoder, filtered velocity) and the zero-error claim of a
//     consistent start;
//   - the dynamics block's τ against the plant's own load torque.
// The numbers are printed so the report can quote what the graph gives.

#include <gtest/gtest.h>

#include "graph_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "servoflow/runner.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kGraph = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/two_link/hybrid.yaml";

// The component-level closed loop's max joint-1 errors (rad), Table I, k = [100, 16, 0] V,
// continuous control from rest (tests/unit/plants/test_two_link_plant.cpp, TwoLinkAblation).
constexpr double kComponentNoComputedTorque = 0.0498;
constexpr double kComponentNoFeedforward = 0.0188;
constexpr double kComponentStateFeedbackOnly = 0.0610;
constexpr double kComponentHybrid = 0.00175;
constexpr double kComponentHybridMeasured = 0.00501;

using Csv = servoflow::test::GraphCsv;
using servoflow::test::read_graph_csv;

struct RunResult {
  double max_error[2] = {0, 0};  // max |q - q_d| per joint, rad, at the reference's time stamps
  double peak_command = 0;       // largest |V| the controller asked for
  double peak_applied = 0;       // largest |V| the driver applied
  double wall_s = 0;
  fs::path dir;
};

RunResult run(const std::string& name, const std::vector<std::string>& variants, int domain,
              std::vector<std::string> extra_topics = {}) {
  servoflow::RunOptions o;
  o.graph_file = kGraph;
  o.variants = variants;
  o.domain = domain;
  o.progress = false;
  o.record_dir = (fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name).string();
  fs::remove_all(o.record_dir);
  o.record_topics = {"/two_link/reference", "/two_link/plant_state", "/two_link/command", "/two_link/voltage"};
  o.record_topics.insert(o.record_topics.end(), extra_topics.begin(), extra_topics.end());
  const servoflow::RunReport report = servoflow::run_graph(o);
  EXPECT_EQ(report.exit_code, servoflow::kExitOk) << report.message;
  EXPECT_GT(report.simulated_s, 0.999);

  RunResult r;
  r.wall_s = report.wall_s;
  r.dir = o.record_dir;
  const Csv ref = read_graph_csv(r.dir / "two_link.reference.csv");
  const Csv plant = read_graph_csv(r.dir / "two_link.plant_state.csv");
  std::map<std::string, std::size_t> row_of;
  for (std::size_t i = 0; i < plant.t_text.size(); ++i) row_of[plant.t_text[i]] = i;
  std::size_t joined = 0;
  for (std::size_t i = 0; i < ref.t_text.size(); ++i) {
    auto it = row_of.find(ref.t_text[i]);
    if (it == row_of.end()) continue;
    ++joined;
    for (int j = 0; j < 2; ++j) {
      const std::string c = "position." + std::to_string(j);
      r.max_error[j] = std::max(r.max_error[j], std::abs(plant.at(c)[it->second] - ref.at(c)[i]));
    }
  }
  EXPECT_EQ(joined, ref.t_text.size()) << "every reference sample has a plant sample at the same time";
  EXPECT_GE(ref.t_text.size(), 1001u);
  for (const auto& [file, peak] : {std::pair<const char*, double*>{"two_link.command.csv", &r.peak_command},
                                   std::pair<const char*, double*>{"two_link.voltage.csv", &r.peak_applied}}) {
    const Csv v = read_graph_csv(r.dir / file);
    for (const char* c : {"value.0", "value.1"})
      for (double x : v.at(c)) *peak = std::max(*peak, std::abs(x));
  }
  std::printf("[ graph    ] %-34s joint-1 %.5f rad, joint-2 %.5f rad, peak %.2f V (applied %.2f V), %.2f s wall\n",
              name.c_str(), r.max_error[0], r.max_error[1], r.peak_command, r.peak_applied, r.wall_s);
  return r;
}

// The controller saturates at exactly ±24 V, so a peak below 24 means it never needed more.
void expect_within_supply(const RunResult& r) {
  EXPECT_LT(r.peak_command, 24.0);
  EXPECT_LE(r.peak_applied, 24.0);
  EXPECT_NEAR(r.peak_applied, r.peak_command, 1e-12) << "the driver applied what was asked";
}

TEST(TwoLinkGraph, AblationMatchesTheComponentLevelLoopAndHybridIsBest) {
  const RunResult hybrid = run("hybrid", {}, 41);
  const RunResult nct = run("no_computed_torque", {"no_computed_torque"}, 41);
  const RunResult nff = run("no_feedforward", {"no_feedforward"}, 41);
  const RunResult sfo = run("state_feedback_only", {"state_feedback_only"}, 41);
  const RunResult measured = run("hybrid_measured", {"hybrid_measured"}, 41);

  EXPECT_NEAR(nct.max_error[0], kComponentNoComputedTorque, 0.15 * kComponentNoComputedTorque);
  EXPECT_NEAR(nff.max_error[0], kComponentNoFeedforward, 0.15 * kComponentNoFeedforward);
  EXPECT_NEAR(sfo.max_error[0], kComponentStateFeedbackOnly, 0.15 * kComponentStateFeedbackOnly);
  // A 10 kHz hold is close enough to continuous control for the hybrid laws too, whose errors
  // come only from the acceleration steps at 0 and T (τ from the measured q̈ lags those steps,
  // hence hybrid_measured's larger error).
  EXPECT_NEAR(hybrid.max_error[0], kComponentHybrid, 0.15 * kComponentHybrid);
  EXPECT_NEAR(measured.max_error[0], kComponentHybridMeasured, 0.15 * kComponentHybridMeasured);
  for (const RunResult* r : {&nct, &nff, &sfo}) {
    EXPECT_LT(hybrid.max_error[0], 0.2 * r->max_error[0]);
    EXPECT_LT(measured.max_error[0], 0.5 * r->max_error[0]);
  }
  for (const RunResult* r : {&hybrid, &nct, &nff, &sfo, &measured}) expect_within_supply(*r);
}

// 1 kHz zero-order hold, first on the true state (hold_1khz), then with the 4096-count encoder
// and a 100 Hz velocity filter (sampled): what a real controller would get. Both must stay
// inside 24 V and far below every ablation's error.
TEST(TwoLinkGraph, SampledHybridControlStaysWithinTheSupply) {
  const RunResult hold = run("hold_1khz", {"hold_1khz"}, 42);
  const RunResult sampled = run("sampled", {"sampled"}, 42, {"/two_link/estimate"});
  std::printf("[ graph    ] ZOH cost, joint-1: continuous (component) %.5f, 1 kHz hold %.5f, "
              "1 kHz hold + encoder %.5f rad\n", kComponentHybrid, hold.max_error[0], sampled.max_error[0]);
  for (const RunResult* r : {&hold, &sampled}) {
    expect_within_supply(*r);
    EXPECT_LT(r->max_error[0], 0.2 * kComponentNoFeedforward);  // the smallest ablation error
  }
  // The estimate is what the controller saw: the truth floored to whole counts (2π/4096 rad).
  const Csv est = read_graph_csv(sampled.dir / "two_link.estimate.csv");
  const Csv plant = read_graph_csv(sampled.dir / "two_link.plant_state.csv");
  std::map<std::string, std::size_t> row_of;
  for (std::size_t i = 0; i < plant.t_text.size(); ++i) row_of[plant.t_text[i]] = i;
  ASSERT_GE(est.t_text.size(), 2001u);
  double worst = 0;
  for (std::size_t i = 0; i < est.t_text.size(); ++i) {
    const std::size_t k = row_of.at(est.t_text[i]);
    for (const char* c : {"position.0", "position.1"}) {
      const double d = plant.at(c)[k] - est.at(c)[i];
      EXPECT_GE(d, -1e-12);
      worst = std::max(worst, d);
    }
  }
  EXPECT_LT(worst, 2.0 * M_PI / 4096.0 + 1e-12);
  EXPECT_GT(worst, 0.0);
}

// Section III: x(0) = x_d(0) with d cancelled gives zero error in continuous time (1e-14 rad at
// the component level over the 1 s rise). Through the graph only the zero-order hold's error
// remains: far below the error of starting from rest, and first order in the hold period
// (10 kHz against 100 kHz: about 10x).
TEST(TwoLinkGraph, ConsistentStartLeavesOnlyTheHoldError) {
  const RunResult r10 = run("consistent_start", {"consistent_start"}, 43);
  const RunResult r100 = run("consistent_start_fast", {"consistent_start", "fast"}, 43);
  EXPECT_LT(r10.max_error[0], 0.2 * kComponentHybrid);
  EXPECT_LT(r10.max_error[1], 0.2 * kComponentHybrid);
  const double ratio = r10.max_error[0] / r100.max_error[0];
  std::printf("[ graph    ] consistent start: 10 kHz / 100 kHz error ratio %.2f\n", ratio);
  EXPECT_GT(ratio, 5.0);
  EXPECT_LT(ratio, 20.0);
  expect_within_supply(r10);
}

// The dynamics block's τ from the desired trajectory against the plant's own M q̈ + C q̇ + G:
// while the arm tracks (away from the acceleration steps at 0 and T) they must agree closely,
// and dτ/dt too.
TEST(TwoLinkGraph, DesiredLoadTorqueMatchesThePlantWhileTracking) {
  const RunResult r = run("load_torque", {}, 44, {"/two_link/load_torque", "/two_link/load_torque_truth"});
  const Csv want = read_graph_csv(r.dir / "two_link.load_torque.csv");
  const Csv got = read_graph_csv(r.dir / "two_link.load_torque_truth.csv");
  ASSERT_EQ(want.t_text, got.t_text);
  double peak_tau = 0, worst_tau = 0, peak_rate = 0, worst_rate = 0;
  for (std::size_t i = 0; i < want.t_text.size(); ++i) {
    const double t = want.t[i];
    for (int j = 0; j < 2; ++j) {
      const std::string e = "effort." + std::to_string(j), v = "velocity." + std::to_string(j);
      peak_tau = std::max(peak_tau, std::abs(want.at(e)[i]));
      peak_rate = std::max(peak_rate, std::abs(want.at(v)[i]));
      if (t < 0.2 || (t > 0.8 && t < 1.2)) continue;
      worst_tau = std::max(worst_tau, std::abs(want.at(e)[i] - got.at(e)[i]));
      worst_rate = std::max(worst_rate, std::abs(want.at(v)[i] - got.at(v)[i]));
    }
  }
  std::printf("[ graph    ] load torque: peak %.3f N*m, worst |desired - plant| %.4f N*m; "
              "peak dtau/dt %.3f N*m/s, worst %.4f N*m/s\n", peak_tau, worst_tau, peak_rate, worst_rate);
  EXPECT_GT(peak_tau, 10.0);  // gravity alone is 2 g N*m on joint 1 at rest
  EXPECT_LT(worst_tau, 0.01 * peak_tau);
  EXPECT_LT(worst_rate, 0.05 * peak_rate);
}

}  // namespace
