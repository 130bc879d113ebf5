// Safety under faults (docs/safety.md), end to end with real processes, DDS, pseudo-terminals and
// `servoflow board-emu`: a controller killed or stopped, a runner stopped, a stalled motor, a
// loop limit-cycling at full duty, a board that does not match the graph, a recorded run killed.
//
// Faults need real time to pass (a SIGSTOP lasts 200 ms), but nothing here asserts how fast the
// machine was: the bounds are on what the driver did, read from its own recording and log (run
// time of its process) or from the emulator's counters (the board's clock). When the process
// under test was itself starved around the fault (its recording shows skipped ticks there), the
// bound cannot be judged and the test is skipped with a message, never passed on looser bounds.

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

#include "../hil/process.hpp"
#include "../runtime/test_util.hpp"
#include "../support/stale_checks.hpp"

namespace {

namespace fs = std::filesystem;
using servoflow::test::Csv;
using servoflow::test::mono_ms;
using servoflow::test::Process;
using servoflow::test::read_csv;
using servoflow::test::slurp;
using namespace servoflow::test::stale;

const std::string kBin = SERVOFLOW_BINARY;
const std::string kMotorPid = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/examples/motor_pid.yaml";
constexpr double kMaxAge = 0.020;   // the drivers' default bound at 1 kHz (5 periods, at least 20 ms)

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string host_name() {
  char h[256] = {};
  gethostname(h, sizeof h - 1);
  return h;
}

double mono_s() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + ts.tv_nsec * 1e-9;
}

// The run's t = 0 on CLOCK_MONOTONIC, from its "running ..." line (waits for it); < 0 if absent.
double run_start(Process& p, int timeout_ms = 20000) {
  if (!p.wait_for_stderr("t = 0 at monotonic ", timeout_ms)) return -1;
  p.wait_until([&] { return p.err().find(" s\n", p.err().find("t = 0 at monotonic ")) != std::string::npos; }, 2000);
  std::smatch m;
  const std::string e = p.err();
  if (!std::regex_search(e, m, std::regex(R"(t = 0 at monotonic ([0-9.]+) s)"))) return -1;
  return std::stod(m[1]);
}

// Waits (reading the child's pipes) until CLOCK_MONOTONIC reaches `until`.
void wait_until_mono(Process& p, double until) {
  p.wait_until([&] { return mono_s() >= until; }, static_cast<int>(std::max(0.0, until - mono_s()) * 1000) + 50);
}

// Waits (reading the child's pipes, 20 ms at a time) until `done()` or `timeout_ms` passed.
template <class Pred> bool wait_for(Process& p, Pred done, int timeout_ms) {
  const std::int64_t deadline = mono_ms() + timeout_ms;
  while (!done()) {
    if (mono_ms() >= deadline) return false;
    p.wait_until([&] { return done() || mono_ms() >= deadline; }, 20);
  }
  return true;
}

// A recorded column has a non-zero value already (the recorder writes every 50 ms): the driver
// has heard its controller, whatever discovery took.
bool has_nonzero(const fs::path& csv, const std::string& col) {
  if (!fs::exists(csv)) return false;
  const Csv c = read_csv(csv);
  const int k = c.column(col);
  if (k < 0) return false;
  for (const auto& r : c.rows)
    if (r.size() > static_cast<std::size_t>(k) && r[static_cast<std::size_t>(k)] != 0.0) return true;
  return false;
}

// SIGSTOP for at least `seconds`, then SIGCONT.
void stop_for(Process& p, double seconds) {
  p.signal(SIGSTOP);
  const double until = mono_s() + seconds;
  while (mono_s() < until) {
    timespec ts{0, 5'000'000};
    nanosleep(&ts, nullptr);  // the child is stopped: nothing to read, only time to pass
  }
  p.signal(SIGCONT);
}

void clean_dds_shm() {
  if (std::system("command -v fastdds > /dev/null 2>&1") != 0) return;
  Process clean({"/bin/sh", "-c", "fastdds shm clean > /dev/null 2>&1"});
  clean.wait_exit(20000);
}

std::vector<std::string> rt_run(int domain, double duration, std::vector<std::string> extra) {
  std::vector<std::string> a = {kBin, "run", kMotorPid, "--mode", "realtime", "--duration", std::to_string(duration),
                                "--domain", std::to_string(domain), "--no-progress",
                                // A slow 20 s ramp: the command is never zero while the test runs.
                                "--set", "trajectory.amplitude=10", "--set", "trajectory.duration=20", "--set",
                                "trajectory.start_time=0"};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// ---------------------------------------------------------------------------------------------
// Two processes, realtime, simulated plant: `control` (trajectory, pid), `rig` (driver, plant,
// estimator). The rig's driver reads /motor/command from the other process.

struct TwoProcess {
  TwoProcess(int domain, double duration, const fs::path& rig_dir, std::vector<std::string> rig_extra = {},
             const fs::path& control_dir = {})
      : rig([&] {
          auto a = rt_run(domain, duration, {"--process", "rig", "--record", rig_dir.string()});
          a.insert(a.end(), rig_extra.begin(), rig_extra.end());
          return a;
        }()),
        control([&] {
          auto a = rt_run(domain, duration, {"--process", "control"});
          if (!control_dir.empty()) a.insert(a.end(), {"--record", control_dir.string()});
          return a;
        }()) {
    rig_start = run_start(rig);
    control_start = run_start(control);
    this->rig_dir = rig_dir;
  }
  // Both have run `t` seconds and the rig's driver has heard the controller.
  bool running(double t) {
    if (rig_start < 0 || control_start < 0) return false;
    wait_until_mono(control, std::max(rig_start, control_start) + t);
    return wait_for(rig, [&] { return has_nonzero(rig_dir / "motor.voltage.csv", "value.0"); }, 20000);
  }
  fs::path rig_dir;
  Process rig, control;
  double rig_start = -1, control_start = -1;
};

TEST(Safety, KilledControllerPutsTheRemoteDriverInItsSafeStateWithinTheBound) {
  const fs::path dir = out_dir("kill_control");
  TwoProcess p(205, 8.0, dir);
  ASSERT_TRUE(p.running(1.5)) << p.rig.err() << p.control.err();
  p.control.signal(SIGKILL);
  EXPECT_EQ(p.control.wait_exit(10000), 128 + SIGKILL);
  EXPECT_EQ(p.rig.wait_exit(20000), 1) << p.rig.err();
  clean_dds_shm();
  SKIP_IF_STALLED(p.rig);
  const std::string& err = p.rig.err();
  EXPECT_NE(err.find("driver 'driver' is in its safe state: input 'command' (/motor/command) of 'driver' went stale"),
            std::string::npos) << err;
  EXPECT_NE(err.find("Its writer: node 'pid' of process 'control' (servoflow/motor_pid/control @ " + host_name() + ")"),
            std::string::npos) << err;
  EXPECT_NE(err.find("went silent"), std::string::npos) << err;
  const Stale s = parse_stale(err);
  ASSERT_TRUE(s.found) << err;
  EXPECT_DOUBLE_EQ(s.max_age, kMaxAge);
  std::string starved;
  if (!check_zero_within_bound(column(read_csv(dir / "motor.voltage.csv"), "value.0"), s, starved)) GTEST_SKIP() << starved;
}

TEST(Safety, StoppedControllerFor200msStopsTheRemoteDriverAndTheControllerSkipsItsMissedTicks) {
  const fs::path dir = out_dir("stop_control"), cdir = out_dir("stop_control_c");
  TwoProcess p(206, 4.0, dir, {}, cdir);
  ASSERT_TRUE(p.running(1.5)) << p.rig.err() << p.control.err();
  stop_for(p.control, 0.2);
  EXPECT_EQ(p.rig.wait_exit(20000), 1) << p.rig.err();
  SKIP_IF_STALLED(p.rig);
  EXPECT_EQ(p.control.wait_exit(20000), 0) << p.control.err();
  EXPECT_NE(p.rig.err().find("node 'pid' of process 'control'"), std::string::npos) << p.rig.err();
  const Stale s = parse_stale(p.rig.err());
  ASSERT_TRUE(s.found) << p.rig.err();
  std::string starved;
  const bool judged = check_zero_within_bound(column(read_csv(dir / "motor.voltage.csv"), "value.0"), s, starved);
  // The controller never ran its missed ticks back to back: one gap of at least the stop in its
  // recording, no rows inside it, and the skipped ticks reported.
  const auto cmd = column(read_csv(cdir / "motor.command.csv"), "value.0");
  double gap = 0;
  for (std::size_t i = 1; i < cmd.size(); ++i) gap = std::max(gap, cmd[i].first - cmd[i - 1].first);
  EXPECT_GE(gap, 0.2 - 2 * kPeriod) << "the missed ticks were run (a burst), not skipped";
  std::smatch m;
  const std::string cerr = p.control.err();
  ASSERT_TRUE(std::regex_search(cerr, m, std::regex(R"((\d+) ticks skipped \(the loop fell behind; longest stall ([0-9.]+) ms\))"))) << cerr;
  EXPECT_GE(std::stoi(m[1]), 190);
  EXPECT_GE(std::stod(m[2]), 200.0);
  if (!judged) GTEST_SKIP() << starved;
}

TEST(Safety, HoldSafeRidesOutAControllerStoppedFor1s) {
  const fs::path dir = out_dir("hold_safe");
  TwoProcess p(207, 5.0, dir, {"--set", "driver.on_stale=hold_safe"});
  ASSERT_TRUE(p.running(1.5)) << p.rig.err() << p.control.err();
  const double stop_at = mono_s() - p.rig_start;
  stop_for(p.control, 1.0);
  const double resumed_at = mono_s() - p.rig_start;
  const int rc_control = p.control.wait_exit(20000), rc_rig = p.rig.wait_exit(20000);
  SKIP_IF_STALLED(p.rig);
  EXPECT_EQ(rc_control, 0) << p.control.err();
  EXPECT_EQ(rc_rig, 0) << p.rig.err();
  const std::string& err = p.rig.err();
  EXPECT_NE(err.find("held in its safe state (on_stale: hold_safe) until its inputs are fresh"), std::string::npos) << err;
  EXPECT_NE(err.find("inputs fresh again at t = "), std::string::npos) << err;
  const Stale s = parse_stale(err);
  ASSERT_TRUE(s.found) << err;
  const auto out = column(read_csv(dir / "motor.voltage.csv"), "value.0");
  std::string starved;
  const bool judged = check_zero_within_bound(out, s, starved, stop_at + 0.9);
  // Commands again after the controller came back.
  int after = 0;
  for (const auto& [t, v] : out)
    if (t > resumed_at + 0.2 && v != 0.0) ++after;
  EXPECT_GT(after, 100) << "the driver did not resume";
  if (!judged) GTEST_SKIP() << starved;
}

// The rig (the driver's process) dies: nothing is left to zero a simulated motor (on hardware the
// board's watchdog does, Hil.WatchdogZeroesTheOutputsWhenTheRunnerIsKilled); the controller,
// which has no driver, runs to its end, and the rig's recording holds whole rows.
TEST(Safety, KilledRigLeavesWholeRowsAndTheControllerRunsOn) {
  const fs::path dir = out_dir("kill_rig");
  TwoProcess p(205, 4.0, dir);
  ASSERT_TRUE(p.running(1.5)) << p.rig.err() << p.control.err();
  const double killed_at = mono_s() - p.rig_start;
  p.rig.signal(SIGKILL);
  EXPECT_EQ(p.rig.wait_exit(10000), 128 + SIGKILL);
  EXPECT_EQ(p.control.wait_exit(20000), 0) << p.control.err();
  clean_dds_shm();
  for (const char* f : {"motor.voltage.csv", "motor.plant_state.csv", "motor.sensors.csv", "motor.estimate.csv"}) {
    const std::string text = slurp(dir / f);
    ASSERT_FALSE(text.empty()) << f;
    EXPECT_EQ(text.back(), '\n') << f << ": torn last line";
    const Csv c = read_csv(dir / f);
    ASSERT_FALSE(c.rows.empty()) << f;
    for (std::size_t i = 0; i < c.rows.size(); ++i) ASSERT_EQ(c.rows[i][1], static_cast<double>(i + 1)) << f;
    EXPECT_LE(c.rows.back()[0], killed_at) << f;
    std::printf("%s: rig killed at t = %.3f s, the file holds up to %.4f s\n", f, killed_at, c.rows.back()[0]);
  }
}

class StoppedRig : public ::testing::TestWithParam<int> {};

TEST_P(StoppedRig, TheLoopGapPutsTheDriverInItsSafeStateAtOnceWithoutABurst) {
  const double stop = GetParam() * 1e-3;
  const fs::path dir = out_dir("stop_rig_" + std::to_string(GetParam()));
  TwoProcess p(GetParam() == 200 ? 208 : 209, 5.0, dir);
  ASSERT_TRUE(p.running(1.5)) << p.rig.err() << p.control.err();
  const double before = mono_s() - p.rig_start;
  stop_for(p.rig, stop);
  EXPECT_EQ(p.rig.wait_exit(20000), 1) << p.rig.err();
  EXPECT_EQ(p.control.wait_exit(20000), 0) << p.control.err();
  const std::string& err = p.rig.err();
  std::smatch m;
  ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(driver 'driver' is in its safe state: the loop stalled for ([0-9.]+) ms before t = ([0-9.]+) s \((\d+) ticks)")))
      << err;
  const double resumed = std::stod(m[2]);
  if (resumed < before) GTEST_SKIP() << "the machine stalled the rig before the test stopped it:\n" << err;
  EXPECT_GE(std::stod(m[1]) * 1e-3, stop - 2 * kPeriod);
  EXPECT_NE(err.find("longer than max_age 20.0 ms of input 'command' (/motor/command, written by node 'pid') of driver "
                     "'driver' on host " + host_name()),
            std::string::npos) << err;
  // The recording: rows up to the stop, then none during it (no burst), then only zeros.
  const auto out = column(read_csv(dir / "motor.voltage.csv"), "value.0");
  ASSERT_FALSE(out.empty());
  int inside = 0, nonzero_after = 0;
  double last_before = 0;
  for (const auto& [t, v] : out) {
    if (t < resumed - stop + 2 * kPeriod) last_before = v;
    else if (t < resumed) ++inside;
    else if (v != 0.0) ++nonzero_after;
  }
  EXPECT_GT(before, 1.0);
  EXPECT_NE(last_before, 0.0);
  EXPECT_EQ(inside, 0) << "ticks of the stop were run after it";
  EXPECT_EQ(nonzero_after, 0);
  EXPECT_EQ(out.back().second, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Ms, StoppedRig, ::testing::Values(200, 1000));

// ---------------------------------------------------------------------------------------------
// The hardware path: motor_pid --variant hw against the emulator (one motor, 4096 counts/rev).

struct Emulator {
  explicit Emulator(std::vector<std::string> args) : proc([&] {
    args.insert(args.begin(), {kBin, "board-emu"});
    return args;
  }()) {
    if (!proc.wait_for_stdout_line(path, 10000)) path.clear();
  }
  std::map<std::string, std::string> stats(const std::string& what = "exit") const {
    std::map<std::string, std::string> m;
    const std::string tag = "board-emu: " + what + ": ";
    const auto at = proc.err().rfind(tag);
    if (at == std::string::npos) return m;
    std::istringstream line(proc.err().substr(at + tag.size(), proc.err().find('\n', at) - at - tag.size()));
    for (std::string kv; line >> kv;)
      if (const auto eq = kv.find('='); eq != std::string::npos) m[kv.substr(0, eq)] = kv.substr(eq + 1);
    return m;
  }
  double stat(const std::string& key) const {
    auto s = stats();
    return s.count(key) ? std::stod(s[key]) : -1e300;
  }
  int finish() {
    proc.signal(SIGTERM);
    return proc.wait_exit(10000);
  }
  Process proc;
  std::string path;
};

std::vector<std::string> hw_run(const std::string& device, int domain, double duration, std::vector<std::string> extra) {
  std::vector<std::string> a = {kBin, "run", kMotorPid, "--variant", "hw", "--duration", std::to_string(duration),
                                "--domain", std::to_string(domain), "--no-progress", "--set", "board.device=" + device};
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

double max_abs(const std::vector<std::pair<double, double>>& rows, double to = 1e9) {
  double m = 0;
  for (const auto& [t, v] : rows)
    if (t <= to) m = std::max(m, std::abs(v));
  return m;
}

class StoppedHwRunner : public ::testing::TestWithParam<int> {};

// SIGSTOP of the single-process hw run during the rise: the board's watchdog zeroes the motor
// while the host is stopped (and says which channel was driven); when the host runs again it
// sends zero at once (the loop-gap rule), never the burst of missed ticks on the backlog of stale
// FEEDBACK, warns about the trip, and stops with exit 1. The board never saw a duty larger than
// the host had recorded before the stop.
TEST_P(StoppedHwRunner, ZeroAtOnceAfterTheStopAndTheWatchdogTripIsReported) {
  const double stop = GetParam() * 1e-3;
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  const fs::path dir = out_dir("hw_stop_" + std::to_string(GetParam()));
  Process run(hw_run(emu.path, GetParam() == 200 ? 210 : 211, 5.0, {"--record", dir.string()}));
  const double start = run_start(run);
  ASSERT_GT(start, 0) << run.err() << emu.proc.err();
  wait_until_mono(run, start + 0.9);  // mid-rise: the PID drives hard
  const double before = mono_s() - start;
  stop_for(run, stop);
  EXPECT_EQ(run.wait_exit(20000), 1) << run.err();
  ASSERT_EQ(emu.finish(), 0);
  const std::string& err = run.err();
  std::smatch m;
  if (std::regex_search(err, m, std::regex(R"(the loop stalled for [0-9.]+ ms before t = ([0-9.]+) s)")) &&
      std::stod(m[1]) < before)
    GTEST_SKIP() << "the machine stalled the runner before the test stopped it:\n" << err;
  EXPECT_NE(err.find("driver 'driver' is in its safe state: the loop stalled for"), std::string::npos) << err;
  EXPECT_NE(err.find("the board's watchdog tripped (no COMMAND within 50 ms): it zeroed every output"), std::string::npos)
      << err;
  EXPECT_NE(emu.proc.err().find("watchdog tripped: no valid COMMAND for"), std::string::npos) << emu.proc.err();
  EXPECT_TRUE(std::regex_search(emu.proc.err(), std::regex(R"(outputs zero \(ch0 was -?\d+\))"))) << emu.proc.err();
  const auto duty = column(read_csv(dir / "motor.duty.csv"), "value.0");
  ASSERT_FALSE(duty.empty());
  EXPECT_EQ(duty.back().second, 0.0);
  // The board: its largest duty is one the host recorded; the watchdog zeroed it while the host
  // was stopped, after holding it about the timeout (on the board's clock).
  EXPECT_LE(emu.stat("max_duty"), std::round(max_abs(duty) * 10000) + 0.5);
  std::printf("stop %.1f s: board max duty %.0f, host recorded max %.4f; the watchdog zeroed it after holding %.3f ms\n",
              stop, emu.stat("max_duty"), max_abs(duty), emu.stat("last_hold_ms"));
  // What zeroed the board last: the watchdog, unless the write of the tick the stop interrupted
  // reached the board after the resume (seen once in five loaded full-suite runs: held 0.14 ms,
  // then the loop-gap rule's zero). That stale duty is one the host recorded (checked above) and
  // lasts less than a control tick; docs/safety.md states this race.
  const std::string zeroed_by = emu.stats()["last_zero_by"];
  if (zeroed_by == "command") EXPECT_LT(emu.stat("last_hold_ms"), 1.0) << "a stale command was held for a tick or more";
  else EXPECT_EQ(zeroed_by, "watchdog");
  EXPECT_LE(emu.stat("last_hold_ms"), 100.0);
}

INSTANTIATE_TEST_SUITE_P(Ms, StoppedHwRunner, ::testing::Values(200, 1000));

// A 1 s stop overflows the pty (the emulator drops what it cannot write): the newest frame the
// host can read then is hundreds of ms old by the board's clock (measured 873-879 ms), although
// it was read just now. With the loop-gap rule out of the way (max_age 5 s), feedback_timeout
// must see that age.
TEST(Safety, FeedbackDrainedFromTheLineIsJudgedByTheBoardsClock) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run(hw_run(emu.path, 212, 5.0, {"--set", "driver.max_age=5s"}));
  const double start = run_start(run);
  ASSERT_GT(start, 0) << run.err() << emu.proc.err();
  wait_until_mono(run, start + 0.9);
  stop_for(run, 1.0);
  EXPECT_EQ(run.wait_exit(20000), 1) << run.err();
  ASSERT_EQ(emu.finish(), 0);
  std::smatch m;
  const std::string err = run.err();
  ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(no FEEDBACK for ([0-9]+) ms \(the one this command would use, by the board's clock; feedback_timeout 100 ms\))")))
      << err;
  std::printf("after a 1 s stop the newest readable FEEDBACK was %s ms old by the board's clock (pty_full %.0f)\n",
              m[1].str().c_str(), emu.stat("pty_full"));
  EXPECT_GT(std::stod(m[1]), 100);
  EXPECT_GT(emu.stat("pty_full"), 0) << "the line did not overflow: the premise of this test";
}

// Two processes on the hardware: `rig` (driver, estimator on the board), `control` (trajectory,
// pid). The controller dies; the rig's driver sends zero within the bound. On the board's clock:
// the last non-zero duty was held for at most the bound + 2 periods before a COMMAND zeroed it.
TEST(Safety, KilledControllerOnTheHardwareZeroesTheBoardWithinTheBound) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  const fs::path dir = out_dir("hw_kill_control");
  Process rig(hw_run(emu.path, 213, 8.0, {"--process", "rig", "--record", dir.string()}));
  Process control(hw_run(emu.path, 213, 8.0, {"--process", "control"}));
  const double rs = run_start(rig), cs = run_start(control);
  ASSERT_GT(rs, 0) << rig.err() << emu.proc.err();
  ASSERT_GT(cs, 0) << control.err();
  wait_until_mono(control, std::max(rs, cs) + 0.9);  // mid-rise for the controller
  ASSERT_TRUE(wait_for(rig, [&] { return has_nonzero(dir / "motor.duty.csv", "value.0"); }, 20000))
      << "the rig never heard the controller:\n" << rig.err();
  control.signal(SIGKILL);
  EXPECT_EQ(control.wait_exit(10000), 128 + SIGKILL);
  EXPECT_EQ(rig.wait_exit(20000), 1) << rig.err();
  clean_dds_shm();
  ASSERT_EQ(emu.finish(), 0);
  SKIP_IF_STALLED(rig);
  const Stale s = parse_stale(rig.err());
  ASSERT_TRUE(s.found) << rig.err();
  std::string starved;
  const bool judged = check_zero_within_bound(column(read_csv(dir / "motor.duty.csv"), "value.0"), s, starved);
  if (!judged) GTEST_SKIP() << starved;
  std::printf("board: last non-zero duty held %.3f ms before a COMMAND zeroed it (last_zero_by=%s)\n",
              emu.stat("last_hold_ms"), emu.stats()["last_zero_by"].c_str());
  EXPECT_EQ(emu.stats()["last_zero_by"], "command");
  // 2 ms of line and board scheduling on top (the emulator's clock, not the host's).
  EXPECT_LE(emu.stat("last_hold_ms"), (kMaxAge + 2 * kPeriod) * 1e3 + 2.0);
}

// A motor that does not turn: the stall guard stops the run, naming the channel, for how long and
// how far it moved.
TEST(Safety, AStalledMotorIsAFault) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--jam", "0"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run(hw_run(emu.path, 214, 4.0, {}));
  EXPECT_EQ(run.wait_exit(30000), 1) << run.err();
  ASSERT_EQ(emu.finish(), 0);
  SKIP_IF_STALLED(run);
  std::smatch m;
  const std::string err = run.err();
  ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(guard stall of driver 'driver': channel 0 commanded \|[0-9.e-]+ \.\. [0-9.e-]+\| \(>= 0.2\) for ([0-9.]+) s, but /motor/estimate moved 0 \(less than min_motion 0.02\))")))
      << err;
  EXPECT_GE(std::stod(m[1]), 0.3);
  EXPECT_EQ(emu.stat("encoder.0"), 0);
}

// 5 ms of latency each way: the hardware PID limit-cycles at full duty; the saturation guard stops it.
TEST(Safety, ALimitCycleAtFullDutyIsAFault) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--latency-ms", "5"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run(hw_run(emu.path, 215, 6.0, {"--set", "driver.feedback_timeout=1s"}));
  EXPECT_EQ(run.wait_exit(30000), 1) << run.err();
  ASSERT_EQ(emu.finish(), 0);
  SKIP_IF_STALLED(run);
  std::smatch m;
  const std::string err = run.err();
  ASSERT_TRUE(std::regex_search(err, m, std::regex(R"(guard saturation of driver 'driver': channel 0 at \|applied\| >= 0.98 for ([0-9.]+) s of the last 1 s \([0-9.]+ %, limit 50 %\))")))
      << err;
  EXPECT_GE(std::stod(m[1]), 0.5);
}

// The board's handshake against the graph: refused before any COMMAND reaches the board.
TEST(Safety, AnEncoderResolutionMismatchIsRefusedBeforeAnyCommand) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "2400"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run(hw_run(emu.path, 216, 2.0, {}));
  EXPECT_EQ(run.wait_exit(30000), 1) << run.err();
  ASSERT_EQ(emu.finish(), 0);
  EXPECT_NE(run.err().find("board " + emu.path + " channel 0 counts 2400 per revolution, estimator 'estimator' assumes "
                           "counts_per_rev 4096 (every angle would be off by a factor 1.71); refused before any COMMAND "
                           "was sent"),
            std::string::npos) << run.err();
  EXPECT_EQ(emu.stat("h2b_commands"), 0);
  EXPECT_EQ(emu.stat("max_duty"), 0);
}

TEST(Safety, AChannelCountMismatchIsRefusedBeforeAnyCommand) {
  Emulator emu({"--motors", "6", "--model", "drum", "--counts-per-rev", "4096"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run(hw_run(emu.path, 216, 2.0, {}));
  EXPECT_EQ(run.wait_exit(30000), 1) << run.err();
  ASSERT_EQ(emu.finish(), 0);
  EXPECT_NE(run.err().find("board " + emu.path + " has 6 channels, driver 'driver' drives 1"), std::string::npos) << run.err();
  EXPECT_NE(run.err().find("refused before any COMMAND was sent"), std::string::npos) << run.err();
  EXPECT_EQ(emu.stat("h2b_commands"), 0);
}

TEST(Safety, AShortenedWatchdogIsAWarning) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--watchdog-ms", "20"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run(hw_run(emu.path, 216, 1.0, {"--set", "driver.feedback_timeout=2s"}));
  const int rc = run.wait_exit(30000);
  ASSERT_EQ(emu.finish(), 0);
  EXPECT_TRUE(std::regex_search(run.err(), std::regex(R"(\[warning\] \[(driver|estimator)\] board )" + emu.path +
                                                      R"( shortened the watchdog from 50 ms to 20 ms)")))
      << run.err();
  // A 20 ms watchdog on a 1 kHz loop holds unless this machine starves the runner for 20 ms.
  if (rc != 0) GTEST_SKIP() << "the run did not complete (a starved runner tripped the short watchdog?):\n" << run.err();
}

// ---------------------------------------------------------------------------------------------
// SIGKILL of a recorded realtime run 1.15 s in (the issue's case, where every CSV was empty).
// A `servoflow record` of the same topics from outside is the witness of how far the loop got;
// every CSV must hold whole rows, in order, up to at most 100 ms before the witness's last sample.
TEST(Safety, ARecordingSurvivesSigkillUpToTheLastFlushInterval) {
  const fs::path dir = out_dir("kill_recorded"), wdir = out_dir("kill_recorded_witness");
  Process run({kBin, "run", kMotorPid, "--mode", "realtime", "--duration", "10", "--domain", "216", "--no-progress",
               "--record", dir.string()});
  const double start = run_start(run);
  ASSERT_GT(start, 0) << run.err();
  Process witness({kBin, "record", "--all", "--out", wdir.string(), "--domain", "216"});
  ASSERT_TRUE(witness.wait_for_stderr("recording ", 15000)) << witness.err();
  wait_until_mono(run, std::max(start + 1.15, mono_s() + 1.15));
  const double killed_at = mono_s() - start;
  run.signal(SIGKILL);
  EXPECT_EQ(run.wait_exit(10000), 128 + SIGKILL);
  witness.signal(SIGINT);
  witness.wait_exit(20000);
  clean_dds_shm();
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    ++files;
    const std::string text = slurp(e.path());
    ASSERT_FALSE(text.empty()) << e.path();
    EXPECT_EQ(text.back(), '\n') << e.path() << ": torn last line";
    const Csv csv = read_csv(e.path());
    ASSERT_FALSE(csv.rows.empty()) << e.path();
    for (std::size_t i = 0; i < csv.rows.size(); ++i) {
      ASSERT_EQ(csv.rows[i].size(), csv.header.size()) << e.path() << " row " << i;
      ASSERT_EQ(csv.rows[i][1], static_cast<double>(i + 1)) << e.path() << ": rows missing or out of order";
    }
    const fs::path w = wdir / e.path().filename();
    ASSERT_TRUE(fs::exists(w)) << w;
    const Csv wc = read_csv(w);
    ASSERT_FALSE(wc.rows.empty()) << w;
    const double loop_reached = wc.rows.back()[0], recorded = csv.rows.back()[0];
    std::printf("%s: killed at t = %.3f s; the loop reached %.4f s (witness), the file holds up to %.4f s\n",
                e.path().filename().c_str(), killed_at, loop_reached, recorded);
    if (loop_reached < killed_at - 0.3)
      GTEST_SKIP() << "the witness (or the loop) lagged " << killed_at - loop_reached << " s behind the kill: cannot judge";
    EXPECT_GE(recorded, loop_reached - 0.1) << e.path() << ": more than 100 ms lost";
  }
  EXPECT_GE(files, 6);
}

}  // namespace
