// motor_pid across hosts: its processes in different network namespaces (one machine, separate
// network stacks joined by a bridge), in lockstep and realtime, watched from a third host, with
// a cable pulled mid-run, and found through a discovery server with multicast off. Inside the
// namespaces any DDS domain is private to the test; the addresses exist only there.

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "../hil/process.hpp"
#include "netns.hpp"
#include "test_util.hpp"
#include "../support/stale_checks.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::NetNamespaces;
using servoflow::test::Process;
using servoflow::test::read_csv;
using servoflow::test::slurp;
using namespace servoflow::test::stale;

namespace {

const std::string kMotorPid = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("servoflow_net_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// `servoflow ARGS` on a host.
std::vector<std::string> on(const NetNamespaces& n, int host, std::vector<std::string> args) {
  std::vector<std::string> argv = n.exec(host);
  argv.push_back(SERVOFLOW_BINARY);
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

struct ChildOn : Child {
  ChildOn(const NetNamespaces& n, int host, std::vector<std::string> args, const std::string& out = "")
      : Child(Program{n.exec(host)[0]}, tail(on(n, host, std::move(args))), out) {}
  static std::vector<std::string> tail(std::vector<std::string> v) { return {v.begin() + 1, v.end()}; }
};

#define MAKE_HOSTS(var, tag, ...)                            \
  NetNamespaces var(tag, NetNamespaces::Options{__VA_ARGS__}); \
  if (!var.ok()) GTEST_SKIP() << var.error()

void expect_same_csvs(const fs::path& one, const std::vector<fs::path>& parts, int expected_files) {
  int compared = 0;
  for (const auto& dir : parts)
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".csv") continue;
      EXPECT_EQ(slurp(e.path()), slurp(one / e.path().filename())) << dir.filename() << "/" << e.path().filename();
      ++compared;
    }
  EXPECT_EQ(compared, expected_files);
}

// The reference: the whole graph in one process, on host 0 alone.
void run_reference(const NetNamespaces& n, const fs::path& dir, std::vector<std::string> extra = {}) {
  std::vector<std::string> args{"run", kMotorPid, "--domain", "7", "--no-progress", "--record", dir.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  ChildOn one(n, 0, args);
  ASSERT_EQ(one.wait(), 0) << one.err();
}

TEST(Hosts, LockstepAcrossTwoHostsMatchesOneProcess) {
  MAKE_HOSTS(hosts, "ls", 2, 1, true);
  fs::path d = temp_dir("lockstep");
  run_reference(hosts, d / "one");
  ChildOn rig(hosts, 1, {"run", kMotorPid, "--process", "rig", "--domain", "7", "--no-progress", "--record", (d / "rig").string()});
  ChildOn ctl(hosts, 0,
              {"run", kMotorPid, "--process", "control", "--domain", "7", "--no-progress", "--record", (d / "control").string()});
  ASSERT_EQ(ctl.wait(), 0) << "control:\n" << ctl.err() << "\nrig:\n" << rig.err();
  ASSERT_EQ(rig.wait(), 0) << rig.err();
  expect_same_csvs(d / "one", {d / "rig", d / "control"}, 6);
}

// "  10000 Hz  9804  199  32.1 us  87.9 us  161.4 us  197" of a realtime run's report: the
// instants of the group at `hz`, ticks run plus ticks skipped.
long ticks_of(const std::string& report, int hz) {
  std::istringstream lines(report);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream f(line);
    double rate = 0, jitter = 0;
    std::string unit, us;
    long ticks = -1, overruns = 0, skipped = 0;
    if (!(f >> rate >> unit >> ticks) || unit != "Hz" || static_cast<int>(rate) != hz) continue;
    f >> overruns;
    for (int i = 0; i < 3; ++i) f >> jitter >> us;
    return f >> skipped ? ticks + skipped : -1;
  }
  return -1;
}

TEST(Hosts, RealtimeAcrossTwoHostsReportsItsStatistics) {
  MAKE_HOSTS(hosts, "rt", 2, 2, true);
  // The controller starts (and so ends) first; by default the rig then stops when its commands
  // go stale (docs/safety.md). Held safe instead, it runs its whole second, which is counted here.
  ChildOn rig(hosts, 1, {"run", kMotorPid, "--process", "rig", "--domain", "7", "--mode", "realtime", "--duration", "1",
                         "--set", "driver.on_stale=hold_safe"});
  ChildOn ctl(hosts, 0, {"run", kMotorPid, "--process", "control", "--domain", "7", "--mode", "realtime", "--duration", "1"});
  ASSERT_EQ(ctl.wait(), 0) << ctl.err();
  ASSERT_EQ(rig.wait(), 0) << rig.err();
  // Every instant is either run or skipped (a loop that falls behind skips, never bursts).
  EXPECT_EQ(ticks_of(rig.err(), 10000), 10001) << rig.err();
  EXPECT_EQ(ticks_of(rig.err(), 1000), 1001) << rig.err();
  EXPECT_EQ(ticks_of(ctl.err(), 1000), 1001) << ctl.err();
  EXPECT_NE(rig.err().find("jitter p99"), std::string::npos) << rig.err();
}

// A realtime run of both processes, recording, on hosts 0 (control) and 1 (rig).
struct SplitRealtime {
  SplitRealtime(const NetNamespaces& n, const fs::path& d, std::vector<std::string> extra = {},
                std::vector<std::string> rig_extra = {})
      : rig(n, 1, args("rig", d, concat(extra, rig_extra))), ctl(n, 0, args("control", d, extra)) {
    ready = rig.wait_for("running 'motor_pid'") && ctl.wait_for("running 'motor_pid'");
  }
  static std::vector<std::string> args(const std::string& proc, const fs::path& d, const std::vector<std::string>& extra) {
    std::vector<std::string> a{"run", kMotorPid, "--process", proc, "--domain", "7", "--mode", "realtime",
                               "--duration", "60", "--record", (d / proc).string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  }
  void stop() {
    ctl.signal(SIGINT);
    rig.signal(SIGINT);
  }
  ChildOn rig, ctl;
  bool ready = false;
};

// seq -> the CSV line's value columns.
std::map<long, std::string> rows_by_seq(const fs::path& csv) {
  std::map<long, std::string> out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    auto c1 = line.find(','), c2 = line.find(',', c1 + 1);
    out[std::stol(line.substr(c1 + 1, c2 - c1 - 1))] = line;
  }
  return out;
}

TEST(Hosts, TopicsEchoAndRecordFromAThirdHost) {
  MAKE_HOSTS(hosts, "mon", 3, 3, true);
  fs::path d = temp_dir("monitor");
  // The monitors are under test, not the loop: a 21 ms stall of the loaded machine would put the
  // rig's driver in its safe state (20 ms bound) and end the run early.
  SplitRealtime g(hosts, d, {}, {"--set", "driver.max_age=5s"});
  ASSERT_TRUE(g.ready) << g.rig.err() << g.ctl.err();
  {
    ChildOn topics(hosts, 2, {"topics", "--domain", "7", "--measure", "1"}, (d / "topics.txt").string());
    ASSERT_EQ(topics.wait(), 0) << topics.err();
  }
  std::string listing = slurp(d / "topics.txt");
  for (const char* t : {"/motor/reference", "/motor/command", "/motor/voltage", "/motor/plant_state", "/motor/sensors",
                        "/motor/estimate"})
    EXPECT_NE(listing.find(t), std::string::npos) << t << " missing in:\n" << listing;
  EXPECT_NE(listing.find("servoflow/motor_pid/rig"), std::string::npos) << listing;
  EXPECT_NE(listing.find("servoflow/motor_pid/control"), std::string::npos) << listing;
  {
    ChildOn echo(hosts, 2, {"echo", "/motor/estimate", "--domain", "7", "-n", "20", "--json"}, (d / "echo.txt").string());
    ASSERT_EQ(echo.wait(), 0) << echo.err();
  }
  std::istringstream echoed(slurp(d / "echo.txt"));
  int lines = 0;
  for (std::string l; std::getline(echoed, l);) lines += l.find("\"topic\":\"/motor/estimate\"") != std::string::npos;
  EXPECT_EQ(lines, 20);
  {
    ChildOn rec(hosts, 2, {"record", "/motor/estimate", "/motor/command", "--domain", "7", "--duration", "1", "--out",
                           (d / "observed").string()});
    ASSERT_EQ(rec.wait(), 0) << rec.err();
  }
  g.stop();
  ASSERT_EQ(g.ctl.wait(), 0) << g.ctl.err();
  ASSERT_EQ(g.rig.wait(), 0) << g.rig.err();
  // What the third host recorded is what each process recorded itself, sample for sample.
  for (auto [topic_file, proc] : {std::pair{"motor.estimate.csv", "rig"}, std::pair{"motor.command.csv", "control"}}) {
    auto seen = rows_by_seq(d / "observed" / topic_file), own = rows_by_seq(d / proc / topic_file);
    ASSERT_GT(seen.size(), 500u) << topic_file;
    EXPECT_EQ(seen.rbegin()->first - seen.begin()->first + 1, static_cast<long>(seen.size())) << "consecutive seqs";
    for (const auto& [seq, line] : seen) ASSERT_EQ(line, own[seq]) << topic_file << " seq " << seq;
  }
}

// Pulling the rig's cable mid-run: the rig hears no command from the controller on the other
// host, and its driver's command input goes stale like that of a killed controller
// (docs/safety.md). `outage` paces the test by the controller's own commands, echoed on its host
// (1 line per ms of its run): 500 before the cable is pulled, 1500 while it is out, 3000 after.
struct CableOutage {
  CableOutage(NetNamespaces& n, const fs::path& d, std::vector<std::string> rig_extra = {})
      : hosts(n), g(n, d, {"--set", "trajectory.duration=20"}, std::move(rig_extra)),
        echo(on(n, 0, {"echo", "/motor/command", "--domain", "7", "--field", "value.0"})) {}
  bool lines_after(std::size_t n) {
    return echo.wait_until(
        [&] {
          seen = static_cast<std::size_t>(std::count(echo.out().begin(), echo.out().end(), '\n'));
          return seen >= n;
        },
        30000);
  }
  bool outage() {
    return lines_after(500) && hosts.cable_out(1) && lines_after(seen + 1500) && hosts.cable_in(1) &&
           lines_after(seen + 3000);
  }
  NetNamespaces& hosts;
  SplitRealtime g;
  Process echo;
  std::size_t seen = 0;
};

// By default the rig's driver goes to zero within its bound and the rig stops with exit 1,
// naming the silent writer; the controller (no driver) runs on until it is stopped.
TEST(Hosts, CablePulledPutsTheRigsDriverInItsSafeStateWithinTheBound) {
  MAKE_HOSTS(hosts, "cab", 2, 4, true);
  fs::path d = temp_dir("cable");
  CableOutage c(hosts, d);
  ASSERT_TRUE(c.g.ready) << c.g.rig.err() << c.g.ctl.err();
  ASSERT_TRUE(c.outage()) << c.echo.err();
  c.g.stop();
  ASSERT_EQ(c.g.ctl.wait(), 0) << c.g.ctl.err();
  ASSERT_EQ(c.g.rig.wait(), 1) << c.g.rig.err();
  SKIP_IF_STALLED(c.g.rig);
  const std::string& err = c.g.rig.err();
  EXPECT_NE(err.find("input 'command' (/motor/command) of 'driver' went stale"), std::string::npos) << err;
  EXPECT_NE(err.find("Its writer: node 'pid' of process 'control'"), std::string::npos) << err;
  const Stale s = parse_stale(err);
  ASSERT_TRUE(s.found) << err;
  EXPECT_DOUBLE_EQ(s.max_age, 0.020);
  std::string starved;
  if (!check_zero_within_bound(column(read_csv(d / "rig" / "motor.voltage.csv"), "value.0"), s, starved))
    GTEST_SKIP() << starved;
}

// With `on_stale: hold_safe` the rig's driver stays at zero through the outage and follows the
// controller again once the cable is back (reliable DDS repairs what the writer still has; the
// participants stay matched while the outage is shorter than the 20 s lease); both exit 0.
TEST(Hosts, CablePulledWithHoldSafeIsZeroThroughTheOutageAndResumes) {
  MAKE_HOSTS(hosts, "cah", 2, 6, true);
  fs::path d = temp_dir("cable_hold");
  CableOutage c(hosts, d, {"--set", "driver.on_stale=hold_safe"});
  ASSERT_TRUE(c.g.ready) << c.g.rig.err() << c.g.ctl.err();
  ASSERT_TRUE(c.outage()) << c.echo.err();
  c.g.stop();
  ASSERT_EQ(c.g.ctl.wait(), 0) << c.g.ctl.err();
  ASSERT_EQ(c.g.rig.wait(), 0) << c.g.rig.err();
  SKIP_IF_STALLED(c.g.rig);
  const std::string& err = c.g.rig.err();
  EXPECT_NE(err.find("held in its safe state (on_stale: hold_safe)"), std::string::npos) << err;
  EXPECT_NE(err.find("inputs fresh again at t = "), std::string::npos) << err;
  const Stale s = parse_stale(err);
  ASSERT_TRUE(s.found) << err;
  const auto volts = column(read_csv(d / "rig" / "motor.voltage.csv"), "value.0");
  std::string starved;
  const bool judged = check_zero_within_bound(volts, s, starved, s.at + 1.0);
  // Zero for (nearly) the whole 1.5 s outage, then the controller's commands again, moving.
  std::set<double> commanded;
  for (const auto& r : read_csv(d / "control" / "motor.command.csv").rows) commanded.insert(r[2]);
  double zero_until = s.at;
  for (const auto& [t, v] : volts) {
    if (t <= s.at) continue;
    if (v != 0.0) break;
    zero_until = t;
  }
  EXPECT_GE(zero_until - s.at, 1.0) << "held at zero through the outage";
  std::size_t after = 0, matching = 0;
  std::set<double> distinct_after;
  for (const auto& [t, v] : volts)
    if (t > zero_until) ++after, matching += commanded.count(v), distinct_after.insert(v);
  ASSERT_GT(after, 1000u);
  EXPECT_EQ(matching, after) << "every value applied after the cable is back was commanded";
  EXPECT_GT(distinct_after.size(), 500u) << "and the rig follows the moving command again";
  if (!judged) GTEST_SKIP() << starved;
}

// With multicast off nothing is found without the server; through `servoflow discovery` on a
// third host the split graph runs in lockstep and records as one process, and the monitors
// (asking the server as super clients) see its topics.
TEST(Hosts, DiscoveryServerWithMulticastOff) {
  MAKE_HOSTS(hosts, "ds", 3, 5, false);
  fs::path d = temp_dir("discovery");
  const std::string server = hosts.address(2) + ":11811";
  Process ds(on(hosts, 2, {"discovery", "--listen", server}));
  ASSERT_TRUE(ds.wait_until([&] { return ds.err().find("listening") != std::string::npos; }, 10000)) << ds.err();
  run_reference(hosts, d / "one", {"--duration", "3"});
  // The rig takes the server from its graph file, the controller from the command line.
  fs::copy_file(SERVOFLOW_SOURCE_DIR "/graphs/examples/motor.yaml", d / "motor.yaml");
  std::ofstream(d / "motor_pid.yaml") << slurp(kMotorPid) << "\ndiscovery: {server: \"" << server << "\"}\n";
  ChildOn rig(hosts, 1, {"run", (d / "motor_pid.yaml").string(), "--process", "rig", "--domain", "7", "--duration", "3",
                         "--no-progress", "--record", (d / "rig").string()});
  ChildOn ctl(hosts, 0, {"run", kMotorPid, "--process", "control", "--domain", "7", "--duration", "3", "--no-progress",
                         "--discovery-server", server, "--record", (d / "control").string()});
  ASSERT_EQ(ctl.wait(), 0) << "control:\n" << ctl.err() << "\nrig:\n" << rig.err();
  ASSERT_EQ(rig.wait(), 0) << rig.err();
  expect_same_csvs(d / "one", {d / "rig", d / "control"}, 6);

  SplitRealtime g(hosts, d / "rt", {"--discovery-server", server});
  ASSERT_TRUE(g.ready) << g.rig.err() << g.ctl.err();
  {
    ChildOn with(hosts, 2, {"topics", "--domain", "7", "--discovery-server", server}, (d / "with.txt").string());
    ChildOn without(hosts, 2, {"topics", "--domain", "7"}, (d / "without.txt").string());
    ASSERT_EQ(with.wait(), 0) << with.err();
    ASSERT_EQ(without.wait(), 0) << without.err();
  }
  g.stop();
  EXPECT_EQ(g.ctl.wait(), 0) << g.ctl.err();
  EXPECT_EQ(g.rig.wait(), 0) << g.rig.err();
  std::string with = slurp(d / "with.txt"), without = slurp(d / "without.txt");
  EXPECT_NE(with.find("/motor/estimate"), std::string::npos) << with;
  EXPECT_NE(with.find("/motor/command"), std::string::npos) << with;
  EXPECT_NE(without.find("no servoflow topics"), std::string::npos) << without;
}

}  // namespace
