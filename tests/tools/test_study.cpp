// Studies: the sweep: and monte_carlo: sections of experiment files.
//   - plan_runs(): the sweep's expansion (every combination in odometer order, zip, ranges,
//     relative values), the Monte Carlo draws (bounds and moments, `with`, the same draws for
//     every case, the same seed the same values, the first N samples of a larger study), every
//     key checked against the graph at its line in the file;
//   - `servoflow experiment` on experiments/cosines_study.yaml: every run's max_err against its
//     closed form 2 |A - a|, the statistics against this test's own from summary.csv, the drawn
//     values in run.yaml and in the graph the run ran; the same seed gives byte-identical
//     outputs; batched runs give the results and recordings of one process per run; --resume
//     and --samples.
// DDS domains 225-226 (the process executor, 2 jobs).

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "servoflow/experiment.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::PlannedRun;
using servoflow::test::Child;
using servoflow::test::slurp;

namespace {

const fs::path kDir = fs::path(SERVOFLOW_SOURCE_DIR) / "tests" / "tools";
const fs::path kStudy = kDir / "experiments" / "cosines_study.yaml";

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// An experiment file on graphs/cosines.yaml (reference a = 0.5, measured and slow a = 0.4, all
// with duration 1).
fs::path write_experiment(const std::string& name, const std::string& body) {
  const fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "study_files";
  fs::create_directories(d);
  const fs::path f = d / (name + ".yaml");
  std::ofstream(f) << "graph: " << (kDir / "graphs" / "cosines.yaml").string() << "\n" << body;
  return f;
}

std::vector<PlannedRun> plan(const fs::path& file) { return servoflow::plan_runs(servoflow::load_experiment(file.string()), {}); }

std::string text(const PlannedRun& r, const std::string& key) {
  for (const auto& [k, v] : r.values)
    if (k == key) return v;
  ADD_FAILURE() << r.name << " has no value for " << key;
  return "";
}
double value(const PlannedRun& r, const std::string& key) { return std::stod(text(r, key)); }

std::string load_error(const fs::path& file) {
  try {
    plan(file);
  } catch (const servoflow::ExperimentError& e) {
    return e.what();
  }
  return "";
}

TEST(StudyPlan, SweepIsEveryCombinationWithTheLastKeyChangingFastest) {
  const auto runs = plan(write_experiment("product", R"(
runs: [{name: base, sets: [slow.amplitude=0.3]}]
sweep:
  parameters:
    measured.amplitude: [0.3, 0.4]
    reference.amplitude: {from: 0.5, to: 0.7, steps: 3}
)"));
  ASSERT_EQ(runs.size(), 6u);
  const double measured[] = {0.3, 0.3, 0.3, 0.4, 0.4, 0.4}, reference[] = {0.5, 0.6, 0.7, 0.5, 0.6, 0.7};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SCOPED_TRACE(runs[i].name);
    EXPECT_EQ(runs[i].name, "base-p00" + std::to_string(i));
    EXPECT_EQ(runs[i].group, "base") << "a sweep alone: the case's statistics pool its points";
    EXPECT_EQ(runs[i].point, static_cast<long>(i));
    EXPECT_EQ(runs[i].sample, -1);
    EXPECT_EQ(value(runs[i], "measured.amplitude"), measured[i]);
    EXPECT_NEAR(value(runs[i], "reference.amplitude"), reference[i], 1e-15);
    // The run's own sets first, then the study's: the study wins over the case.
    ASSERT_EQ(runs[i].sets.size(), 3u);
    EXPECT_EQ(runs[i].sets[0], "slow.amplitude=0.3");
    EXPECT_EQ(runs[i].sets[1], "measured.amplitude=" + text(runs[i], "measured.amplitude"));
  }
  EXPECT_EQ(text(runs[0], "reference.amplitude"), "0.5") << "a range's ends exactly as written";
  EXPECT_EQ(text(runs[2], "reference.amplitude"), "0.7");
}

TEST(StudyPlan, ZipRelativeLogAndStepSweeps) {
  const auto zip = plan(write_experiment("zip", R"(
runs: [{name: z}]
sweep:
  combine: zip
  parameters:
    measured.amplitude: {values: [0.5, 1.5, 2], relative: true}
    reference.duration: {from: 0.5, to: 2, steps: 3, spacing: log}
    slow.amplitude: {from: 0.1, to: 0.3, step: 0.1}
)"));
  ASSERT_EQ(zip.size(), 3u) << "zip: point i takes every list's i-th value";
  const double measured[] = {0.2, 0.6, 0.8}, duration[] = {0.5, 1.0, 2.0}, slow[] = {0.1, 0.2, 0.3};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(value(zip[i], "measured.amplitude"), measured[i], 1e-15) << "factors of the nominal 0.4";
    EXPECT_NEAR(value(zip[i], "reference.duration"), duration[i], 1e-15) << "log spacing: 0.5, 1, 2";
    EXPECT_NEAR(value(zip[i], "slow.amplitude"), slow[i], 1e-15);
  }
  const std::string unequal = load_error(write_experiment("zip_unequal", R"(
runs: [{name: z}]
sweep:
  combine: zip
  parameters:
    measured.amplitude: [0.1, 0.2]
    reference.amplitude: [0.1, 0.2, 0.3]
)"));
  EXPECT_NE(unequal.find("zip_unequal.yaml:7:5: error: key 'sweep.parameters': combine: zip pairs the i-th values of every key, "
                         "so every key needs as many values (measured.amplitude: 2, reference.amplitude: 3)"),
            std::string::npos)
      << unequal;
}

// Monte Carlo draws of one file, per sample (of the first case) key -> value.
TEST(StudyPlan, MonteCarloDrawsStayInTheirBoundsWithTheirMoments) {
  const auto runs = plan(write_experiment("mc", R"(
runs: [{name: base}, {name: taller, sets: [reference.amplitude=0.6]}]
monte_carlo:
  samples: 2000
  seed: 5
  parameters:
    measured.amplitude: ±20%
    reference.duration: {distribution: log_uniform, from: 0.5, to: 2}
    slow.amplitude: {distribution: normal, std: 0.01, min: 0.38, max: 0.43}
    measured.duration: {relative: 10%, with: [slow.duration]}
)"));
  ASSERT_EQ(runs.size(), 4000u);
  const double n = 2000;
  double sum_a = 0, sum_a2 = 0, below_1 = 0, sum_slow = 0;
  for (std::size_t s = 0; s < 2000; ++s) {
    const PlannedRun& r = runs[s];
    ASSERT_EQ(r.name, "base-s" + std::string(s < 10 ? "000" : s < 100 ? "00" : s < 1000 ? "0" : "") + std::to_string(s));
    ASSERT_EQ(runs[2000 + s].values, r.values) << "every case runs on the same samples: " << r.name;
    const double a = value(r, "measured.amplitude"), d = value(r, "reference.duration"), slow = value(r, "slow.amplitude");
    ASSERT_GE(a, 0.4 * 0.8);
    ASSERT_LE(a, 0.4 * 1.2);
    ASSERT_GE(d, 0.5);
    ASSERT_LE(d, 2.0);
    ASSERT_GE(slow, 0.38);
    ASSERT_LE(slow, 0.43);
    ASSERT_EQ(text(r, "measured.duration"), text(r, "slow.duration")) << "`with`: the same factor of the same nominal 1";
    ASSERT_GE(value(r, "measured.duration"), 0.9);
    ASSERT_LE(value(r, "measured.duration"), 1.1);
    sum_a += a, sum_a2 += a * a, sum_slow += slow;
    below_1 += d < 1.0;
  }
  // Uniform on [0.32, 0.48]: mean 0.4, variance 0.16^2 / 12; log-uniform on [0.5, 2]: half below 1.
  const double var_a = 0.16 * 0.16 / 12, mean_a = sum_a / n;
  EXPECT_NEAR(mean_a, 0.4, 5 * std::sqrt(var_a / n));
  EXPECT_NEAR(sum_a2 / n - mean_a * mean_a, var_a, 5 * var_a * std::sqrt(0.8 / n));  // var of (x-m)^2: 4/5 var^2
  EXPECT_NEAR(below_1 / n, 0.5, 5 * 0.5 / std::sqrt(n));
  // Normal(0.4, 0.01) truncated to [0.38, 0.43] (-2 and +3 std): mean 0.4 + 0.01 (phi(-2) - phi(3)) / (Phi(3) - Phi(-2)).
  const double phi2 = 0.053990966513188063, phi3 = 0.0044318484119380075, mass = 0.99865010196837 - 0.022750131948179209;
  EXPECT_NEAR(sum_slow / n, 0.4 + 0.01 * (phi2 - phi3) / mass, 5 * 0.01 / std::sqrt(n));
}

TEST(StudyPlan, TheSameSeedGivesTheSameValuesAndTheFirstSamplesOfALargerStudy) {
  const std::string body = R"(
runs: [{name: base}]
monte_carlo:
  samples: SAMPLES
  seed: SEED
  parameters:
    measured.amplitude: ±20%
    reference.duration: {distribution: normal, mean: 1, std: 0.05}
)";
  auto file = [&](const std::string& name, const std::string& samples, const std::string& seed) {
    std::string b = body;
    b.replace(b.find("SAMPLES"), 7, samples);
    b.replace(b.find("SEED"), 4, seed);
    return write_experiment(name, b);
  };
  const auto a = plan(file("seed_a", "50", "123")), b = plan(file("seed_b", "50", "123"));
  const auto other = plan(file("seed_c", "50", "124")), more = plan(file("seed_d", "200", "123"));
  ASSERT_EQ(a.size(), 50u);
  std::size_t differ = 0;
  for (std::size_t s = 0; s < 50; ++s) {
    EXPECT_EQ(a[s].values, b[s].values) << s;
    EXPECT_EQ(a[s].sets, b[s].sets) << s;
    EXPECT_EQ(a[s].values, more[s].values) << "sample " << s << " depends on the seed and its index only";
    differ += a[s].values != other[s].values;
  }
  EXPECT_EQ(differ, 50u) << "another seed, other values";
  EXPECT_NE(a[0].values, a[1].values);
}

TEST(StudyPlan, KeysAreCheckedAgainstTheGraphAtTheirLine) {
  const std::string what = load_error(write_experiment("bad_keys", R"(
runs: [{name: base}]
monte_carlo:
  samples: 3
  seed: 1
  parameters:
    measurd.amplitude: ±20%
    measured.amplitud: ±20%
    measured.channels: {relative: 5%}
    clock.mode: ±10%
)"));
  for (const char* expect :
       {"bad_keys.yaml:8:5: error: key 'measurd.amplitude': in run 'base': names no node or definition 'measurd'; did you mean 'measured'?",
        "bad_keys.yaml:9:5: error: key 'measured.amplitud': in run 'base': node 'measured' (trajectory.cosine) has no parameter "
        "'amplitud'; did you mean 'amplitude'?",
        "bad_keys.yaml:11:5: error: key 'clock.mode': in run 'base': the nominal value is 'lockstep', not a number, and its "
        "distribution is relative"})
    EXPECT_NE(what.find(expect), std::string::npos) << "missing: " << expect << "\ngot:\n" << what;
  EXPECT_EQ(what.find("measured.channels"), std::string::npos) << "a parameter left at its default has its bound value:\n" << what;
}

// ---- the command ----------------------------------------------------------------------------

using Table = std::map<std::string, std::map<std::string, std::string>>;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) v.push_back(f);
  if (!line.empty() && line.back() == ',') v.push_back("");
  return v;
}

// A CSV by its first column: row -> column -> cell (statistics.csv: "group/metric").
Table read_table(const fs::path& file, int key_columns = 1) {
  Table out;
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return out;
  const auto header = split(line);
  while (std::getline(in, line)) {
    const auto cells = split(line);
    const std::string key = key_columns == 1 ? cells.at(0) : cells.at(0) + "/" + cells.at(1);
    for (std::size_t i = 0; i < header.size(); ++i) out[key][header[i]] = i < cells.size() ? cells[i] : "";
  }
  return out;
}

double quantile7(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  return lo + 1 < v.size() ? v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]) : v[lo];
}

// Every file below dir (relative name -> contents), optionally only those ending in `ext`.
std::map<std::string, std::string> files_below(const fs::path& dir, const std::string& ext = "") {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && (ext.empty() || e.path().extension() == ext))
      out[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return out;
}

int run_study(const fs::path& out, std::vector<std::string> extra = {}, std::string* err = nullptr) {
  std::vector<std::string> args{"experiment", kStudy.string(), "--out", out.string(), "--no-progress"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child c(args, (out.parent_path() / (out.filename().string() + ".stdout")).string());
  const int rc = c.wait();
  if (err) *err = c.err();
  if (rc != 0) ADD_FAILURE() << c.err();
  return rc;
}

TEST(StudyCli, CosinesStudyMatchesItsClosedFormAndItsOwnStatistics) {
  const fs::path out = out_dir("cosines_study");
  ASSERT_EQ(run_study(out, {"--jobs", "2"}), 0);
  Table summary = read_table(out / "summary.csv");
  ASSERT_EQ(summary.size(), 16u);
  std::map<std::string, std::vector<double>> max_err, lowest;
  for (const auto& [run, row] : summary) {
    SCOPED_TRACE(run);
    ASSERT_EQ(row.at("status"), "ok");
    const double a = std::stod(row.at("measured.amplitude")), A = row.at("case") == "base" ? 0.5 : 0.6;
    EXPECT_GE(a, 0.32);
    EXPECT_LE(a, 0.48);
    EXPECT_NEAR(std::stod(row.at("max_err")), 2 * (A - a), 1e-12) << "e(t) = (A - a)(1 - cos pi t), max at t = 1";
    max_err[row.at("case")].push_back(std::stod(row.at("max_err")));
    lowest[row.at("case")].push_back(std::stod(row.at("lowest")));
    if (row.at("case") == "taller") {
      EXPECT_EQ(row.at("measured.amplitude"), summary.at("base" + run.substr(6)).at("measured.amplitude")) << "the same samples";
    }
  }
  // statistics.csv against this test's own statistics of summary.csv's values.
  const Table stats = read_table(out / "statistics.csv", 2);
  for (const char* c : {"base", "taller"}) {
    SCOPED_TRACE(c);
    const auto& v = max_err[c];
    double mean = 0, ss = 0;
    for (double x : v) mean += x / static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    const auto& row = stats.at(std::string(c) + "/max_err");
    EXPECT_EQ(row.at("runs"), "8");
    EXPECT_EQ(row.at("failed"), "0");
    EXPECT_NEAR(std::stod(row.at("mean")), mean, 1e-15);
    EXPECT_NEAR(std::stod(row.at("std")), std::sqrt(ss / 7), 1e-15);
    for (auto [col, p] : {std::pair<const char*, double>{"p5", 0.05}, {"p25", 0.25}, {"p50", 0.5}, {"p75", 0.75}, {"p95", 0.95}})
      EXPECT_NEAR(std::stod(row.at(col)), quantile7(v, p), 1e-15) << col;
    EXPECT_EQ(std::stod(row.at("worst")), *std::max_element(v.begin(), v.end())) << "an error's worst is its largest";
    EXPECT_EQ(std::stod(stats.at(std::string(c) + "/lowest").at("worst")),
              *std::min_element(lowest[c].begin(), lowest[c].end()))
        << "kind min: the worst is the smallest";
  }
  // The taller reference adds 2 * 0.1 to every run's error.
  EXPECT_NEAR(std::stod(stats.at("taller/max_err").at("mean")) - std::stod(stats.at("base/max_err").at("mean")), 0.2, 1e-12);

  // run.yaml: the drawn value, and the graph as the run ran it carries it.
  const YAML::Node run_yaml = YAML::LoadFile((out / "runs" / "taller-s0003" / "run.yaml").string());
  EXPECT_EQ(run_yaml["study"]["case"].as<std::string>(), "taller");
  EXPECT_EQ(run_yaml["study"]["sample"].as<int>(), 3);
  EXPECT_EQ(run_yaml["study"]["seed"].as<int>(), 11);
  const std::string drawn = summary.at("taller-s0003").at("measured.amplitude");
  EXPECT_EQ(run_yaml["study"]["values"]["measured.amplitude"].as<std::string>(), drawn);
  EXPECT_EQ(run_yaml["resolved"]["nodes"]["measured"]["params"]["amplitude"].as<double>(), std::stod(drawn)) << slurp(out / "runs" / "taller-s0003" / "run.yaml");
  EXPECT_EQ(run_yaml["resolved"]["nodes"]["reference"]["params"]["amplitude"].as<double>(), 0.6);

  // A study keeps the CSVs of failed runs only (recordings: failed), and its outputs.
  EXPECT_TRUE(files_below(out / "runs", ".csv").empty());
  EXPECT_TRUE(fs::exists(out / "runs" / "base-s0000" / "result.yaml"));
  for (const char* png : {"box_max_err.png", "max_err_vs_a.png"}) {
    const std::string s = slurp(out / png);
    EXPECT_TRUE(s.size() > 1000 && s.compare(0, 4, "\x89PNG") == 0) << png;
  }
  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("Monte Carlo: 8 samples, seed 11"), std::string::npos) << md;
  EXPECT_NE(md.find("| case | runs | failed | mean | std | p5 | p50 | p95 | worst |"), std::string::npos) << md;
  EXPECT_NE(md.find("| taller | 8 | 0 |"), std::string::npos) << md;
  EXPECT_NE(md.find("![box_max_err](box_max_err.png)"), std::string::npos) << md;
}

TEST(StudyCli, TheSameSeedGivesAByteIdenticalStudy) {
  const fs::path a = out_dir("study_same_a"), b = out_dir("study_same_b");
  ASSERT_EQ(run_study(a, {"--jobs", "2"}), 0);
  ASSERT_EQ(run_study(b, {"--jobs", "1"}), 0);
  for (const char* f : {"summary.csv", "statistics.csv", "summary.md"}) EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  const auto ra = files_below(a / "runs", ".yaml"), rb = files_below(b / "runs", ".yaml");
  ASSERT_EQ(ra.size(), 32u) << "run.yaml and result.yaml of 16 runs";
  for (const auto& [name, content] : ra) {
    if (name.find("result.yaml") != std::string::npos) {
      EXPECT_EQ(content, rb.at(name)) << name;
      continue;
    }
    // run.yaml names its own folder in the command line; the rest is the same.
    std::string x = content, y = rb.at(name);
    for (std::string* s : {&x, &y}) {
      const auto p = s->find("command_line:");
      s->erase(p, s->find('\n', p) - p);
    }
    EXPECT_EQ(x, y) << name;
  }
}

TEST(StudyCli, BatchedRunsGiveTheResultsAndRecordingsOfOneProcessPerRun) {
  const fs::path batched = out_dir("study_batched"), processes = out_dir("study_processes");
  ASSERT_EQ(run_study(batched, {"--recordings", "all", "--jobs", "2"}), 0);
  ASSERT_EQ(run_study(processes, {"--recordings", "all", "--executor", "process", "--jobs", "2", "--domain", "225"}), 0);
  EXPECT_EQ(slurp(batched / "summary.csv"), slurp(processes / "summary.csv"));
  EXPECT_EQ(slurp(batched / "statistics.csv"), slurp(processes / "statistics.csv"));
  const auto a = files_below(batched / "runs", ".csv"), b = files_below(processes / "runs", ".csv");
  ASSERT_EQ(a.size(), 16u * 6) << "every topic of every run (recordings: all)";
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, content] : a) EXPECT_TRUE(content == b.at(name)) << name << " differs";
  EXPECT_NE(slurp(processes / "runs" / "base-s0000" / "servoflow.log").find("--domain 22"), std::string::npos)
      << "the process executor's runs are on their own domains";
}

TEST(StudyCli, ResumeKeepsFinishedRunsAndSamplesTakesTheFirstOnes) {
  const fs::path out = out_dir("study_resume");
  ASSERT_EQ(run_study(out), 0);
  const std::string before = slurp(out / "summary.csv");
  fs::remove(out / "runs" / "taller-s0005" / "result.yaml");
  fs::remove(out / "runs" / "base-s0001" / "result.yaml");
  std::string err;
  ASSERT_EQ(run_study(out, {"--resume"}, &err), 0);
  EXPECT_NE(err.find("resume: 14 of 16 runs kept"), std::string::npos) << err;
  EXPECT_EQ(slurp(out / "summary.csv"), before);
  EXPECT_TRUE(fs::exists(out / "runs" / "taller-s0005" / "result.yaml"));

  const fs::path few = out_dir("study_samples");
  ASSERT_EQ(run_study(few, {"--samples", "3"}), 0);
  const Table all = read_table(out / "summary.csv"), first = read_table(few / "summary.csv");
  ASSERT_EQ(first.size(), 6u);
  for (const auto& [run, row] : first) EXPECT_EQ(row, all.at(run)) << run;

  Child no_mc({"experiment", (kDir / "experiments" / "cosines.yaml").string(), "--out", few.string(), "--samples", "3"});
  EXPECT_EQ(no_mc.wait(), 2);
  EXPECT_NE(no_mc.err().find("has no monte_carlo: section"), std::string::npos) << no_mc.err();
}

}  // namespace
