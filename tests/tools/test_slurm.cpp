// `servoflow experiment --executor slurm` on a single-node Slurm cluster that this test starts
// (slurm_cluster.sh: munged, slurmctld and slurmd from Debian, localhost only) and stops after
// it; skipped, saying why, where the cluster cannot start. A 40-run study (cosines_study.yaml,
// 20 samples of 2 cases) through a job array of 6 tasks gives the summary.csv and
// statistics.csv of the local executor byte for byte; --resume submits only the runs whose
// results are missing; sbatch's refusal is reported; a task that dies (its worker cannot read the
// experiment file) is reported with its Slurm state, and --resume makes its runs.
// No DDS (the Slurm tasks are batch workers without a participant).

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::slurp;

namespace {

const fs::path kDir = fs::path(SERVOFLOW_SOURCE_DIR) / "tests" / "tools";
const fs::path kStudy = kDir / "experiments" / "cosines_study.yaml";
const fs::path kCluster = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "slurm_cluster";
// A study that has not ended by then is killed (exit 137) rather than hanging the suite.
constexpr std::chrono::milliseconds kTimeout{120000};

class SlurmExecutor : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Child start(Child::Program{"/bin/bash"}, {(kDir / "slurm_cluster.sh").string(), "start", kCluster.string()});
    const int rc = start.wait();
    if (rc == 0) {
      setenv("SLURM_CONF", (kCluster / "slurm.conf").c_str(), 1);
      started_ = true;
    } else {
      why_ = "exit " + std::to_string(rc) + ": " + start.err();
    }
  }
  static void TearDownTestSuite() {
    if (!started_) return;
    Child stop(Child::Program{"/bin/bash"}, {(kDir / "slurm_cluster.sh").string(), "stop", kCluster.string()});
    stop.wait();
    unsetenv("SLURM_CONF");
  }
  void SetUp() override {
    if (!started_) GTEST_SKIP() << "no Slurm cluster: " << why_;
  }
  static fs::path out_dir(const std::string& name) {
    const fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
    fs::remove_all(d);
    return d;
  }
  static int experiment(const fs::path& out, std::vector<std::string> extra, std::string* err = nullptr) {
    std::vector<std::string> args{"experiment", kStudy.string(), "--out", out.string(), "--samples", "20", "--no-progress"};
    args.insert(args.end(), extra.begin(), extra.end());
    Child c(args, (out.string() + ".stdout"));
    const int rc = c.wait(kTimeout);
    if (err) *err = c.err();
    return rc;
  }

  void forty_run_study();
  void dead_task();

  static bool started_;
  static std::string why_;
};

bool SlurmExecutor::started_ = false;
std::string SlurmExecutor::why_;

// One test, in two parts: ctest starts each test in a process of its own and in parallel, and
// two of them would start two clusters on the same ports and folder.
TEST_F(SlurmExecutor, StudiesGiveTheLocalSummaryResumeAndReportDeadTasks) {
  {
    SCOPED_TRACE("a 40-run study, then --resume");
    forty_run_study();
  }
  {
    SCOPED_TRACE("a task that dies");
    dead_task();
  }
}

void SlurmExecutor::forty_run_study() {
  const fs::path local = out_dir("slurm_local"), slurm = out_dir("slurm_study");
  std::string err;
  ASSERT_EQ(experiment(local, {"--jobs", "2"}, &err), 0) << err;
  ASSERT_EQ(experiment(slurm, {"--executor", "slurm", "--batch", "7", "--poll", "0.2"}, &err), 0) << err;
  EXPECT_NE(err.find("40 runs in 6 array tasks of up to 7"), std::string::npos) << err;
  EXPECT_EQ(slurp(slurm / "summary.csv"), slurp(local / "summary.csv"));
  EXPECT_EQ(slurp(slurm / "statistics.csv"), slurp(local / "statistics.csv"));
  const std::string summary = slurp(slurm / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 41) << "a header and 40 runs";
  for (int t = 0; t < 6; ++t) EXPECT_TRUE(fs::exists(slurm / "slurm" / "job-1" / ("task-" + std::to_string(t) + ".txt"))) << t;

  // Three results lost: --resume submits those three only, as one task.
  for (const char* run : {"base-s0003", "taller-s0010", "taller-s0019"}) fs::remove(slurm / "runs" / run / "result.yaml");
  ASSERT_EQ(experiment(slurm, {"--executor", "slurm", "--batch", "7", "--poll", "0.2", "--resume"}, &err), 0) << err;
  EXPECT_NE(err.find("resume: 37 of 40 runs kept"), std::string::npos) << err;
  EXPECT_NE(err.find("3 runs in 1 array tasks"), std::string::npos) << err;
  EXPECT_EQ(slurp(slurm / "slurm" / "job-2" / "task-0.txt"), "base-s0003\ntaller-s0010\ntaller-s0019\n");
  EXPECT_EQ(slurp(slurm / "summary.csv"), slurp(local / "summary.csv"));
}

int scontrol(const std::vector<std::string>& args) {
  Child c(Child::Program{"/usr/bin/scontrol"}, args);
  return c.wait();
}

void SlurmExecutor::dead_task() {
  const fs::path out = out_dir("slurm_dies"), local = out_dir("slurm_dies_local");
  const fs::path copy = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / "slurm_dies.yaml";
  std::string study = slurp(kStudy);
  study.replace(study.find("../graphs/cosines.yaml"), 22, (kDir / "graphs" / "cosines.yaml").string());
  std::ofstream(copy) << study;
  auto args = [&](const fs::path& o) {
    return std::vector<std::string>{"experiment", copy.string(), "--out", o.string(), "--samples", "2", "--no-progress",
                                    "--executor", "slurm", "--batch", "3", "--poll", "0.2"};
  };
  Child refused([&] {
    auto a = args(out);
    a.insert(a.end(), {"--partition", "nosuchpartition"});
    return a;
  }());
  EXPECT_EQ(refused.wait(kTimeout), 1);
  EXPECT_NE(refused.err().find("sbatch failed (exit 1): sbatch: error: invalid partition specified: nosuchpartition"), std::string::npos)
      << refused.err();

  // The node drained, the job waits in the queue; the experiment file is removed before the
  // tasks start, so their workers cannot load it and exit 1 without making a run.
  const std::string node = [] {
    char h[256] = {};
    gethostname(h, sizeof h - 1);
    std::string s(h);
    return s.substr(0, s.find('.'));
  }();
  ASSERT_EQ(scontrol({"update", "nodename=" + node, "state=drain", "reason=servoflow test"}), 0);
  Child dies(args(out));
  ASSERT_TRUE(dies.wait_for("submitted Slurm job")) << dies.err();
  fs::remove(copy);
  ASSERT_EQ(scontrol({"update", "nodename=" + node, "state=resume"}), 0);
  EXPECT_EQ(dies.wait(kTimeout), 1);
  EXPECT_NE(dies.err().find("no result: Slurm task "), std::string::npos) << dies.err();
  EXPECT_NE(dies.err().find("_1 ended FAILED"), std::string::npos) << "task 1 holds the 4th run\n" << dies.err();
  EXPECT_NE(dies.err().find("(--resume submits it again)"), std::string::npos) << dies.err();
  EXPECT_NE(slurp(out / "summary.csv").find("taller-s0001,failed,"), std::string::npos) << slurp(out / "summary.csv");

  std::ofstream(copy) << study;
  std::string err;
  Child again([&] {
    auto a = args(out);
    a.push_back("--resume");
    return a;
  }());
  EXPECT_EQ(again.wait(kTimeout), 0) << again.err();
  EXPECT_NE(again.err().find("resume: 0 of 4 runs kept"), std::string::npos) << again.err();
  Child here(std::vector<std::string>{"experiment", copy.string(), "--out", local.string(), "--samples", "2", "--no-progress"});
  EXPECT_EQ(here.wait(kTimeout), 0) << here.err();
  EXPECT_EQ(slurp(out / "summary.csv"), slurp(local / "summary.csv"));
}

}  // namespace
