// graphs/two_link/ablation.yaml end to end through `servoflow experiment` (7 runs, 2 at a time,
// DDS domains 110-111): the hybrid law beats each of the paper's three ablations by an order of
// magnitude, the three ablations land near the paper's figures, every run stays inside the 24 V
// supply except sampled_no_filter, which the experiment file and docs/results/two_link.md say saturates; the
// summary's max joint-1 error agrees with the one computed here from the recorded CSVs; every
// plot is a PNG. Prints the summary table and the wall time of the whole experiment.

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::Csv;
using servoflow::test::read_csv;
using servoflow::test::slurp;

namespace {

std::map<std::string, std::map<std::string, std::string>> read_summary(const fs::path& file) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::ifstream in(file);
  std::string line;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream s(l);
    for (std::string f; std::getline(s, f, ',');) v.push_back(f);
    if (!l.empty() && l.back() == ',') v.push_back("");
    return v;
  };
  std::getline(in, line);
  const auto header = split(line);
  while (std::getline(in, line)) {
    auto cells = split(line);
    for (std::size_t i = 0; i < header.size() && i < cells.size(); ++i) out[cells[0]][header[i]] = cells[i];
  }
  return out;
}

TEST(Ablation, HybridBeatsTheAblationsAndOnlyTheUnfilteredSampledRunSaturates) {
  const fs::path out = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "ablation";
  fs::remove_all(out);
  const auto t0 = std::chrono::steady_clock::now();
  Child c({"experiment", SERVOFLOW_SOURCE_DIR "/graphs/two_link/ablation.yaml", "--out", out.string(), "--jobs", "2",
           "--domain", "110"});
  ASSERT_EQ(c.wait(), 0) << c.err();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ ablation ] whole experiment (7 runs, 2 jobs, metrics, 11 plots): %.2f s wall\n%s", wall, c.err().c_str());

  auto s = read_summary(out / "summary.csv");
  const std::vector<std::string> runs = {"hybrid", "no_computed_torque", "no_feedforward", "state_feedback_only",
                                         "hybrid_measured", "sampled", "sampled_no_filter"};
  ASSERT_EQ(s.size(), runs.size());
  auto v = [&](const std::string& run, const std::string& metric) { return std::stod(s.at(run).at(metric)); };
  for (const auto& r : runs) ASSERT_EQ(s[r]["status"], "ok") << r;

  // The paper's max joint-1 errors (Figs. 4, 8, 10, 11).
  const std::map<std::string, double> paper = {
      {"no_computed_torque", 0.05}, {"no_feedforward", 0.020}, {"state_feedback_only", 0.062}};
  const double hybrid = v("hybrid", "max_err_j1");
  for (const auto& [run, value] : paper) {
    EXPECT_LT(10 * hybrid, v(run, "max_err_j1")) << run << ": the hybrid law is an order of magnitude better";
    EXPECT_NEAR(v(run, "max_err_j1"), value, 0.10 * value) << run << " against the paper";
    EXPECT_LT(v("hybrid", "rms_err_j1"), v(run, "rms_err_j1")) << run;
  }
  // The paper's 0.0008 rad: servoflow gets 2.2x that from the reference's acceleration steps
  // (docs/papers.md). Bound to what this model measures (deterministic), to 0.5 %.
  EXPECT_NEAR(hybrid, 0.0017536, 5e-3 * 0.0017536);
  EXPECT_NEAR(v("hybrid_measured", "max_err_j1"), 0.0051078, 5e-3 * 0.0051078);
  EXPECT_NEAR(v("sampled", "max_err_j1"), 0.0018179, 5e-3 * 0.0018179);

  for (const auto& r : runs) {
    if (r == "sampled_no_filter") continue;
    EXPECT_LT(v(r, "peak_voltage"), 24.0) << r;
    EXPECT_EQ(v(r, "voltage_limit_hit"), 0.0) << r;
  }
  EXPECT_EQ(v("sampled_no_filter", "voltage_limit_hit"), 1.0) << "expected to saturate (docs/results/two_link.md)";
  EXPECT_EQ(v("sampled_no_filter", "peak_voltage"), 24.0);
  // The computed tau of the desired motion is the same whatever the controller does.
  EXPECT_EQ(s["hybrid"]["peak_load_torque"], s["state_feedback_only"]["peak_load_torque"]);

  // max |q_d - q| on joint 1 from the CSVs, joined on equal time stamps (both at 10 kHz).
  const Csv ref = read_csv(out / "runs" / "hybrid" / "two_link.reference.csv");
  const Csv plant = read_csv(out / "runs" / "hybrid" / "two_link.plant_state.csv");
  ASSERT_EQ(ref.rows.size(), plant.rows.size());
  const int rp = ref.column("position.0"), pp = plant.column("position.0");
  double max_err = 0;
  for (std::size_t i = 0; i < ref.rows.size(); ++i) {
    ASSERT_EQ(ref.rows[i][0], plant.rows[i][0]);
    max_err = std::max(max_err, std::abs(ref.rows[i][static_cast<std::size_t>(rp)] - plant.rows[i][static_cast<std::size_t>(pp)]));
  }
  EXPECT_DOUBLE_EQ(hybrid, max_err);

  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("| max_err_j1 [rad] | max_err_j1 paper [rad] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 0.0008 |"), std::string::npos) << md;
  std::printf("%s", md.substr(0, md.find("## Runs")).c_str());
  std::size_t plots = 0;
  for (const auto& e : fs::directory_iterator(out)) {
    if (e.path().extension() != ".png") continue;
    ++plots;
    const std::string png = slurp(e.path());
    EXPECT_GT(png.size(), 10000u) << e.path();
    EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0) << e.path();
  }
  EXPECT_EQ(plots, 11u);
}

}  // namespace

namespace {

// graphs/icasbot/comparison.yaml (8 runs, DDS domains 112-113): the proposed Eq. (19) controller
// tracks the parabola within the paper's 1 cm and more than halves the traditional PID's error,
// its mean drum-speed error is below the paper's 0.7 rad/s, no cable goes slack, and the summary's
// distance-to-path metric equals the one computed here from the recorded CSVs.
TEST(IcasbotComparison, ProposedControllerHalvesTheTraditionalError) {
  const fs::path out = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "icasbot";
  fs::remove_all(out);
  Child c({"experiment", SERVOFLOW_SOURCE_DIR "/graphs/icasbot/comparison.yaml", "--out", out.string(), "--jobs", "2",
           "--domain", "112"});
  ASSERT_EQ(c.wait(), 0) << c.err();
  auto s = read_summary(out / "summary.csv");
  for (const char* step : {"", "_200ms"}) {
    const std::string eq19 = std::string("eq19") + step, trad = std::string("traditional") + step;
    ASSERT_EQ(s[eq19]["status"], "ok");
    const double e = std::stod(s[eq19]["max_err"]), t = std::stod(s[trad]["max_err"]);
    EXPECT_LE(e, 1.0) << eq19 << ": the paper's proposed method reaches about 1 cm";
    EXPECT_LT(e, 0.5 * t) << "a reduction of more than 50 %";
    EXPECT_LT(std::stod(s[eq19]["mean_speed_err"]), 0.7) << eq19;
  }
  // What this model measures (deterministic lockstep runs; the physical drum motors, the
  // experiment's default), to 5 %: a broken term of the law must not pass.
  const std::map<std::string, std::pair<double, double>> measured = {  // max_err cm, mean_speed_err rad/s
      {"traditional", {3.4616, 0.55055}},     {"speed_feedforward", {0.65006, 0.12864}},
      {"eq18", {0.10858, 0.045068}},          {"eq19", {0.10243, 0.044051}},
      {"traditional_200ms", {3.5072, 0.54667}}, {"speed_feedforward_200ms", {0.64967, 0.14423}},
      {"eq18_200ms", {0.27358, 0.078825}},    {"eq19_200ms", {0.24393, 0.080379}}};
  for (const auto& [run, m] : measured) {
    EXPECT_NEAR(std::stod(s[run]["max_err"]), m.first, 0.05 * m.first) << run;
    EXPECT_NEAR(std::stod(s[run]["mean_speed_err"]), m.second, 0.05 * m.second) << run;
  }
  for (const auto& [run, m] : s) EXPECT_GT(std::stod(m.at("min_tension")), 0.0) << run << ": a cable went slack";

  // Second method: the distance to the desired point at the reference's samples, from the CSVs.
  const fs::path run = out / "runs" / "eq19";
  Csv ref = read_csv(run / "icasbot.reference_pose.csv"), pose = read_csv(run / "icasbot.plant_pose.csv");
  std::map<long long, std::size_t> row_at;  // ns -> plant row (the plant samples every ms)
  for (std::size_t i = 0; i < pose.rows.size(); ++i) row_at[std::llround(pose.rows[i][0] * 1e9)] = i;
  double worst = 0;
  const int px = ref.column("pose.0");
  ASSERT_GE(px, 0);
  for (const auto& r : ref.rows) {
    if (r[0] > 5.68 + 1e-9) continue;
    auto it = row_at.find(std::llround(r[0] * 1e9));
    ASSERT_NE(it, row_at.end()) << "no plant sample at t = " << r[0];
    const auto& p = pose.rows[it->second];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (r[px + k] - p[px + k]) * (r[px + k] - p[px + k]);
    worst = std::max(worst, 100.0 * std::sqrt(d2));
  }
  EXPECT_NEAR(std::stod(s["eq19"]["max_err"]), worst, 1e-3 * worst);
  EXPECT_TRUE(fs::exists(out / "fig14_xz_path.png"));
}

}  // namespace
