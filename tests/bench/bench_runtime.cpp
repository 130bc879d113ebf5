// Runtime benchmarks (issue 2): lockstep real-time factor of graphs/examples/motor_pid.yaml, the
// cost of one in-process hop through the executor, and one hop between two processes over the
// project's DDS transport. Prints medians and p99; asserts nothing.
//
//   build/bin/bench_runtime [--repeat N]

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "servoflow/runner.hpp"
#include "transport.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using Clock = std::chrono::steady_clock;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

RunReport run_once(const std::string& graph, int domain, std::vector<std::string> sets = {}) {
  RunOptions o;
  o.graph_file = graph;
  o.domain = domain;
  o.progress = false;
  o.sets = std::move(sets);
  return run_graph(o);
}

// Children are fresh processes (this binary re-executed with a role): forking a process that
// already runs Fast DDS threads leaves the child with a half-copied middleware.
std::string g_self;

pid_t spawn_role(const std::string& role, int domain, int samples = 0) {
  pid_t pid = fork();
  if (pid == 0) {
    std::string d = std::to_string(domain), n = std::to_string(samples);
    execl(g_self.c_str(), g_self.c_str(), "--role", role.c_str(), d.c_str(), n.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// A DDS participant in another process that subscribes to every topic of motor_pid, so every
// write is serialised and delivered (the no-observer case skips serialisation).
[[noreturn]] void observer_main(int domain) {
  {
    Transport t(domain, "bench-observer");
    QosSpec q;
    std::vector<std::unique_ptr<TopicReader>> readers;
    readers.push_back(t.make_reader("/motor/reference", MessageType::joint_state, q));
    readers.push_back(t.make_reader("/motor/estimate", MessageType::joint_state, q));
    readers.push_back(t.make_reader("/motor/plant_state", MessageType::joint_state, q));
    readers.push_back(t.make_reader("/motor/command", MessageType::actuator_command, q));
    readers.push_back(t.make_reader("/motor/voltage", MessageType::actuator_command, q));
    readers.push_back(t.make_reader("/motor/sensors", MessageType::sensor_frame, q));
    pause();
  }
  _exit(0);
}

pid_t start_observer(int domain) {
  pid_t pid = spawn_role("observer", domain);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // discovery (a benchmark, not a test)
  return pid;
}

void bench_rtf(int repeat) {
  const std::string graph = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";
  for (bool observed : {false, true}) {
    int domain = observed ? 91 : 90;
    pid_t obs = observed ? start_observer(domain) : 0;
    // Observed runs are long (60 s simulated) so the ~50 ms before the observer matches the new
    // participant's writers do not count.
    std::vector<std::string> sets;
    if (observed) sets.push_back("clock.duration=60s");
    int runs = observed ? 3 : repeat;
    std::vector<double> rtf;
    for (int i = 0; i < runs; ++i) {
      RunReport r = run_once(graph, domain, sets);
      if (r.exit_code != 0) {
        std::fprintf(stderr, "run failed: %s\n", r.message.c_str());
        return;
      }
      rtf.push_back(r.simulated_s / r.wall_s);
    }
    if (obs) {
      kill(obs, SIGTERM);
      waitpid(obs, nullptr, 0);
    }
    std::printf("motor_pid.yaml lockstep, %s simulated, 1 kHz control, 10 kHz plant, %s:\n"
                "  real-time factor median %.0fx (min %.0fx, max %.0fx) over %d runs\n",
                observed ? "60 s" : "10 s",
                observed ? "a reliable DDS reader in another process on all 6 topics" : "no DDS reader attached",
                median(rtf), *std::min_element(rtf.begin(), rtf.end()), *std::max_element(rtf.begin(), rtf.end()), runs);
  }
}

// The two-link paper's graph: 2 s simulated, every block at 10 kHz, plant RK4 at 1e-5 s.
void bench_two_link(int repeat) {
  std::vector<double> rtf;
  for (int i = 0; i < repeat; ++i) {
    RunReport r = run_once(SERVOFLOW_SOURCE_DIR "/graphs/two_link/hybrid.yaml", 94);
    if (r.exit_code != 0) {
      std::fprintf(stderr, "run failed: %s\n", r.message.c_str());
      return;
    }
    rtf.push_back(r.simulated_s / r.wall_s);
  }
  std::printf("two_link/hybrid.yaml lockstep, 2 s simulated, 10 kHz blocks, plant RK4 at 1e-5 s:\n"
              "  real-time factor median %.1fx (min %.1fx, max %.1fx) over %d runs\n",
              median(rtf), *std::min_element(rtf.begin(), rtf.end()), *std::max_element(rtf.begin(), rtf.end()), repeat);
}

// In-process hop: a chain of N test.gain blocks; the extra time per instant per block is one
// executor hop (slot write, seq/stamp, DDS write gate, next block's read) plus a trivial step().
void bench_in_process_hop(int repeat) {
  fs::path dir = fs::temp_directory_path() / "servoflow_bench";
  fs::create_directories(dir);
  auto chain = [&](int n) {
    std::string g = "clock: {mode: lockstep, period: 1ms, duration: 100s}\nnodes:\n"
                    "  src: {plugin: test.source, outputs: {out: /c0}}\n";
    for (int i = 0; i < n; ++i)
      g += "  g" + std::to_string(i) + ": {plugin: test.gain, inputs: {in: /c" + std::to_string(i) + "}, outputs: {out: /c" +
           std::to_string(i + 1) + "}}\n";
    fs::path f = dir / ("chain" + std::to_string(n) + ".yaml");
    std::ofstream(f) << g;
    return f.string();
  };
  setenv("SERVOFLOW_PLUGIN_PATH", SERVOFLOW_TEST_PLUGIN_DIR, 1);
  std::string short_chain = chain(1), long_chain = chain(21);
  std::vector<double> per_hop;
  for (int i = 0; i < repeat; ++i) {
    RunReport a = run_once(short_chain, 92);
    RunReport b = run_once(long_chain, 92);
    double instants = a.simulated_s / 1e-3 + 1;
    per_hop.push_back((b.wall_s - a.wall_s) / instants / 20.0 * 1e9);
  }
  std::printf("in-process hop (executor, no DDS reader attached): median %.0f ns over %d paired runs of 100k instants\n",
              median(per_hop), repeat);
}

// Cross-process hop: ping-pong of an ActuatorCommand between two processes over the project's
// transport (reliable, keep-last, as the graph defaults); one hop = round trip / 2.
[[noreturn]] void echo_main(int domain, int samples) {
  QosSpec q;
  {
    Transport t(domain, "bench-echo");
    auto in = t.make_reader("/bench/ping", MessageType::actuator_command, q);
    auto out = t.make_writer("/bench/pong", MessageType::actuator_command, q, "echo", "1");
    Slot<ActuatorCommand> s;
    s.value.value.setZero(4);
    for (int i = 0; i < samples + 400;) {
      if (!in->wait(std::chrono::seconds(5))) break;
      while (in->take_next(s)) {
        out->write(s);
        ++i;
      }
    }
  }
  _exit(0);
}

void bench_cross_process_hop(int samples) {
  const int domain = 93;
  QosSpec q;
  pid_t echo = spawn_role("echo", domain, samples);
  Transport t(domain, "bench-ping");
  auto out = t.make_writer("/bench/ping", MessageType::actuator_command, q, "ping", "1");
  auto in = t.make_reader("/bench/pong", MessageType::actuator_command, q);
  while (out->matched_readers() < 1 || in->matched_writers() < 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  Slot<ActuatorCommand> s, r;
  s.value.value.setZero(4);
  r.value.value.setZero(4);
  // Both directions are matched only when the echo has answered once (volatile durability drops
  // what is sent before the reader on the other side has matched).
  for (s.seq = 1000000; !(in->wait(std::chrono::milliseconds(20)) && in->take_latest(r));) out->write(s);
  std::vector<double> hop_us;
  for (int i = 0; i < samples + 200; ++i) {
    s.seq = static_cast<std::uint64_t>(i + 1);
    auto t0 = Clock::now();
    out->write(s);
    while (true) {
      if (!in->wait(std::chrono::seconds(2))) {
        std::fprintf(stderr, "cross-process: no echo for sample %d\n", i);
        kill(echo, SIGKILL);
        waitpid(echo, nullptr, 0);
        return;
      }
      while (in->take_next(r))
        if (r.seq == s.seq) break;
      if (r.seq == s.seq) break;
    }
    double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2.0;
    if (i >= 200) hop_us.push_back(us);  // the first 200 warm up caches and history
  }
  waitpid(echo, nullptr, 0);
  std::printf("cross-process hop (DDS reliable, ping-pong / 2): median %.1f us, p99 %.1f us over %d samples\n",
              median(hop_us), percentile(hop_us, 0.99), samples);
}

}  // namespace

int main(int argc, char** argv) {
  g_self = fs::canonical("/proc/self/exe").string();
  if (argc == 5 && std::string(argv[1]) == "--role") {
    std::string role = argv[2];
    if (role == "observer") observer_main(std::atoi(argv[3]));
    if (role == "echo") echo_main(std::atoi(argv[3]), std::atoi(argv[4]));
    return 2;
  }
  setvbuf(stdout, nullptr, _IOLBF, 0);
  int repeat = 7;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--repeat") repeat = std::atoi(argv[i + 1]);
  std::printf("servoflow runtime benchmarks (%u hardware threads)\n", std::thread::hardware_concurrency());
  bench_rtf(repeat);
  bench_two_link(repeat);
  bench_in_process_hop(repeat);
  bench_cross_process_hop(10000);
  return 0;
}
