// The two-link arm as a URDF: every run of graphs/two_link/ablation.yaml, once with the
// hand-written arm blocks and once with the `urdf` variant of graphs/two_link/hybrid.yaml
// (dynamics.chain_inverse, control.hybrid_chain, plant.chain on robot.urdf + robot_chain.yaml),
// in lockstep through the real runtime; the experiment's own metrics must agree to 1e-6 rad.
// No DDS (RunOptions::dds = false); domain 193 if it ever needs one.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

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

}  // namespace
