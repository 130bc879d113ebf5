// Experiment files and `servoflow experiment` / `servoflow plot`, run as child processes:
//   - every file in experiments/bad/ fails to load with the diagnostics its `# expect:` lines
//     give (and the CLI exits 1 printing them);
//   - experiments/cosines.yaml on graphs/cosines.yaml: each metric in summary.csv against its
//     closed form and against the same metric computed here from the recorded CSVs, with our
//     own join; the failing run is marked failed, the command exits 1 (0 with --keep-going);
//   - a misspelt field, found only after the run, is reported at the metric's key;
//   - plots (experiment and `servoflow plot`) are real PNG / SVG files.
// DDS domains 100-109.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "servoflow/experiment.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::slurp;

namespace {

const fs::path kDir = fs::path(SERVOFLOW_SOURCE_DIR) / "tests" / "tools";
const fs::path kExperiments = kDir / "experiments";
constexpr double kPi = 3.14159265358979323846;

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<std::string> expectations(const fs::path& file, const std::string& tag) {
  std::vector<std::string> out;
  std::ifstream in(file);
  std::string line;
  const std::string prefix = "# " + tag + ": ";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) out.push_back(line.substr(prefix.size()));
  return out;
}

class BadExperiment : public ::testing::TestWithParam<std::string> {};

TEST_P(BadExperiment, FailsWithItsExpectedDiagnostics) {
  const fs::path file = kExperiments / "bad" / GetParam();
  const auto expect = expectations(file, "expect");
  ASSERT_FALSE(expect.empty()) << file << " has no '# expect:' line";
  std::string what;
  try {
    servoflow::load_experiment(file.string());
    FAIL() << file << " loaded";
  } catch (const servoflow::ExperimentError& e) {
    what = e.what();
  }
  for (const auto& e : expect) EXPECT_NE(what.find(e), std::string::npos) << "missing: " << e << "\ngot:\n" << what;
}

std::vector<std::string> bad_files() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kExperiments / "bad")) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(Files, BadExperiment, ::testing::ValuesIn(bad_files()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.find('.'));
  return n;
});

TEST(ExperimentCli, BadFileExitsWith1AndPrintsTheDiagnostics) {
  fs::path out = out_dir("bad_cli");
  Child c({"experiment", (kExperiments / "bad" / "bad_kind.yaml").string(), "--out", out.string()});
  EXPECT_EQ(c.wait(), 1);
  EXPECT_NE(c.err().find("bad_kind.yaml:8:43: error: key 'metrics.m.kind': unknown metric kind 'rms_eror'; did you mean 'rms_error'?"),
            std::string::npos)
      << c.err();
  EXPECT_FALSE(fs::exists(out / "summary.csv")) << "nothing is run for a bad file";
  Child usage({"experiment", (kExperiments / "cosines.yaml").string()});
  EXPECT_EQ(usage.wait(), 2) << "--out is required";
  Child help({"experiment", "--help"});
  EXPECT_EQ(help.wait(), 0);
}

// summary.csv: run -> column -> cell.
std::map<std::string, std::map<std::string, std::string>> read_summary(const fs::path& file) {
  std::map<std::string, std::map<std::string, std::string>> out;
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream s(l);
    for (std::string f; std::getline(s, f, ',');) v.push_back(f);
    if (!l.empty() && l.back() == ',') v.push_back("");
    return v;
  };
  if (!std::getline(in, line)) return out;
  header = split(line);
  while (std::getline(in, line)) {
    auto cells = split(line);
    for (std::size_t i = 0; i < header.size(); ++i) out[cells.at(0)][header[i]] = i < cells.size() ? cells[i] : "";
  }
  return out;
}

double number(const std::map<std::string, std::string>& row, const std::string& key) {
  auto it = row.find(key);
  if (it == row.end() || it->second.empty()) throw std::runtime_error("no value for " + key);
  return std::stod(it->second);
}

// A recorded topic: t in ns (parsed here, independently of the runtime's reader) and columns.
struct Topic {
  std::vector<std::int64_t> t;
  std::map<std::string, std::vector<double>> col;
};

Topic read_topic(const fs::path& file) {
  servoflow::test::Csv c = servoflow::test::read_csv(file);
  Topic t;
  if (c.header.empty()) throw std::runtime_error("cannot read " + file.string());
  for (const auto& row : c.rows) t.t.push_back(std::llround(row[0] * 1e9));
  for (std::size_t i = 2; i < c.header.size(); ++i)
    for (const auto& row : c.rows) t.col[c.header[i]].push_back(row[i]);
  return t;
}

// e = reference - measured at each reference time, measured = latest sample at or before it.
std::vector<std::pair<double, double>> join(const Topic& measured, const Topic& reference, const std::string& field) {
  std::vector<std::pair<double, double>> out;
  for (std::size_t i = 0; i < reference.t.size(); ++i) {
    auto it = std::upper_bound(measured.t.begin(), measured.t.end(), reference.t[i]);
    if (it == measured.t.begin()) continue;
    std::size_t j = static_cast<std::size_t>(it - measured.t.begin()) - 1;
    out.push_back({static_cast<double>(reference.t[i]) * 1e-9, reference.col.at(field)[i] - measured.col.at(field)[j]});
  }
  return out;
}

bool is_png(const fs::path& f) {
  std::string s = slurp(f);
  return s.size() > 1000 && s.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(ExperimentCli, CosinesMetricsMatchClosedFormsAndTheRecordings) {
  fs::path out = out_dir("cosines");
  Child c({"experiment", (kExperiments / "cosines.yaml").string(), "--out", out.string(), "--jobs", "2", "--domain",
           "100"});
  ASSERT_EQ(c.wait(), 1) << "a run failed, so the command fails\n" << c.err();
  EXPECT_NE(c.err().find("run 'broken' failed (exit 1)"), std::string::npos) << c.err();

  auto summary = read_summary(out / "summary.csv");
  ASSERT_EQ(summary.size(), 3u);
  EXPECT_EQ(summary["broken"]["status"], "failed");
  EXPECT_EQ(summary["broken"]["max_err"], "") << "a failed run has no metrics";
  for (const auto& [run, a_measured] : {std::pair<std::string, double>{"base", 0.4}, {"wider", 0.3}}) {
    SCOPED_TRACE(run);
    const auto& row = summary[run];
    ASSERT_EQ(row.at("status"), "ok");
    const fs::path rec = out / "runs" / run;
    const Topic ref = read_topic(rec / "cos.reference.csv");
    const Topic meas = read_topic(rec / "cos.measured.csv");
    const Topic slow = read_topic(rec / "cos.slow.csv");
    ASSERT_GE(ref.t.size(), 1500u);
    ASSERT_EQ(slow.t.size(), (ref.t.size() + 4) / 5) << "200 Hz against 1 kHz";

    // Closed forms at the recorded stamps: e(t) = da (1 - cos(pi min(t, 1))), da = 0.5 - a.
    const double da = 0.5 - a_measured;
    double max_cf = 0, sq_cf = 0, abs_cf = 0;
    for (std::int64_t tn : ref.t) {
      double t = std::min(1.0, static_cast<double>(tn) * 1e-9);
      double e = da * (1 - std::cos(kPi * t));
      max_cf = std::max(max_cf, std::abs(e));
      sq_cf += e * e;
      abs_cf += std::abs(e);
    }
    const double n = static_cast<double>(ref.t.size());
    EXPECT_NEAR(max_cf, 2 * da, 1e-15);
    EXPECT_NEAR(number(row, "max_err"), 2 * da, 1e-12);
    EXPECT_NEAR(number(row, "rms_err"), std::sqrt(sq_cf / n), 1e-12);
    EXPECT_NEAR(number(row, "mean_abs_err"), abs_cf / n, 1e-12);
    EXPECT_NEAR(number(row, "early_max"), da, 1e-12) << "window [0, 0.5]: e(0.5) = da";
    EXPECT_NEAR(number(row, "peak_velocity"), 0.5 * kPi, 1e-12) << "a pi / T at t = T/2";
    EXPECT_NEAR(number(row, "lowest"), 0.0, 1e-15);
    EXPECT_NEAR(number(row, "highest"), 1.0, 1e-15);
    EXPECT_EQ(number(row, "reaches_1"), 1.0);
    EXPECT_EQ(number(row, "passes_1"), 0.0);

    // Distance to the path. In 1-D the measured rise stays on the reference's segment [0, 1].
    EXPECT_NEAR(number(row, "path_1d"), 0.0, 1e-15);
    // In the (angle, velocity) plane the reference traces the half ellipse
    // x = A (1 - cos u), y = A pi sin u (A = 0.5, u in [0, pi]) and stops at (1, 0); the measured
    // one the smaller ellipse with a. The distance of each measured sample to the analytic curve,
    // by a dense scan of u refined by golden-section search, is a second method for the runtime's
    // polyline through the 1 kHz samples (chord error ~ (pi/1000)^2 A / 8 ~ 1e-6).
    auto to_curve = [&](double x, double y) {
      const double A = 0.5;
      auto d2 = [&](double u) { return std::pow(A * (1 - std::cos(u)) - x, 2) + std::pow(A * kPi * std::sin(u) - y, 2); };
      double best_u = 0, best = d2(0);
      for (int k = 1; k <= 4000; ++k) {
        double u = kPi * k / 4000;
        if (d2(u) < best) best = d2(best_u = u);
      }
      double lo = std::max(0.0, best_u - kPi / 4000), hi = std::min(kPi, best_u + kPi / 4000);
      for (int it = 0; it < 60; ++it) {
        double m1 = hi - 0.618 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
        (d2(m1) < d2(m2) ? hi : lo) = d2(m1) < d2(m2) ? m2 : m1;
      }
      return std::sqrt(std::min(best, d2(0.5 * (lo + hi))));
    };
    double path_max = 0, path_sq = 0;
    std::size_t path_n = 0;
    const auto& mx = meas.col.at("position.0");
    const auto& my = meas.col.at("velocity.0");
    for (std::size_t i = 0; i < meas.t.size(); ++i) {
      double d = to_curve(mx[i], my[i]);
      path_max = std::max(path_max, d);
      if (meas.t[i] <= 500000000) {
        path_sq += d * d;
        ++path_n;
      }
    }
    EXPECT_GT(path_max, 0.05) << "the smaller ellipse is well inside the larger one";
    EXPECT_NEAR(number(row, "path_max"), path_max, 2e-6);
    EXPECT_NEAR(number(row, "path_rms"), std::sqrt(path_sq / static_cast<double>(path_n)), 2e-6);

    // The 200 Hz topic, held: closed form with the hold, and our own join of the CSVs.
    double slow_cf = 0;
    for (std::int64_t tn : ref.t) {
      if (tn > 500000000) continue;
      double t = static_cast<double>(tn) * 1e-9;
      double held = static_cast<double>((tn / 5000000) * 5000000) * 1e-9;
      slow_cf = std::max(slow_cf, std::abs(0.5 * (1 - std::cos(kPi * t)) - 0.4 * (1 - std::cos(kPi * held))));
    }
    double slow_join = 0;
    for (const auto& [t, e] : join(slow, ref, "position.0"))
      if (t <= 0.5) slow_join = std::max(slow_join, std::abs(e));
    EXPECT_NEAR(number(row, "slow_err"), slow_cf, 1e-12);
    EXPECT_NEAR(number(row, "slow_err"), slow_join, 1e-12);
    EXPECT_GT(slow_cf, 0.1 + 1e-3) << "the hold adds error, so the join rule matters here";

    // The same metrics from the CSVs with this test's own join.
    double max_j = 0, sq_j = 0, mean_pos = 0;
    auto joined = join(meas, ref, "position.0");
    ASSERT_EQ(joined.size(), ref.t.size());
    for (const auto& [t, e] : joined) {
      max_j = std::max(max_j, std::abs(e));
      sq_j += e * e;
    }
    for (double p : ref.col.at("position.0")) mean_pos += p / n;
    EXPECT_NEAR(number(row, "max_err"), max_j, 1e-15);
    EXPECT_NEAR(number(row, "rms_err"), std::sqrt(sq_j / n), 1e-15);
    EXPECT_NEAR(number(row, "mean_position"), mean_pos, 1e-12);
  }

  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("| run | status | max_err [rad] | max_err paper [rad] | rms_err [rad] |"), std::string::npos) << md;
  EXPECT_NE(md.find("| base | ok | 0.2 | 0.2 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| wider | ok | 0.4 | 0.4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| broken | failed | — |"), std::string::npos) << md;
  EXPECT_NE(md.find("**failed** (exit 1)"), std::string::npos) << md;
  EXPECT_NE(md.find("bogus"), std::string::npos) << "the child's error is quoted\n" << md;
  EXPECT_NE(md.find("| yes | no |"), std::string::npos) << md;
  EXPECT_EQ(slurp(out / "experiment.yaml"), slurp(kExperiments / "cosines.yaml"));
  const std::string log = slurp(out / "runs" / "base" / "servoflow.log");
  EXPECT_EQ(log.rfind("# servoflow run ", 0), 0u) << "the equivalent command first\n" << log;
  EXPECT_EQ(log.find("--domain"), std::string::npos) << "batched runs have no DDS participant\n" << log;
  for (const char* p : {"positions.png", "error.png", "phase.png"}) EXPECT_TRUE(is_png(out / p)) << p;
  EXPECT_NE(md.find("![error](error.png)"), std::string::npos);
}

TEST(ExperimentCli, KeepGoingExitsZeroDespiteAFailedRun) {
  fs::path out = out_dir("keep_going");
  Child c({"experiment", (kExperiments / "cosines.yaml").string(), "--out", out.string(), "--run", "broken", "--keep-going",
           "--domain", "102"});
  EXPECT_EQ(c.wait(), 0) << c.err();
  auto summary = read_summary(out / "summary.csv");
  ASSERT_EQ(summary.size(), 1u);
  EXPECT_EQ(summary["broken"]["status"], "failed");
  EXPECT_NE(c.err().find("not drawn: none of its runs completed"), std::string::npos) << c.err();
}

TEST(ExperimentCli, MisspeltFieldIsReportedAtTheMetricsKey) {
  fs::path out = out_dir("misspelt");
  Child c({"experiment", (kExperiments / "misspelt_field.yaml").string(), "--out", out.string(), "--domain", "103"});
  EXPECT_EQ(c.wait(), 1);
  EXPECT_NE(c.err().find("misspelt_field.yaml:7:71: error: key 'metrics.max_err.field': /cos/measured has no field "
                         "'positon.0'; did you mean 'position.0'?"),
            std::string::npos)
      << c.err();
  EXPECT_NE(c.err().find("misspelt_field.yaml:8:40: error: key 'metrics.gone.topic':"), std::string::npos) << c.err();
  EXPECT_NE(c.err().find("topic /cos/nothing was not recorded"), std::string::npos) << c.err();
  auto summary = read_summary(out / "summary.csv");
  EXPECT_EQ(summary["base"]["status"], "ok");
  EXPECT_EQ(summary["base"]["max_err"], "");
}

TEST(PlotCli, TimeErrorAndPathPlotsOfARecording) {
  fs::path out = out_dir("plot");
  Child run({"run", (kDir / "graphs" / "cosines.yaml").string(), "--record", (out / "rec").string(), "--domain", "104",
             "--no-progress"});
  ASSERT_EQ(run.wait(), 0) << run.err();
  const std::string rec = (out / "rec").string();
  Child time({"plot", rec, "--topics", "/cos/reference", "/cos/measured", "--fields", "position.0", "velocity.0", "--unit",
              "rad", "--out", (out / "time.png").string()});
  EXPECT_EQ(time.wait(), 0) << time.err();
  EXPECT_TRUE(is_png(out / "time.png"));
  EXPECT_NE(time.err().find("(4 lines)"), std::string::npos) << time.err();
  Child err({"plot", rec, rec, "--topics", "/cos/measured", "--fields", "position.0", "--error", "/cos/reference", "--out",
             (out / "error.svg").string()});
  EXPECT_EQ(err.wait(), 0) << err.err();
  EXPECT_NE(slurp(out / "error.svg").find("<svg"), std::string::npos);
  Child xy({"plot", rec, "--xy", "position.0,velocity.0", "--out", (out / "xy.png").string()});
  EXPECT_EQ(xy.wait(), 0) << xy.err();
  EXPECT_TRUE(is_png(out / "xy.png"));
  EXPECT_NE(xy.err().find("(6 lines)"), std::string::npos) << "every JointState topic has both fields\n" << xy.err();

  Child bad({"plot", rec, "--topics", "/cos/measured", "--fields", "positon.0", "--out", (out / "bad.png").string()});
  EXPECT_EQ(bad.wait(), 1);
  EXPECT_NE(bad.err().find("did you mean 'position.0'?"), std::string::npos) << bad.err();
  Child ext({"plot", rec, "--out", (out / "plot.jpg").string()});
  EXPECT_EQ(ext.wait(), 1);
  EXPECT_NE(ext.err().find("must end in .png or .svg"), std::string::npos) << ext.err();
  Child help({"plot", "--help"});
  EXPECT_EQ(help.wait(), 0);
}

}  // namespace
