// Benchmark of the hardware path through `servoflow board-emu` (never run by ctest):
//   1. command-to-feedback round trip through the pty at 1 kHz: sync mode (one FEEDBACK per
//      COMMAND: the transport alone) and periodic 1 kHz FEEDBACK (what a control loop sees: the
//      first FEEDBACK that reflects a COMMAND), at 1 Mbaud (the line time dominates) and 4 Mbaud
//   2. the fraction of control deadlines met by graphs/examples/motor_pid.yaml --variant hw in
//      realtime mode against the emulator (both processes on this machine's cores).
// Run: build/bin/bench_board [seconds of realtime run, default 10]

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../hil/process.hpp"
#include "board/board_client.hpp"
#include "servoflow/runner.hpp"

namespace {

using servoflow::board::BoardClient;

struct Percentiles {
  double median = 0, p99 = 0, max = 0;
};

Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.median = v[v.size() / 2];
  p.p99 = v[static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1))];
  p.max = v.back();
  return p;
}

void sleep_until(std::int64_t t_ns) {
  timespec ts{static_cast<time_t>(t_ns / 1000000000LL), static_cast<long>(t_ns % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
}

bool start_emulator(servoflow::test::Process& emu, std::string& path) {
  if (!emu.wait_for_stdout_line(path, 10000)) {
    std::fprintf(stderr, "emulator did not start: %s\n", emu.err().c_str());
    return false;
  }
  return true;
}

// Commands at 1 kHz; for each, the time until the first FEEDBACK whose last_command_seq covers it.
std::vector<std::string> emu_args(bool fifo, std::vector<std::string> more) {
  std::vector<std::string> a = {SERVOFLOW_BINARY, "board-emu", "--motors", "1", "--quiet"};
  if (fifo) a.push_back("--fifo");
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

void set_fifo(bool on) {
  sched_param sp{};
  sp.sched_priority = on ? 80 : 0;
  if (sched_setscheduler(0, on ? SCHED_FIFO : SCHED_OTHER, &sp) != 0 && on) std::fprintf(stderr, "SCHED_FIFO refused\n");
}

bool round_trip(bool fifo, int baud, int feedback_hz, int samples, Percentiles& out, std::uint64_t& missed) {
  servoflow::test::Process emu(emu_args(fifo, {"--baud", std::to_string(baud)}));
  std::string path;
  if (!start_emulator(emu, path)) return false;
  BoardClient c(path, baud);
  servoflow::board::ConfigMsg cfg;
  cfg.channels = 1;
  cfg.feedback_hz = static_cast<std::uint16_t>(feedback_hz);
  cfg.watchdog_ms = 100;
  try {  // an exception must not skip ~Process (it kills the emulator)
    c.open();
    c.configure(cfg, 2.0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  std::vector<double> rtt_us;
  rtt_us.reserve(static_cast<std::size_t>(samples));
  missed = 0;
  std::int64_t next = BoardClient::monotonic_ns() + 1'000'000;
  std::int16_t duty = 0;
  for (int k = 0; k < samples + 200; ++k) {  // the first 200 warm up
    sleep_until(next);
    const std::int64_t sent = BoardClient::monotonic_ns();
    c.poll(sent);
    c.send_command(&duty, 1, sent);
    const std::uint32_t seq = c.last_command_seq();
    bool got = false;
    // Wait for the answer until just before the next period (a late one counts as missed).
    while (BoardClient::monotonic_ns() < next + 990'000) {
      c.wait_readable(1);
      const std::int64_t now = BoardClient::monotonic_ns();
      c.poll(now);
      if (c.has_feedback() && c.feedback().last_command_seq >= seq) {
        if (k >= 200) rtt_us.push_back((c.feedback_ns() - sent) * 1e-3);
        got = true;
        break;
      }
    }
    if (!got && k >= 200) ++missed;
    next += 1'000'000;
    while (next < BoardClient::monotonic_ns()) next += 1'000'000;
  }
  out = percentiles(rtt_us);
  emu.signal(SIGTERM);
  emu.wait_exit(5000);
  return true;
}

}  // namespace

int deadlines(bool fifo, double seconds) {
  std::printf("\n# 2. motor_pid.yaml --variant hw, realtime, %.0f s against the emulator%s\n", seconds,
              fifo ? ", both at SCHED_FIFO" : "");
  servoflow::test::Process emu(emu_args(fifo, {"--counts-per-rev", "4096"}));
  std::string path;
  if (!start_emulator(emu, path)) return 1;
  servoflow::RunOptions o;
  o.graph_file = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/examples/motor_pid.yaml";
  o.variants = {"hw"};
  o.sets = {"board.device=" + path};
  o.mode = "realtime";
  o.duration_s = seconds;
  o.domain = 159;
  o.progress = false;
  o.realtime_fifo = fifo;
  servoflow::RunReport r = servoflow::run_graph(o);
  std::printf("run: %s (exit %d), %.3f s wall\n", r.message.c_str(), r.exit_code, r.wall_s);
  for (const auto& g : r.groups) {
    const double met = g.ticks > 0 ? 1.0 - static_cast<double>(g.overruns) / static_cast<double>(g.ticks) : 0;
    std::printf("  %6.0f Hz: %lld ticks, %lld overruns -> %.4f %% of deadlines met; start jitter mean %.1f us, p99 %.1f us, "
                "max %.1f us\n",
                g.rate_hz, static_cast<long long>(g.ticks), static_cast<long long>(g.overruns), 100 * met, g.jitter_mean_us,
                g.jitter_p99_us, g.jitter_max_us);
  }
  emu.signal(SIGTERM);
  emu.wait_exit(5000);
  return r.exit_code;
}

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 10.0;
  std::printf("# 1. command -> feedback round trip through the pty, commands at 1 kHz, 5000 samples\n");
  std::printf("%-6s %-10s %-18s %10s %10s %10s %8s\n", "sched", "baud", "feedback", "median us", "p99 us", "max us",
              "missed");
  for (bool fifo : {false, true}) {
    set_fifo(fifo);
    for (int baud : {1000000, 4000000}) {
      for (int hz : {0, 1000}) {
        Percentiles p;
        std::uint64_t missed = 0;
        if (!round_trip(fifo, baud, hz, 5000, p, missed)) return 1;
        std::printf("%-6s %-10d %-18s %10.0f %10.0f %10.0f %8llu\n", fifo ? "fifo" : "normal", baud,
                    hz == 0 ? "one per command" : "periodic 1 kHz", p.median, p.p99, p.max,
                    static_cast<unsigned long long>(missed));
      }
    }
  }
  set_fifo(false);
  int rc = deadlines(false, seconds);
  return rc != 0 ? rc : deadlines(true, seconds);
}
