// The two-link arm as a URDF: every run of graphs/two_link/ablation.yaml, once with the
// hand-written arm blocks and once with the `urdf` variant of graphs/two_link/hybrid.yaml
// (dynamics.chain_inverse, control.hybrid_chain, plant.chain on robot.urdf + robot_chain.yaml),
// in lockstep through the real runtime; the experiment's own metrics must agree to 1e-6 rad.
// The six-joint arm (graphs/arm6/joint_tracking.yaml, shortened to 1.5 s): the plant's RK4 step
// against half of it, and the ablation of the two-link paper with a per-joint PID.
// No DDS (RunOptions::dds = false); domains 193-194 if they ever need one.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "graph_csv.hpp"
#include "servoflow/experiment.hpp"
#include "servoflow/runner.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kSource = SERVOFLOW_SOURCE_DIR;

std::vector<servoflow::MetricValue> run_and_measure(const servoflow::ExperimentSpec& spec,
                                                    const servoflow::PlannedRun& planned, bool urdf,
                                                    double& wall_s) {
  servoflow::RunOptions o;
  o.graph_file = spec.graph;
  if (urdf) o.variants.push_back("urdf");
  o.variants.insert(o.variants.end(), planned.variants.begin(), planned.variants.end());
  o.sets = planned.sets;
  o.domain = 193;
  o.progress = false;
  o.dds = false;  // one process, nobody watching: the recording is the same (runner.hpp)
  o.record_dir = (fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "chain_ablation" / ((urdf ? "urdf_" : "hand_") + planned.name))
                     .string();
  fs::remove_all(o.record_dir);
  const servoflow::RunReport report = servoflow::run_graph(o);
  EXPECT_EQ(report.exit_code, servoflow::kExitOk) << planned.name << ": " << report.message;
  EXPECT_GT(report.simulated_s, 1.999) << planned.name;
  wall_s = report.wall_s;
  return servoflow::evaluate_metrics(spec, o.record_dir);
}

TEST(ChainGraph, EveryAblationRunOfTheUrdfArmEqualsTheHandWrittenOne) {
  const servoflow::ExperimentSpec spec = servoflow::load_experiment(kSource + "/graphs/two_link/ablation.yaml");
  const std::vector<servoflow::PlannedRun> runs = servoflow::plan_runs(spec, {});
  ASSERT_EQ(runs.size(), 7u);
  int compared = 0;
  for (const servoflow::PlannedRun& r : runs) {
    double wall_hand = 0, wall_urdf = 0;
    const auto hand = run_and_measure(spec, r, false, wall_hand);
    const auto urdf = run_and_measure(spec, r, true, wall_urdf);
    ASSERT_EQ(hand.size(), spec.metrics.size());
    ASSERT_EQ(urdf.size(), spec.metrics.size());
    for (std::size_t m = 0; m < spec.metrics.size(); ++m) {
      ASSERT_TRUE(hand[m].ok && urdf[m].ok) << r.name << " " << spec.metrics[m].name << ": " << hand[m].error
                                            << urdf[m].error;
      EXPECT_EQ(hand[m].samples, urdf[m].samples) << r.name << " " << spec.metrics[m].name;
      const double d = std::abs(hand[m].value - urdf[m].value);
      if (servoflow::is_error_metric(spec.metrics[m].kind)) {
        EXPECT_LT(d, 1e-6) << r.name << " " << spec.metrics[m].name;
        ++compared;
      } else {
        // Peaks (V, N·m, saturated or not): the same run within the plants' 1e-10 agreement,
        // scaled by the loop's gain; saturation flags equal.
        EXPECT_LT(d, 1e-6 * std::max(1.0, std::abs(hand[m].value))) << r.name << " " << spec.metrics[m].name;
      }
    }
    std::printf("[ chain    ] %-20s max_err_j1 %.9f (urdf %.9f, diff %.1e), max_err_j2 %.9f (diff %.1e); "
                "wall %.2f s, urdf %.2f s\n",
                r.name.c_str(), hand[0].value, urdf[0].value, std::abs(hand[0].value - urdf[0].value), hand[1].value,
                std::abs(hand[1].value - urdf[1].value), wall_hand, wall_urdf);
  }
  EXPECT_EQ(compared, 7 * 4);  // max and rms error of both joints in every run
}

// One run of the six-joint graph: max |q - q_d| per joint at the reference's time stamps, the
// peak applied voltage, and the recording folder.
struct Arm6Run {
  double max_error[6] = {0, 0, 0, 0, 0, 0};
  double worst = 0;  // over the joints
  double peak_voltage = 0;
  double error_near_t[6] = {0, 0, 0, 0, 0, 0};  // q - q_d at t = 0.99 s, the rise's end
  fs::path dir;
};

Arm6Run run_arm6(const std::string& variant) {
  servoflow::RunOptions o;
  o.graph_file = kSource + "/graphs/arm6/joint_tracking.yaml";
  if (!variant.empty()) o.variants = {variant};
  o.duration_s = 1.5;  // the rise and half a second of hold: both error peaks
  o.domain = 194;
  o.progress = false;
  o.dds = false;
  o.record_dir = (fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "arm6" / (variant.empty() ? "hybrid" : variant)).string();
  fs::remove_all(o.record_dir);
  o.record_topics = {"/arm6/reference", "/arm6/plant_state", "/arm6/voltage"};
  const servoflow::RunReport report = servoflow::run_graph(o);
  EXPECT_EQ(report.exit_code, servoflow::kExitOk) << variant << ": " << report.message;
  Arm6Run r;
  r.dir = o.record_dir;
  const auto ref = servoflow::test::read_graph_csv(r.dir / "arm6.reference.csv");
  const auto plant = servoflow::test::read_graph_csv(r.dir / "arm6.plant_state.csv");
  EXPECT_EQ(ref.t_text, plant.t_text) << "both at 1 kHz from t = 0";
  for (int j = 0; j < 6; ++j) {
    const std::string c = "position." + std::to_string(j);
    for (std::size_t i = 0; i < ref.t.size() && i < plant.t.size(); ++i) {
      r.max_error[j] = std::max(r.max_error[j], std::abs(plant.at(c)[i] - ref.at(c)[i]));
      if (ref.t_text[i] == "0.990000000") r.error_near_t[j] = plant.at(c)[i] - ref.at(c)[i];
    }
    r.worst = std::max(r.worst, r.max_error[j]);
  }
  const auto v = servoflow::test::read_graph_csv(r.dir / "arm6.voltage.csv");
  for (int j = 0; j < 6; ++j)
    for (double x : v.at("value." + std::to_string(j))) r.peak_voltage = std::max(r.peak_voltage, std::abs(x));
  std::printf("[ arm6     ] %-20s max error per joint %.3e %.3e %.3e %.3e %.3e %.3e rad, peak %.2f V\n",
              (variant.empty() ? "hybrid" : variant.c_str()), r.max_error[0], r.max_error[1], r.max_error[2],
              r.max_error[3], r.max_error[4], r.max_error[5], r.peak_voltage);
  return r;
}

TEST(Arm6Graph, TheRk4StepIsConvergedAndHybridBeatsTheAblationAndAPid) {
  const Arm6Run hybrid = run_arm6("");
  const Arm6Run fine = run_arm6("fine_step");
  // RK4's error goes as h⁴, so the 0.5 ms run is off by 16/15 of its distance to the 0.25 ms
  // one; measured 6.5e-8 rad, against tracking errors of 2e-5 rad and more.
  const auto a = servoflow::test::read_graph_csv(hybrid.dir / "arm6.plant_state.csv");
  const auto b = servoflow::test::read_graph_csv(fine.dir / "arm6.plant_state.csv");
  double step_error = 0;
  for (int j = 0; j < 6; ++j) {
    const std::string c = "position." + std::to_string(j);
    for (std::size_t i = 0; i < a.t.size(); ++i) step_error = std::max(step_error, std::abs(a.at(c)[i] - b.at(c)[i]));
  }
  std::printf("[ arm6     ] RK4 at 0.5 ms against 0.25 ms: %.2e rad\n", step_error);
  EXPECT_LT(step_error, 2e-7);
  EXPECT_GT(step_error, 0.0) << "the variant changed the step";
  // Hybrid with the joints' friction in τ: far inside the 48 V supply, tens of µrad (measured
  // 2.3e-5 to 7.6e-5 rad).
  EXPECT_LT(hybrid.worst, 1.5e-4);
  EXPECT_LT(hybrid.peak_voltage, 0.7 * 48.0);
  // With τ from RNE alone the Coulomb friction is left to the feedback: near the rise's end
  // (q̇d = 0.04 rad/s, tanh saturated, viscous part 1e-5 rad) every joint lags by f_c / (k_θ Km /
  // (r R)), 3.0 / (860 · 3.1251) = 0.56 / (860 · 0.58333) = 1.116e-3 rad on both drive sizes.
  const Arm6Run no_friction = run_arm6("no_friction_model");
  const double amplitude[6] = {0.4, -0.3, 0.4, 0.5, 0.5, 0.6};
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(-no_friction.error_near_t[j] * (amplitude[j] > 0 ? 1 : -1), 1.116e-3, 0.05 * 1.116e-3) << j;
  // The ablation and a per-joint PID on the same gains miss by a hundred times more on their
  // worst joint; the friction model alone is worth twenty.
  EXPECT_GT(no_friction.worst, 10 * hybrid.worst);
  for (const char* v : {"no_computed_torque", "no_feedforward", "state_feedback_only", "pid"}) {
    const Arm6Run r = run_arm6(v);
    EXPECT_GT(r.worst, 50 * hybrid.worst) << v;
  }
}

}  // namespace
