// The servoflow binary: exit codes, usage errors, plugin listing, dot output, a graph split into
// two processes in lockstep, and SIGINT on a realtime run.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>

#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::read_csv;
using servoflow::test::slurp;

namespace {

const std::string kMotorPid = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("servoflow_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Cli, UsageErrorsExitWith2) {
  Child none({});
  EXPECT_EQ(none.wait(), 2);
  Child bogus({"bogus"});
  EXPECT_EQ(bogus.wait(), 2);
  Child missing({"run"});
  EXPECT_EQ(missing.wait(), 2);
  EXPECT_NE(missing.err().find("graph is required"), std::string::npos) << missing.err();
  Child nofile({"check", "/nonexistent.yaml"});
  EXPECT_EQ(nofile.wait(), 2);
  Child help({"run", "--help"});
  EXPECT_EQ(help.wait(), 0);
}

// Every option's value is checked before anything runs: a usage error (exit 2) naming the
// option and what it expects, never a silent default or a raw library message.
TEST(Cli, BadOptionValuesAreUsageErrorsBeforeAnythingRuns) {
  const fs::path d = temp_dir("options");
  const std::string missing = (d / "no_such_folder" / "x.png").string();
  struct Case {
    std::vector<std::string> args;
    std::string expect;
  };
  const std::string exp = SERVOFLOW_SOURCE_DIR "/tests/tools/experiments/cosines.yaml";
  for (const Case& c : std::vector<Case>{
           {{"tune", kMotorPid, "--loop", "pid", "--duration", "-1"}, "--duration: '-1' is not valid: expected seconds > 0"},
           {{"tune", kMotorPid, "--loop", "pid", "--duration", "0"}, "expected seconds > 0"},
           {{"tune", kMotorPid, "--loop", "pid", "--relay-amplitude", "0"}, "--relay-amplitude: '0' is not valid: expected an amplitude > 0"},
           {{"tune", kMotorPid, "--loop", "pid", "--relay-amplitude", "-0.5"}, "expected an amplitude > 0"},
           {{"tune", kMotorPid, "--loop", "pid", "--step", "-1"}, "--step: '-1' is not valid: expected a step > 0"},
           {{"tune", kMotorPid, "--loop", "pid", "--kp-start", "0"}, "--kp-start: '0' is not valid: expected a gain > 0"},
           {{"tune", kMotorPid, "--loop", "pid", "--kp-start", "nan"}, "expected a gain > 0"},
           {{"jog", "--channel", "0", "--pwm", "5", "--for", "1e9"}, "--for '1e9': expected a duration > 0 and at most 10 min"},
           {{"echo", "/motor/command", "-n", "-1"}, "'-1' is not valid: expected a number of samples, a whole number 1.."},
           {{"echo", "/motor/command", "-n", "0"}, "a whole number 1.."},
           {{"run", kMotorPid, "--duration", "-2"}, "--duration: '-2' is not valid: expected seconds > 0"},
           {{"record", "/x", "--out", d.string(), "--duration", "0"}, "expected seconds > 0"},
           {{"hz", "/x", "--window", "-1"}, "--window: '-1' is not valid"},
           {{"experiment", exp, "--out", d.string(), "--jobs", "0"}, "--jobs: '0' is not valid: expected a number of runs at a time, a whole number 1..256"},
           {{"plot", d.string(), "--out", missing}, "the folder '" + (d / "no_such_folder").string() + "' does not exist"},
           {{"graph", kMotorPid, "--out", missing}, "does not exist (create it first)"},
       }) {
    Child child(c.args);
    const int rc = child.wait();
    EXPECT_EQ(rc, 2) << c.args[0] << " ... " << c.args.back() << ":\n" << child.err();
    EXPECT_NE(child.err().find(c.expect), std::string::npos) << "expected '" << c.expect << "' in:\n" << child.err();
    EXPECT_EQ(child.err().find("1.79769e+308"), std::string::npos) << child.err();
  }
  EXPECT_FALSE(fs::exists(d / "no_such_folder"));
}

TEST(Cli, GraphErrorsExitWith1AndNameTheFile) {
  Child c({"check", SERVOFLOW_SOURCE_DIR "/tests/runtime/graphs/bad/unit_mismatch.yaml"});
  EXPECT_EQ(c.wait(), 1);
  EXPECT_NE(c.err().find("unit_mismatch.yaml:7:18: error: node 'g'"), std::string::npos) << c.err();
}

TEST(Cli, PluginsListsPortsAndParameters) {
  Child c({"plugins", "control.pid"});
  // stdout is not captured by Child; the exit code and a second, failing lookup are checked.
  EXPECT_EQ(c.wait(), 0);
  Child bad({"plugins", "control.pdi"});
  EXPECT_EQ(bad.wait(), 1);
  EXPECT_NE(bad.err().find("did you mean 'control.pid'?"), std::string::npos) << bad.err();
}

TEST(Cli, GraphDotWritesAFile) {
  fs::path d = temp_dir("dot");
  Child c({"graph", kMotorPid, "--dot", "-o", (d / "g.dot").string()});
  ASSERT_EQ(c.wait(), 0) << c.err();
  std::string dot = slurp(d / "g.dot");
  EXPECT_NE(dot.find("digraph \"motor_pid\""), std::string::npos);
  EXPECT_NE(dot.find("\"plant\" -> \"/motor/plant_state\""), std::string::npos);
  EXPECT_NE(dot.find("cluster_rig"), std::string::npos);
}

// The same graph split into its two processes gives the same recordings as in one process.
TEST(Cli, TwoProcessesInLockstepMatchOneProcess) {
  fs::path d = temp_dir("split");
  const std::string domain = "81";
  {
    Child one({"run", kMotorPid, "--domain", domain, "--no-progress", "--record", (d / "one").string()});
    ASSERT_EQ(one.wait(), 0) << one.err();
  }
  Child rig({"run", kMotorPid, "--process", "rig", "--domain", domain, "--no-progress", "--record", (d / "rig").string()});
  Child ctl({"run", kMotorPid, "--process", "control", "--domain", domain, "--no-progress", "--record",
             (d / "control").string()});
  int ctl_rc = ctl.wait();
  int rig_rc = rig.wait();
  ASSERT_EQ(ctl_rc, 0) << "control:\n" << ctl.err() << "\nrig:\n" << rig.err();
  ASSERT_EQ(rig_rc, 0) << "rig:\n" << rig.err();
  int compared = 0;
  for (const char* proc : {"rig", "control"}) {
    for (const auto& e : fs::directory_iterator(d / proc)) {
      if (e.path().extension() != ".csv") continue;
      EXPECT_EQ(slurp(e.path()), slurp(d / "one" / e.path().filename())) << proc << "/" << e.path().filename();
      ++compared;
    }
  }
  EXPECT_EQ(compared, 6);
}

// Three processes, every edge but the trajectory's crossing between them, in both directions: the
// start barrier of three and the fetches record what one process records.
TEST(Cli, ThreeProcessesInLockstepMatchOneProcess) {
  fs::path d = temp_dir("three");
  fs::copy_file(SERVOFLOW_SOURCE_DIR "/graphs/examples/motor.yaml", d / "motor.yaml");
  std::string g = slurp(kMotorPid);
  const std::string split = "processes:\n  control: [trajectory, pid]\n  rig: [driver, plant, estimator]\n";
  ASSERT_NE(g.find(split), std::string::npos);
  g.replace(g.find(split), split.size(), "processes:\n  a: [trajectory, estimator]\n  b: [pid, plant]\n  c: [driver]\n");
  const std::string hw_split = "    processes:\n      rig: [driver, estimator]\n";  // the hw variant's: rig gone
  ASSERT_NE(g.find(hw_split), std::string::npos);
  g.replace(g.find(hw_split), hw_split.size(), "");
  std::ofstream(d / "g.yaml") << g;
  const std::string graph = (d / "g.yaml").string(), domain = "232";
  {
    Child one({"run", graph, "--domain", domain, "--duration", "2", "--no-progress", "--record", (d / "one").string()});
    ASSERT_EQ(one.wait(), 0) << one.err();
  }
  std::vector<std::unique_ptr<Child>> procs;
  for (const char* p : {"a", "b", "c"})
    procs.push_back(std::make_unique<Child>(std::vector<std::string>{
        "run", graph, "--process", p, "--domain", domain, "--duration", "2", "--no-progress", "--record", (d / p).string()}));
  for (auto& p : procs) ASSERT_EQ(p->wait(), 0) << p->err();
  int compared = 0;
  for (const char* proc : {"a", "b", "c"})
    for (const auto& e : fs::directory_iterator(d / proc)) {
      if (e.path().extension() != ".csv") continue;
      EXPECT_EQ(slurp(e.path()), slurp(d / "one" / e.path().filename())) << proc << "/" << e.path().filename();
      ++compared;
    }
  EXPECT_EQ(compared, 6);
}

// A slow writer read by fast readers in the other process (with and without feedthrough), and a
// fast writer read by a slow reader: the split run must record what one process records.
TEST(Cli, MultiRateReadersAcrossProcessesMatchOneProcess) {
  fs::path d = temp_dir("multirate");
  const std::string graph = std::string(SERVOFLOW_SOURCE_DIR) + "/tests/runtime/graphs/multirate_split.yaml";
  const std::string domain = "83";
  {
    Child one({"run", graph, "--domain", domain, "--no-progress", "--record", (d / "one").string()});
    ASSERT_EQ(one.wait(), 0) << one.err();
  }
  Child a({"run", graph, "--process", "a", "--domain", domain, "--no-progress", "--record", (d / "a").string()});
  Child b({"run", graph, "--process", "b", "--domain", domain, "--no-progress", "--record", (d / "b").string()});
  const int a_rc = a.wait(), b_rc = b.wait();
  ASSERT_EQ(a_rc, 0) << "a:\n" << a.err() << "\nb:\n" << b.err();
  ASSERT_EQ(b_rc, 0) << "b:\n" << b.err();
  int compared = 0;
  for (const char* proc : {"a", "b"})
    for (const auto& e : fs::directory_iterator(d / proc)) {
      if (e.path().extension() != ".csv") continue;
      EXPECT_EQ(slurp(e.path()), slurp(d / "one" / e.path().filename())) << proc << "/" << e.path().filename();
      ++compared;
    }
  EXPECT_EQ(compared, 5);
}

// SIGINT on a realtime run: every CSV is complete (no torn last line) and the driver's last
// published command is zero.
TEST(Cli, SigintLeavesCompleteRecordingsAndZeroCommand) {
  fs::path d = temp_dir("sigint");
  Child c({"run", kMotorPid, "--mode", "realtime", "--duration", "60", "--domain", "82", "--record", d.string()});
  ASSERT_TRUE(c.wait_for("running 'motor_pid'")) << c.err();
  ASSERT_TRUE(c.wait_for("\n"));
  c.signal(SIGINT);
  EXPECT_EQ(c.wait(), 0) << c.err();
  EXPECT_NE(c.err().find("stopped by SIGINT"), std::string::npos) << c.err();
  for (const auto& e : fs::directory_iterator(d)) {
    if (e.path().extension() != ".csv") continue;
    std::string text = slurp(e.path());
    ASSERT_FALSE(text.empty());
    EXPECT_EQ(text.back(), '\n') << e.path();
    auto csv = read_csv(e.path());
    for (const auto& row : csv.rows) ASSERT_EQ(row.size(), csv.header.size()) << e.path();
  }
  auto volts = read_csv(d / "motor.voltage.csv");
  ASSERT_FALSE(volts.rows.empty());
  EXPECT_EQ(volts.rows.back()[2], 0.0);
  EXPECT_TRUE(fs::exists(d / "run.yaml"));
}

// DDS domain ids outside 0..232 are usage errors everywhere (Fast DDS has no ports for them),
// before any participant is made; in a graph file they are reported at their position.
TEST(Cli, DomainOutOfRangeIsAUsageError) {
  for (std::vector<std::string> args :
       {std::vector<std::string>{"run", kMotorPid, "--domain", "500"}, {"run", kMotorPid, "--domain", "-1"},
        {"run", kMotorPid, "--domain", "233"}, {"topics", "--domain", "500"}, {"echo", "/x", "--domain", "500"},
        {"hz", "/x", "--domain", "-1"}, {"record", "/x", "--out", "/tmp/x", "--domain", "300"},
        {"view", "--domain", "1000"}, {"jog", "--channel", "0", "--pwm", "1", "--domain", "500"}}) {
    Child c(args);
    EXPECT_EQ(c.wait(), 2) << args[0] << " " << args.back() << ": " << c.err();
    EXPECT_NE(c.err().find("0..232"), std::string::npos) << args[0] << ": " << c.err();
  }
  fs::path d = temp_dir("domain");
  std::ofstream(d / "g.yaml") << "clock: {mode: lockstep}\ndomain: 500\ndiscovery: {server: \"10.0.0.1:99999\"}\n"
                                 "security: {folder: x}\nnodes: {}\n";
  Child c({"check", (d / "g.yaml").string()});
  EXPECT_EQ(c.wait(), 1);
  EXPECT_NE(c.err().find("g.yaml:2:9: error: key 'domain': expected a DDS domain id 0..232, found '500'"),
            std::string::npos) << c.err();
  EXPECT_NE(c.err().find("g.yaml:3:21: error: key 'discovery.server'"), std::string::npos) << c.err();
  EXPECT_NE(c.err().find("not a number 1..65535"), std::string::npos) << c.err();
  EXPECT_NE(c.err().find("g.yaml:4:12: error: key 'security.folder': unknown key"), std::string::npos) << c.err();
  Child bad_server({"run", kMotorPid, "--discovery-server", "host.example:11811"});
  EXPECT_EQ(bad_server.wait(), 2);
  EXPECT_NE(bad_server.err().find("not an IPv4 address"), std::string::npos) << bad_server.err();
}

}  // namespace
