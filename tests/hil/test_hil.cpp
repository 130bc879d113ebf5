// Hardware-in-the-loop: the hardware path end to end against `servoflow board-emu` on a real
// pseudo-terminal. Each test starts its own emulator, reads its pty path from stdout, and runs
// `servoflow run ... --variant hw --mode realtime` against it as a child process. Waits are on
// pipes and process exits with deadlines; the only timing bound (the watchdog's) has a wide
// margin and is measured on the emulator's clock.

#include <gtest/gtest.h>

#include <board/frame_parser.hpp>
#include <board/protocol.hpp>
#include <board/serial_port.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

#include "../runtime/test_util.hpp"
#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using servoflow::test::Process;
using servoflow::test::read_csv;
using servoflow::test::slurp;

const std::string kBin = SERVOFLOW_BINARY;
const std::string kMotorPid = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/examples/motor_pid.yaml";
const std::string kJog = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/examples/jog.yaml";
const std::string kParabola = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/icasbot/parabola.yaml";
const std::string kRobot = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/icasbot/robot.yaml";

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

struct Emulator {
  explicit Emulator(std::vector<std::string> args) : proc([&] {
    args.insert(args.begin(), {kBin, "board-emu"});
    return args;
  }()) {
    if (!proc.wait_for_stdout_line(path, 10000)) path.clear();
  }
  // The `board-emu: <what>: k=v ...` line as a map (the last one printed).
  std::map<std::string, double> stats(const std::string& what) const {
    std::map<std::string, double> m;
    const std::string tag = "board-emu: " + what + ": ";
    const auto at = proc.err().rfind(tag);
    if (at == std::string::npos) return m;
    std::istringstream line(proc.err().substr(at + tag.size(), proc.err().find('\n', at) - at - tag.size()));
    for (std::string kv; line >> kv;) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) continue;
      try {
        m[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      } catch (const std::exception&) {  // a word (last_zero_by=command): not a counter
      }
    }
    return m;
  }
  Process proc;
  std::string path;
};

std::vector<std::string> hw_run(const std::string& graph, const std::string& device, int domain, const std::string& record,
                                double duration, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {kBin,       "run",          graph,         "--variant",        "hw",
                                "--mode",   "realtime",     "--duration",  std::to_string(duration),
                                "--domain", std::to_string(domain),        "--no-progress",
                                "--set",    "board.device=" + device};
  if (!record.empty()) a.insert(a.end(), {"--record", record});
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

// A SIGKILLed runner leaves its Fast DDS shared-memory segments behind; remove the unused ones.
void clean_dds_shm() {
  if (std::system("command -v fastdds > /dev/null 2>&1") != 0) return;
  Process clean({"/bin/sh", "-c", "fastdds shm clean > /dev/null 2>&1"});
  clean.wait_exit(20000);
}

// Every CSV ends with a complete line and has as many fields per row as its header.
void expect_complete_recording(const fs::path& dir) {
  EXPECT_TRUE(fs::exists(dir / "run.yaml"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".csv") continue;
    ++files;
    const std::string text = slurp(e.path());
    ASSERT_FALSE(text.empty()) << e.path();
    EXPECT_EQ(text.back(), '\n') << e.path();
    auto csv = read_csv(e.path());
    for (const auto& row : csv.rows) ASSERT_EQ(row.size(), csv.header.size()) << e.path();
  }
  EXPECT_GE(files, 4);
}

double column_max_abs_diff(const servoflow::test::Csv& a, const servoflow::test::Csv& b, const std::string& col,
                           double t_end, int* compared) {
  const int ca = a.column(col), cb = b.column(col);
  std::map<long, double> bt;
  for (const auto& r : b.rows) bt[std::lround(r[0] * 1e6)] = r[static_cast<std::size_t>(cb)];
  double worst = 0;
  *compared = 0;
  for (const auto& r : a.rows) {
    if (r[0] > t_end) break;
    auto it = bt.find(std::lround(r[0] * 1e6));
    if (it == bt.end()) continue;
    worst = std::max(worst, std::abs(r[static_cast<std::size_t>(ca)] - it->second));
    ++*compared;
  }
  return worst;
}

double max_tracking_error(const servoflow::test::Csv& est, const servoflow::test::Csv& ref, double t_end) {
  int n = 0;
  return column_max_abs_diff(est, ref, "position.0", t_end, &n);
}

// Largest start lateness of a realtime run's 1 kHz group, from its report (ms), -1 if absent.
double max_jitter_ms(const std::string& err) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex(R"(1000 Hz +\d+ +\d+ +[0-9.]+ us +[0-9.]+ us +([0-9.]+) us)"))) return -1;
  return std::stod(m[1]) * 1e-3;
}

// The longest FEEDBACK gaps the driver logged (board clock, arrival), ms; -1 if absent.
std::pair<double, double> feedback_gaps_ms(const std::string& err) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex(R"(FEEDBACK gaps up to ([0-9.]+) ms \(board clock\), ([0-9.]+) ms \(arrival\))")))
    return {-1, -1};
  return {std::stod(m[1]), std::stod(m[2])};
}

// The tracking tests compare against strict bounds that only hold at SCHED_FIFO.
bool fifo_refused(const Process& runner, const Process& emulator) {
  return runner.err().find("SCHED_FIFO refused") != std::string::npos ||
         emulator.err().find("SCHED_FIFO refused") != std::string::npos;
}

// A realtime run whose ticks started more than this late was starved by the machine, not by us.
constexpr double kStarvedMs = 10.0;  // 10 control periods

// The longest stall of a realtime run's loop (ms): its ticks are never late by more than a base
// tick (missed ones are skipped), so the stall shows here, 0 when nothing was skipped.
double longest_stall_ms(const std::string& err) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex(R"(ticks skipped \(the loop fell behind; longest stall ([0-9.]+) ms\))"))) return 0;
  return std::stod(m[1]);
}

// A run the machine stalled for longer than a driver's freshness bound stops with the loop-gap
// fault (docs/safety.md) before what a test is about can happen: that test cannot judge it.
bool stalled(const Process& p) { return p.err().find("is in its safe state: the loop stalled for") != std::string::npos; }
#define SKIP_IF_STALLED(p) \
  if (stalled(p)) GTEST_SKIP() << "the machine stalled the run past its freshness bound:\n" << (p).err()

// The same graph, the same 2 s: lockstep simulation (plant.dc_motor at 10 kHz, zero transport
// delay) against realtime on the emulator (the same motor model, duty x 24 V, 4096-count encoder,
// 1 kHz FEEDBACK). They differ by what a board adds: FEEDBACK is 0-1 ms old when the controller
// reads it (the board's clock is not synchronised with the executor's), each frame spends 0.13 ms
// (COMMAND) and 0.31 ms (FEEDBACK) on the 1 Mbaud line, the duty is quantised to 1e-4 (2.4 mV),
// and the host's scheduling: a late tick holds the old duty longer. Emulator and runner run at
// SCHED_FIFO (--fifo), as a hardware run should (only here and in the watchdog test: a SCHED_FIFO
// emulator waking 3000 times a second made other processes' DDS discovery fail now and then, so
// the other HIL tests run at normal priority with timeouts that do not depend on timing, and the
// HIL tests run serially). Measured on the shared 2-core VM: the sim's
// error peaks at 13.1 mrad during the 1 rad rise, a clean realtime run's (ticks <= 6 ms late) at
// 13.5-16 mrad, and the trajectories stay within 1.5-9 mrad of each other. The strict bounds keep
// a ~2x margin on that and catch a wrong gain scaling, unit, encoder resolution or sign.
// Starvation: even at SCHED_FIFO, ticks sometimes start ~100 ms late on this VM (the pty's
// delivery runs in kernel workers at normal priority; the recorder writes from the executor thread,
// so dirty-page throttling may stall it too), and such a run deviates by 40-70 mrad. A run whose
// report shows ticks > 10 ms late, or whose driver saw a FEEDBACK gap > 10 ms (board clock or
// arrival), is retried (3 attempts); if every attempt was starved, the loose bounds are checked and
// the test is skipped (GTEST_SKIP, with the reason), never passed.
TEST(Hil, RealtimeOnTheEmulatorTracksLikeTheLockstepSimulation) {
  const fs::path sim_dir = out_dir("tracking_sim");
  Process sim({kBin, "run", kMotorPid, "--duration", "2", "--domain", "140", "--no-progress", "--record", sim_dir.string()});
  ASSERT_EQ(sim.wait_exit(30000), 0) << sim.err();
  auto sim_est = read_csv(sim_dir / "motor.estimate.csv");
  auto ref = read_csv(sim_dir / "motor.reference.csv");
  const double e_sim = max_tracking_error(sim_est, ref, 2.0);
  const double q_end_sim = sim_est.rows.back()[static_cast<std::size_t>(sim_est.column("position.0"))];

  double diff = 0, e_hw = 0, q_end_hw = 0, late_ms = 1e9;
  std::string log;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    Emulator emu({"--fifo", "--motors", "1", "--counts-per-rev", "4096", "--seed", "3"});
    ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
    const fs::path hw_dir = out_dir("tracking_hw");
    Process hw(hw_run(kMotorPid, emu.path, 141, hw_dir.string(), 2.0,
                      {"--fifo", "--record-topic", "/motor/estimate", "--set", "driver.feedback_timeout=2s"}));
    const int rc = hw.wait_exit(30000);
    if (fifo_refused(hw, emu.proc)) GTEST_SKIP() << "SCHED_FIFO was refused: this test needs it (run as root or with CAP_SYS_NICE)";
    if (stalled(hw)) {
      std::printf("attempt %d: stalled past the freshness bound (exit %d)\n", attempt, rc);
      emu.proc.signal(SIGTERM);
      emu.proc.wait_exit(10000);
      continue;
    }
    ASSERT_EQ(rc, 0) << hw.err() << emu.proc.err();
    auto hw_est = read_csv(hw_dir / "motor.estimate.csv");
    ASSERT_GT(hw_est.rows.size(), 1900u);
    int compared = 0;
    const double d = column_max_abs_diff(hw_est, sim_est, "position.0", 2.0, &compared);
    EXPECT_GT(compared, 1900);
    const auto gaps = feedback_gaps_ms(hw.err());
    // Starvation of either end: late ticks (host), or FEEDBACK that paused (emulator or pty).
    const double late = std::max({max_jitter_ms(hw.err()), longest_stall_ms(hw.err()), gaps.first, gaps.second});
    std::printf("attempt %d: max |q_hw - q_sim| = %.5f rad; max error sim %.5f rad, hw %.5f rad; worst stall %.1f ms\n",
                attempt, d, e_sim, max_tracking_error(hw_est, ref, 2.0), late);
    if (late < late_ms) {  // keep the least starved attempt
      late_ms = late;
      diff = d;
      e_hw = max_tracking_error(hw_est, ref, 2.0);
      q_end_hw = hw_est.rows.back()[static_cast<std::size_t>(hw_est.column("position.0"))];
      log = hw.err();
    }
    emu.proc.signal(SIGTERM);
    ASSERT_EQ(emu.proc.wait_exit(10000), 0);
    auto s = emu.stats("exit");
    EXPECT_EQ(s["rx_crc_errors"], 0);  // the pty does not damage bytes
    EXPECT_EQ(s["commands_rejected"], 0);
    if (late >= 0 && late <= kStarvedMs) break;
  }
  if (late_ms == 1e9) GTEST_SKIP() << "every attempt stalled past the freshness bound";
  ASSERT_GE(late_ms, 0) << "no realtime report in:\n" << log;
  // Loose, always: the same trajectory (within 10 % of the 1 rad rise), settled on the target.
  EXPECT_LT(diff, 0.1) << log;
  EXPECT_GT(e_hw, 0.7 * e_sim) << "suspiciously better than the zero-delay simulation";
  EXPECT_NEAR(q_end_hw, 1.0, 0.02);
  if (late_ms <= kStarvedMs) {
    // Strict, for a run the machine did not starve: within 2 % of the simulation at every
    // millisecond, the same error to within 1.5x + 5 mrad, settled to 2 encoder counts.
    EXPECT_LT(diff, 0.02) << log;
    EXPECT_LT(e_hw, 1.5 * e_sim + 0.005) << log;
    EXPECT_NEAR(q_end_hw, q_end_sim, 2 * 2 * M_PI / 4096);
  } else {
    // A gross error still fails above; a starved run cannot show the strict bounds: skipped, not passed.
    GTEST_SKIP() << "every attempt was starved (best: ticks up to " << late_ms
                 << " ms late): the strict bounds cannot be judged on this machine now";
  }
}

// The runner dies mid-jog (SIGKILL: no safe state, no last zero command). The board's watchdog
// must zero the output within its 50 ms, and say so: in its log and in what it sends.
TEST(Hil, WatchdogZeroesTheOutputsWhenTheRunnerIsKilled) {
  Emulator emu({"--fifo", "--motors", "1", "--counts-per-rev", "2400"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process runner(hw_run(kJog, emu.path, 142, "", 30.0,
                        {"--set", "jog.channels=1", "--set", "driver.channels=1", "--set", "estimator.channels=1",
                         "--set", "jog.value=0.2", "--set", "jog.duration=0"}));
  // The board logs its first valid command; after a few more the jog duty is certainly applied.
  ASSERT_TRUE(emu.proc.wait_for_stderr("first command", 15000)) << emu.proc.err() << runner.err();
  ASSERT_TRUE(runner.wait_for_stderr("running 'jog'", 15000)) << runner.err();
  runner.signal(SIGKILL);
  EXPECT_EQ(runner.wait_exit(10000), 128 + SIGKILL);
  clean_dds_shm();

  ASSERT_TRUE(emu.proc.wait_for_stderr("watchdog tripped", 5000)) << emu.proc.err();
  std::smatch m;
  const std::string log = emu.proc.err();
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(no valid COMMAND for ([0-9.]+) ms \(timeout 50 ms.*ch0 was (-?\d+))")))
      << log;
  const double gap_ms = std::stod(m[1]);
  EXPECT_EQ(std::stoi(m[2]), 2000) << "the jog duty 0.2 was applied when the runner died";
  EXPECT_GE(gap_ms, 50.0);
  // On the emulator's clock; a board's hardware timer is exact, the emulator wakes at SCHED_FIFO
  // within a few ms on this VM. 2x the timeout still tells a working watchdog from a broken one.
  EXPECT_LE(gap_ms, 100.0) << "the emulator woke late (starved machine?)";

  // Ask the board itself: open the line the dead runner held, PING, and read what it streams.
  servoflow::board::SerialPort port;
  port.open(emu.path, 1000000);
  std::uint8_t frame[servoflow::board::kMaxFrameSize];
  const std::size_t n = servoflow::board::encode(servoflow::board::PingMsg{42}, frame, sizeof frame);
  ASSERT_EQ(port.write(frame, n).size, n);
  servoflow::board::FrameParser parser;
  bool heartbeat = false, feedback = false;
  const std::int64_t deadline = servoflow::test::mono_ms() + 3000;
  while (!(heartbeat && feedback) && servoflow::test::mono_ms() < deadline) {
    port.wait_readable(100);
    std::uint8_t buf[512];
    servoflow::board::IoResult r = port.read(buf, sizeof buf);
    parser.feed(buf, r.size, [&](const servoflow::board::FrameView& f) {
      servoflow::board::HeartbeatMsg h;
      servoflow::board::FeedbackMsg fb;
      if (decode(f, h) == servoflow::board::DecodeStatus::ok && h.token == 42) {
        heartbeat = true;
        EXPECT_TRUE(h.status & servoflow::board::status::kWatchdogTripped);
        EXPECT_EQ(h.watchdog_trips, 1u);
      } else if (decode(f, fb) == servoflow::board::DecodeStatus::ok) {
        feedback = true;
        EXPECT_EQ(fb.applied[0], 0);
        EXPECT_TRUE(fb.status & servoflow::board::status::kWatchdogTripped);
      }
    });
  }
  EXPECT_TRUE(heartbeat);
  EXPECT_TRUE(feedback);
}

// The board goes away mid-run: the run stops with exit 1 and an error naming the device; the
// recording is complete and ends with the driver's zero.
TEST(Hil, DisconnectStopsTheRunNamingTheDevice) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--disconnect-after", "1.0"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  const fs::path dir = out_dir("disconnect");
  // A long feedback timeout: on a starved machine a stall must not end the run before the
  // disconnect does.
  Process runner(hw_run(kMotorPid, emu.path, 143, dir.string(), 10.0, {"--set", "driver.feedback_timeout=5s"}));
  EXPECT_EQ(runner.wait_exit(20000), 1) << runner.err();
  SKIP_IF_STALLED(runner);
  EXPECT_EQ(emu.proc.wait_exit(5000), 0) << emu.proc.err();
  EXPECT_NE(runner.err().find("board " + emu.path + " disconnected (read: "), std::string::npos) << runner.err();
  EXPECT_NE(runner.err().find("last FEEDBACK"), std::string::npos) << runner.err();
  expect_complete_recording(dir);
  auto duty = read_csv(dir / "motor.duty.csv");
  ASSERT_GT(duty.rows.size(), 200u);  // it ran for a while (the emulator's 1 s minus start-up)
  EXPECT_LT(duty.rows.back()[0], 2.0);
  EXPECT_EQ(duty.rows.back()[2], 0.0);
}

// The board hangs (no more FEEDBACK, nothing read): the driver's feedback timeout stops the run.
TEST(Hil, FeedbackLossFaultsTheDriverWithWhatItLastHeard) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--stall-after", "0.8"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process runner(hw_run(kMotorPid, emu.path, 144, "", 10.0));
  EXPECT_EQ(runner.wait_exit(20000), 1) << runner.err();
  SKIP_IF_STALLED(runner);
  EXPECT_NE(runner.err().find("board " + emu.path + ": no FEEDBACK for"), std::string::npos) << runner.err();
  EXPECT_NE(runner.err().find("(the one this command would use, by the board's clock; feedback_timeout 100 ms); last "
                              "FEEDBACK"),
            std::string::npos)
      << runner.err();
  EXPECT_NE(runner.err().find("node 'driver' faulted"), std::string::npos) << runner.err();
}

// 2 % of the frames in each direction get a damaged byte: the run completes, both ends count
// the damage, and no damaged frame is taken for a good one.
TEST(Hil, CorruptionIsCountedAndTheRunCompletes) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--corrupt", "0.02", "--seed", "7"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  const fs::path dir = out_dir("corruption");
  Process runner(hw_run(kMotorPid, emu.path, 145, dir.string(), 2.0,
                        {"--set", "driver.feedback_timeout=2s", "--record-topic", "/motor/estimate"}));
  const int rc = runner.wait_exit(30000);
  SKIP_IF_STALLED(runner);
  ASSERT_EQ(rc, 0) << runner.err();
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  auto s = emu.stats("exit");
  std::smatch m;
  const std::string log = runner.err();
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(host side: rx (\d+) frames .*?, (\d+) CRC errors, (\d+) header errors)")))
      << log;
  const double host_bad = std::stod(m[2]) + std::stod(m[3]);
  ASSERT_TRUE(std::regex_search(log, m, std::regex(R"(board side: rx (\d+) frames, (\d+) CRC errors, (\d+) header errors)")))
      << log;
  const double board_bad = std::stod(m[2]) + std::stod(m[3]);
  std::printf("corruption: injected h2b %g b2h %g; detected by the board %g, by the host %g\n", s["h2b_corrupted"],
              s["b2h_corrupted"], board_bad, host_bad);
  // ~2000 commands and ~2000 feedbacks at 2 %: about 40 damaged each way.
  EXPECT_GE(s["h2b_corrupted"], 15);
  EXPECT_GE(s["b2h_corrupted"], 15);
  // A damaged sync byte is lost as garbage, not counted as a frame error (2 of ~15-31 bytes);
  // everything else is caught by ~LEN or the CRC. Never more detections than injections.
  EXPECT_LE(board_bad, s["h2b_corrupted"]);
  EXPECT_GE(board_bad, 0.6 * s["h2b_corrupted"]);
  EXPECT_GE(host_bad, 10);
  EXPECT_LE(host_bad, s["b2h_corrupted"]);
  EXPECT_TRUE(fs::exists(dir / "run.yaml"));
  auto est = read_csv(dir / "motor.estimate.csv");
  EXPECT_NEAR(est.rows.back()[static_cast<std::size_t>(est.column("position.0"))], 1.0, 0.05);
}

// A command outside the driver's limits never reaches the wire, and the run stops saying why.
TEST(Hil, OutOfLimitsCommandIsRefusedBeforeTheWire) {
  Emulator emu({"--motors", "6", "--model", "drum"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process runner(hw_run(kJog, emu.path, 146, "", 1.0, {"--set", "jog.channel=3", "--set", "jog.value=0.5"}));
  EXPECT_EQ(runner.wait_exit(20000), 1) << runner.err();
  SKIP_IF_STALLED(runner);
  EXPECT_NE(runner.err().find("command 0.5 on channel 3 is outside the limits [-0.3, 0.3]; not sent"), std::string::npos)
      << runner.err();
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  EXPECT_EQ(emu.stats("exit")["max_duty"], 0) << emu.proc.err();
}

// Board configuration errors are graph errors: `servoflow check` reports them without hardware.
TEST(Hil, BoardConfigurationErrorsAreFoundByCheck) {
  for (const char* name : {"board_channel_mismatch.yaml", "board_baud_and_limits.yaml"}) {
    const std::string file = std::string(SERVOFLOW_SOURCE_DIR) + "/tests/hil/graphs/" + name;
    Process check({kBin, "check", file});
    EXPECT_EQ(check.wait_exit(20000), 1) << check.err();
    std::istringstream text(slurp(file));
    int expectations = 0;
    for (std::string line; std::getline(text, line);)
      if (line.rfind("# expect: ", 0) == 0) {
        ++expectations;
        EXPECT_NE(check.err().find(line.substr(10)), std::string::npos) << "missing: " << line << "\nin:\n" << check.err();
      }
    EXPECT_GT(expectations, 0);
  }
}

// A board graph forced into lockstep would command a real motor as fast as the CPU allows: it is
// refused when the graph is built, before the port is even opened (the board hears nothing).
TEST(Hil, LockstepOnABoardIsRefusedBeforeTheFirstFrame) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  auto args = hw_run(kMotorPid, emu.path, 148, "", 5.0);
  args[std::find(args.begin(), args.end(), "realtime") - args.begin()] = "lockstep";
  Process runner(args);
  EXPECT_EQ(runner.wait_exit(20000), 1) << runner.err();
  EXPECT_NE(runner.err().find("node 'driver': configure failed: a board graph needs clock.mode realtime (--mode realtime)"),
            std::string::npos)
      << runner.err();
  EXPECT_NE(runner.err().find("node 'estimator': configure failed: a board graph needs clock.mode realtime"),
            std::string::npos)
      << runner.err();
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  EXPECT_EQ(emu.stats("exit")["h2b_frames"], 0) << emu.proc.err();
}

// Jog: 15 % duty on channel 3 of a six-drum board for 0.5 s winds drum 3 and no other; the load
// cells, calibrated by the estimator, read each cable's tension.
TEST(Hil, JogMovesOnlyTheJoggedChannel) {
  Emulator emu({"--motors", "6", "--model", "drum"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  const fs::path dir = out_dir("jog");
  Process runner(hw_run(kJog, emu.path, 147, dir.string(), 1.0,
                        {"--set", "jog.channel=3", "--set", "jog.value=0.15", "--set", "jog.duration=0.5", "--set",
                         "driver.feedback_timeout=2s", "--set", "estimator.load_cells=6", "--set",
                         "estimator.load_cell_scale=[0.001, 0.001, 0.001, 0.001, 0.001, 0.001]"}));
  const int rc = runner.wait_exit(20000);
  SKIP_IF_STALLED(runner);
  ASSERT_EQ(rc, 0) << runner.err();
  auto sensors = read_csv(dir / "jog.sensors.csv");
  ASSERT_FALSE(sensors.rows.empty());
  const auto& last = sensors.rows.back();
  for (int i = 0; i < 6; ++i) {
    const double counts = last[static_cast<std::size_t>(sensors.column("encoder_counts." + std::to_string(i)))];
    if (i == 3)
      EXPECT_GT(counts, 50) << "drum 3 did not wind";
    else
      EXPECT_EQ(counts, 0) << "drum " << i << " moved";
  }
  // Load cells: each cable holds the emulator's 0.3 kg (9.81 m/s^2), read at 0.001 N per count.
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(last[static_cast<std::size_t>(sensors.column("load_cells." + std::to_string(j)))], 0.3 * 9.81, 0.002)
        << "load cell " << j;
  auto applied = read_csv(dir / "jog.applied.csv");
  double peak = 0;
  for (const auto& r : applied.rows) peak = std::max(peak, r[static_cast<std::size_t>(applied.column("value.3"))]);
  EXPECT_DOUBLE_EQ(peak, 0.15);
  EXPECT_EQ(applied.rows.back()[static_cast<std::size_t>(applied.column("value.3"))], 0.0);
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  EXPECT_EQ(emu.stats("exit")["max_duty"], 1500);
}

// ---------------------------------------------------------------------------------------------
// The ICaSbot on the emulated rig (board-emu --model icasbot: the same CableRobotPlant, read from the
// same robot file) against the lockstep simulation of graphs/icasbot/parabola.yaml, eq19, the whole
// 5.69 s path. Compared at the 100 Hz control samples: the estimated pose (forward kinematics of the
// encoder counts, what the controller sees) of both runs, each one's tracking error against the
// reference, and the calibrated load cells.
// Why they differ: (1) latency: in lockstep the controller reads the sensors of the very instant it
// commands (zero delay); on the board the FEEDBACK it reads is 0-2 ms old (500 Hz stream) plus 0.85
// ms on the line, and its COMMAND takes 0.17 ms plus the host's wake-up lateness, so the duty
// changes ~0.5-3 ms later than in the sim; (2) sampling: the board samples on its own clock, so the
// counts the 100 Hz estimator differentiates are not exactly 10 ms apart (speed noise); (3)
// quantisation: the duty goes over the wire in 1e-4 steps, the load cells through the ADC (0.1 mN
// per count, negligible), encoders are 2400 counts/rev in both (39 um of cable per count);
// (4) the load-cell noise (0.02 N) is drawn from the same seed but at different instants. The rig's
// integration steps are irregular (each board event) instead of the plant's 2 x 0.5 ms.
// Measured on the shared 2-core VM (load ~2): sim max tracking error 0.192 cm, hw 0.193 cm, the two
// estimated paths within 0.018 cm of each other (RMS 0.006 cm), mean tensions within 0.002 N.
// Bounds: 0.1 cm between the paths (5x margin; the path spans 25 cm, the sim's own error is 0.19
// cm), hw error within 1.25x the sim's + 0.03 cm, mean tensions within 0.02 N (a load-cell scale
// off by 5 % would be 0.1 N). A run the machine starved (ticks > 10 ms late, FEEDBACK gaps > 10 ms)
// is retried, as above (arrival gaps count beyond the 10 ms the 100 Hz host waits between reads);
// if every attempt was starved, the loose bounds are checked and the test is skipped. Emulator and runner at
// SCHED_FIFO, as in the motor_pid test: at normal priority on a loaded machine the board's stream
// stalled for 30-40 ms and one run deviated by 0.26 cm.
double pose_diff_cm(const servoflow::test::Csv& a, const servoflow::test::Csv& b, double t_end, int* compared) {
  std::map<long, std::size_t> bt;
  for (std::size_t i = 0; i < b.rows.size(); ++i) bt[std::lround(b.rows[i][0] * 1e6)] = i;
  double worst = 0;
  *compared = 0;
  for (const auto& r : a.rows) {
    if (r[0] > t_end) break;
    auto it = bt.find(std::lround(r[0] * 1e6));
    if (it == bt.end()) continue;
    const auto& q = b.rows[it->second];
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
      const std::string c = "pose." + std::to_string(k);
      const double d = r[static_cast<std::size_t>(a.column(c))] - q[static_cast<std::size_t>(b.column(c))];
      d2 += d * d;
    }
    worst = std::max(worst, std::sqrt(d2) * 100);
    ++*compared;
  }
  return worst;
}

std::vector<double> mean_load_cells(const servoflow::test::Csv& sensors) {
  std::vector<double> m(6, 0.0);
  for (const auto& r : sensors.rows)
    for (int j = 0; j < 6; ++j) m[static_cast<std::size_t>(j)] += r[static_cast<std::size_t>(sensors.column("load_cells." + std::to_string(j)))];
  for (double& v : m) v /= static_cast<double>(sensors.rows.size());
  return m;
}

double max_jitter_ms_at(const std::string& err, const std::string& rate) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex(rate + R"( Hz +\d+ +\d+ +[0-9.]+ us +[0-9.]+ us +([0-9.]+) us)"))) return -1;
  return std::stod(m[1]) * 1e-3;
}

// One comparison of the emulated rig with the lockstep simulation: sim_extra selects the
// simulation's plant, emu_extra the emulator's rig (the hw run has no plant of its own). Skips
// (GTEST_SKIP, returning) as described above.
void icasbot_rig_against_simulation(const std::string& tag, const std::vector<std::string>& sim_extra,
                                    const std::vector<std::string>& emu_extra, int sim_domain, int hw_domain) {
  const fs::path sim_dir = out_dir(tag + "_sim");
  std::vector<std::string> sim_args{kBin, "run", kParabola, "--domain", std::to_string(sim_domain), "--no-progress",
                                    "--record", sim_dir.string()};
  sim_args.insert(sim_args.end(), sim_extra.begin(), sim_extra.end());
  Process sim(sim_args);
  ASSERT_EQ(sim.wait_exit(60000), 0) << sim.err();
  const auto ref = read_csv(sim_dir / "icasbot.reference_pose.csv");
  const auto sim_pose = read_csv(sim_dir / "icasbot.estimated_pose.csv");
  int n = 0;
  const double e_sim = pose_diff_cm(sim_pose, ref, 5.69, &n);
  ASSERT_GT(n, 560);
  const auto sim_lc = mean_load_cells(read_csv(sim_dir / "icasbot.sensors.csv"));

  double diff = 0, e_hw = 0, late_ms = 1e9, lc_worst = 0;
  std::string log;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    std::vector<std::string> emu_args{"--fifo", "--model", "icasbot", "--robot", kRobot, "--seed", "3"};
    emu_args.insert(emu_args.end(), emu_extra.begin(), emu_extra.end());
    Emulator emu(emu_args);
    ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
    const fs::path hw_dir = out_dir(tag + "_hw");
    std::vector<std::string> hw_args{kBin, "run", kParabola, "--variant", "hw", "--fifo", "--domain",
                                     std::to_string(hw_domain), "--no-progress", "--record", hw_dir.string(), "--set",
                                     "board.device=" + emu.path, "--set", "driver.feedback_timeout=2s", "--record-topic",
                                     "/icasbot/estimated_pose", "--record-topic", "/icasbot/reference_pose",
                                     "--record-topic", "/icasbot/sensors", "--record-topic", "/icasbot/pwm"};
    Process hw(hw_args);  // the rig is the emulator's: sim_extra (plant options) is not for this run
    const int rc = hw.wait_exit(60000);
    if (fifo_refused(hw, emu.proc)) GTEST_SKIP() << "SCHED_FIFO was refused: this test needs it (run as root or with CAP_SYS_NICE)";
    emu.proc.signal(SIGTERM);
    ASSERT_EQ(emu.proc.wait_exit(10000), 0);
    if (stalled(hw)) {
      std::printf("%s attempt %d: stalled past the freshness bound (exit %d)\n", tag.c_str(), attempt, rc);
      continue;
    }
    ASSERT_EQ(rc, 0) << hw.err() << emu.proc.err();
    EXPECT_EQ(emu.stats("exit")["commands_rejected"], 0);
    EXPECT_EQ(emu.proc.err().find("rig: a cable went slack"), std::string::npos) << emu.proc.err();
    const auto hw_pose = read_csv(hw_dir / "icasbot.estimated_pose.csv");
    const auto hw_ref = read_csv(hw_dir / "icasbot.reference_pose.csv");
    int compared = 0;
    const double d = pose_diff_cm(hw_pose, sim_pose, 5.69, &compared);
    EXPECT_GT(compared, 560);
    const double e = pose_diff_cm(hw_pose, hw_ref, 5.69, &compared);
    const auto hw_lc = mean_load_cells(read_csv(hw_dir / "icasbot.sensors.csv"));
    double lc = 0;
    for (int j = 0; j < 6; ++j) lc = std::max(lc, std::abs(hw_lc[static_cast<std::size_t>(j)] - sim_lc[static_cast<std::size_t>(j)]));
    const auto gaps = feedback_gaps_ms(hw.err());
    // The host reads the line once per 10 ms tick, so arrival gaps start at 10 ms here.
    const double late =
        std::max({max_jitter_ms_at(hw.err(), "100"), longest_stall_ms(hw.err()), gaps.first, gaps.second - 10.0});
    std::printf("%s attempt %d: max |p_hw - p_sim| = %.3f cm; max tracking error sim %.3f cm, hw %.3f cm; "
                "mean tensions within %.4f N; worst stall %.1f ms (ticks %.1f, FEEDBACK board clock %.1f, arrival %.1f)\n",
                tag.c_str(), attempt, d, e_sim, e, lc, late, max_jitter_ms_at(hw.err(), "100"), gaps.first, gaps.second);
    if (late < late_ms) {
      late_ms = late;
      diff = d;
      e_hw = e;
      lc_worst = lc;
      log = hw.err();
    }
    if (late >= 0 && late <= kStarvedMs) break;
  }
  if (late_ms == 1e9) GTEST_SKIP() << "every attempt stalled past the freshness bound";
  ASSERT_GE(late_ms, 0) << "no realtime report in:\n" << log;
  // Loose, always: the same path (the parabola spans 25 cm), the calibration right to 0.1 N.
  EXPECT_LT(diff, 1.0) << log;
  EXPECT_LT(lc_worst, 0.1) << log;
  EXPECT_GT(e_hw, 0.5 * e_sim) << "suspiciously better than the zero-delay simulation";
  if (late_ms <= kStarvedMs) {
    EXPECT_LT(diff, 0.1) << log;
    EXPECT_LT(e_hw, 1.25 * e_sim + 0.03) << log;
    EXPECT_LT(lc_worst, 0.02) << log;
  } else {
    GTEST_SKIP() << "every attempt was starved (best: " << late_ms
                 << " ms late): the strict bounds cannot be judged on this machine now";
  }
}

TEST(Hil, IcasbotParabolaOnTheEmulatedRigTracksLikeTheLockstepSimulation) {
  icasbot_rig_against_simulation("icasbot", {}, {}, 170, 171);
}

// The same with the physical drum motors (issue 18): the simulation's variant `physical` and
// `board-emu --motor-model physical`, so the emulated rig is the same geared DC motors.
TEST(Hil, IcasbotParabolaOnThePhysicalMotorsOfTheEmulatedRig) {
  icasbot_rig_against_simulation("icasbot_physical", {"--variant", "physical"}, {"--motor-model", "physical"}, 177, 178);
}

// --motor-model is the six-cable rig's (its robot file holds the physical rows): with another
// model it is a usage error, before any pseudo-terminal is made.
TEST(Hil, MotorModelIsForTheIcasbotRigOnly) {
  Process p({kBin, "board-emu", "--model", "dc_motor", "--motor-model", "physical"});
  EXPECT_EQ(p.wait_exit(10000), 2);
  EXPECT_NE(p.err().find("--motor-model is for --model icasbot only"), std::string::npos) << p.err();
}

// `servoflow jog` on a six-drum board: +15 % on channel 3 winds drum 3 and nothing else; -15 %
// unwinds it. The emulator's own counters (its encoders and the signed peak duty it applied per
// channel) are the evidence, not the runner's recording.
TEST(Hil, JogVerbMovesOnlyTheChosenChannelInTheChosenDirection) {
  Emulator emu({"--motors", "6", "--model", "drum"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  auto jog = [&](const std::string& pwm, int domain, const std::string& record) {
    std::vector<std::string> a = {kBin, "jog", "--variant", "hw", "--set", "board.device=" + emu.path,
                                  "--set", "driver.feedback_timeout=2s", "--channel", "3",
                                  "--pwm", pwm, "--for", "0.5s", "--domain", std::to_string(domain), "--no-progress"};
    if (!record.empty()) a.insert(a.end(), {"--record", record});
    return a;
  };
  const fs::path dir = out_dir("jog_verb");
  Process up(jog("15", 172, dir.string()));
  const int rc_up = up.wait_exit(20000);
  SKIP_IF_STALLED(up);
  ASSERT_EQ(rc_up, 0) << up.err();
  EXPECT_NE(up.err().find("jog: channel 3 at +15 % for 0.5 s, then 0"), std::string::npos) << up.err();
  EXPECT_NE(up.err().find("board watchdog 50 ms"), std::string::npos) << up.err();
  const std::size_t mark = emu.proc.err().size();
  emu.proc.signal(SIGUSR1);
  ASSERT_TRUE(emu.proc.wait_for_stderr("board-emu: stats:", 5000, mark)) << emu.proc.err();
  ASSERT_TRUE(emu.proc.wait_until([&] { return emu.proc.err().find('\n', emu.proc.err().find("board-emu: stats:", mark)) != std::string::npos; }, 5000));
  auto s = emu.stats("stats");
  const double wound = s["encoder.3"];
  EXPECT_GT(wound, 50) << "drum 3 did not wind";
  EXPECT_EQ(s["peak_duty.3"], 1500);
  for (int i = 0; i < 6; ++i) {
    if (i == 3) continue;
    EXPECT_EQ(s["encoder." + std::to_string(i)], 0) << "drum " << i << " moved";
    EXPECT_EQ(s["peak_duty." + std::to_string(i)], 0) << "channel " << i << " was driven";
  }
  // The recording agrees and ends at 0.
  auto applied = read_csv(dir / "jog.applied.csv");
  ASSERT_FALSE(applied.rows.empty());
  EXPECT_EQ(applied.rows.back()[static_cast<std::size_t>(applied.column("value.3"))], 0.0);

  Process down(jog("-15", 173, ""));
  const int rc_down = down.wait_exit(20000);
  SKIP_IF_STALLED(down);
  ASSERT_EQ(rc_down, 0) << down.err();
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  s = emu.stats("exit");
  EXPECT_LT(s["encoder.3"], wound - 50) << "drum 3 did not unwind";
  for (int i = 0; i < 6; ++i)
    if (i != 3) {
      EXPECT_EQ(s["encoder." + std::to_string(i)], 0) << "drum " << i << " moved";
    }
  EXPECT_EQ(s["commands_rejected"], 0);
}

// Refusals happen before anything runs: the board hears nothing at all.
TEST(Hil, JogVerbRefusesBadRequestsBeforeTheWire) {
  Emulator emu({"--motors", "6", "--model", "drum"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  auto jog = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {kBin, "jog", "--variant", "hw", "--set", "board.device=" + emu.path,
                                  "--domain", "174", "--no-progress"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  Process channel(jog({"--channel", "6", "--pwm", "10", "--for", "0.3"}));
  EXPECT_EQ(channel.wait_exit(20000), 2) << channel.err();
  EXPECT_NE(channel.err().find("--channel 6 does not exist: driver 'driver' (driver.serial_board) of "), std::string::npos)
      << channel.err();
  EXPECT_NE(channel.err().find("drives 6 channels, valid 0..5"), std::string::npos) << channel.err();
  Process pwm(jog({"--channel", "3", "--pwm", "-50", "--for", "0.3"}));
  EXPECT_EQ(pwm.wait_exit(20000), 2) << pwm.err();
  EXPECT_NE(pwm.err().find("--pwm -50 % is beyond the limits [-30 %, 30 %] of driver 'driver'"), std::string::npos)
      << pwm.err();
  EXPECT_NE(pwm.err().find("refused, nothing was sent"), std::string::npos) << pwm.err();
  Process when(jog({"--channel", "3", "--pwm", "10", "--for", "soon"}));
  EXPECT_EQ(when.wait_exit(20000), 2) << when.err();
  EXPECT_NE(when.err().find("--for 'soon': expected a duration"), std::string::npos) << when.err();
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  auto s = emu.stats("exit");
  EXPECT_EQ(s["h2b_frames"], 0) << "a refused jog talked to the board";
  EXPECT_EQ(s["max_duty"], 0);
}

// --clamp jogs at the driver's limit instead, and says so.
TEST(Hil, JogVerbClampsToTheDriverLimitWhenAsked) {
  Emulator emu({"--motors", "6", "--model", "drum"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  Process run({kBin, "jog", "--variant", "hw", "--set", "board.device=" + emu.path,
               "--set", "driver.feedback_timeout=2s", "--domain", "175", "--no-progress", "--channel", "1", "--pwm", "80",
               "--for", "0.3", "--clamp"});
  const int rc = run.wait_exit(20000);
  SKIP_IF_STALLED(run);
  ASSERT_EQ(rc, 0) << run.err();
  EXPECT_NE(run.err().find("jog: --pwm 80 % is beyond the limits [-30 %, 30 %]"), std::string::npos) << run.err();
  EXPECT_NE(run.err().find("clamped to 30 %"), std::string::npos) << run.err();
  emu.proc.signal(SIGTERM);
  ASSERT_EQ(emu.proc.wait_exit(10000), 0);
  auto s = emu.stats("exit");
  EXPECT_EQ(s["max_duty"], 3000);
  EXPECT_EQ(s["peak_duty.1"], 3000);
  EXPECT_GT(s["encoder.1"], 0);
}

// Without a variant the jog is a dry run through driver.sim (lockstep): the applied command is
// the jog on its channel for exactly the window (200 ticks of 1 ms), 0 elsewhere and after.
TEST(Hil, JogVerbInSimulation) {
  const fs::path dir = out_dir("jog_sim");
  Process run({kBin, "jog", "--channel", "2", "--pwm", "-12", "--for", "200ms", "--domain", "176", "--no-progress",
               "--record", dir.string()});
  ASSERT_EQ(run.wait_exit(20000), 0) << run.err();
  auto applied = read_csv(dir / "jog.applied.csv");
  ASSERT_GT(applied.rows.size(), 400u);  // 0.2 s jog + 0.25 s tail at 1 kHz
  int on = 0;
  for (const auto& r : applied.rows) {
    for (int i = 0; i < 6; ++i) {
      const double v = r[static_cast<std::size_t>(applied.column("value." + std::to_string(i)))];
      if (i == 2 && v != 0.0) {
        EXPECT_DOUBLE_EQ(v, -0.12) << "t = " << r[0];
        EXPECT_LT(r[0], 0.2 - 1e-9);
        ++on;
      } else {
        EXPECT_EQ(v, 0.0) << "channel " << i << " at t = " << r[0];
      }
    }
  }
  EXPECT_EQ(on, 200);
}

// servoflow replay of a realtime board recording (docs/replay.md): the board's driver and
// estimator replaced by what they recorded, the PID computes exactly what it sent, row for row,
// up to the first tick the realtime loop skipped (the replay, in lockstep, runs every tick).
TEST(Hil, ReplayOfABoardRecordingReproducesTheControllerUpToASkippedTick) {
  Emulator emu({"--motors", "1", "--counts-per-rev", "4096", "--seed", "3"});
  ASSERT_FALSE(emu.path.empty()) << emu.proc.err();
  const fs::path rec = out_dir("replay_hw");
  Process hw(hw_run(kMotorPid, emu.path, 158, rec.string(), 1.5, {"--set", "driver.feedback_timeout=2s"}));
  const int rc = hw.wait_exit(30000);
  emu.proc.signal(SIGTERM);
  emu.proc.wait_exit(10000);
  SKIP_IF_STALLED(hw);
  ASSERT_EQ(rc, 0) << hw.err();

  const fs::path out = out_dir("replay_hw_out");
  fs::remove_all(out);
  Process rp({kBin, "replay", rec.string(), kMotorPid, "--variant", "hw", "--replace", "driver", "--replace", "estimator",
              "--record", out.string(), "--no-progress"});
  ASSERT_EQ(rp.wait_exit(30000), 0) << rp.err();
  EXPECT_NE(rp.err().find("open loop: driver read /motor/command (now from pid)"), std::string::npos) << rp.err();
  auto lines = [](const fs::path& f) {
    std::vector<std::string> v;
    std::istringstream in(slurp(f));
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  auto stamp = [](const std::string& row) { return std::stod(row.substr(0, row.find(','))); };
  const auto a = lines(rec / "motor.command.csv"), b = lines(out / "motor.command.csv");
  ASSERT_GT(a.size(), 2u);
  ASSERT_EQ(b.front(), a.front());
  std::size_t k = 1;
  for (; k < a.size() && k < b.size(); ++k) {
    if (k > 1 && stamp(a[k]) - stamp(a[k - 1]) > 1.5e-3) break;  // the realtime loop skipped a tick here
    ASSERT_EQ(b[k], a[k]) << "row " << k;
  }
  if (k == a.size()) {
    EXPECT_EQ(b.size(), a.size());  // no tick skipped: the whole recording, nothing more
  }
  std::printf("replay: %zu of %zu recorded commands reproduced exactly before the first skipped tick\n", k - 1, a.size() - 1);

  // A second estimator on the recorded encoder counts (estimator.encoder, as estimator.serial_board
  // but with the tick's dt instead of the board's clock): the same positions at every sample.
  const fs::path alt = out_dir("replay_hw_alt");
  fs::remove_all(alt);
  Process swap({kBin, "replay", rec.string(), kMotorPid, "--variant", "hw", "--replace", "driver", "--replace", "estimator",
                "--overlay",
                "{nodes: {estimator_alt: {plugin: estimator.encoder, params: {counts_per_rev: 4096, velocity_filter_hz: 200},"
                " inputs: {sensors: /motor/sensors}, outputs: {estimate: /motor/estimate_alt}}},"
                " processes: {rig: [driver, estimator, estimator_alt]}}",
                "--record", alt.string(), "--no-progress"});
  ASSERT_EQ(swap.wait_exit(30000), 0) << swap.err();
  const auto recorded = read_csv(rec / "motor.estimate.csv"), swapped = read_csv(alt / "motor.estimate_alt.csv");
  // The replay runs every tick; a tick the realtime loop skipped is in the replay only. So every
  // recorded sample has its replayed one at the same stamp, and maybe a few more are replayed.
  ASSERT_GE(swapped.rows.size(), recorded.rows.size());
  const int p = recorded.column("position.0");
  ASSERT_EQ(swapped.column("position.0"), p);
  std::map<long long, std::size_t> at;
  for (std::size_t i = 0; i < swapped.rows.size(); ++i) at[std::llround(swapped.rows[i][0] * 1e9)] = i;
  std::size_t moved = 0;
  for (std::size_t i = 0; i < recorded.rows.size(); ++i) {
    auto it = at.find(std::llround(recorded.rows[i][0] * 1e9));
    ASSERT_NE(it, at.end()) << "recorded row " << i << " has no replayed sample at its stamp";
    EXPECT_EQ(swapped.rows[it->second][static_cast<std::size_t>(p)], recorded.rows[i][static_cast<std::size_t>(p)])
        << "row " << i;
    moved += recorded.rows[i][static_cast<std::size_t>(p)] != 0 ? 1 : 0;
  }
  EXPECT_GT(moved, recorded.rows.size() / 2);  // the motor moved: the positions compared are not all 0
}

}  // namespace

