// Runtime benchmarks (issue 2): lockstep real-time factor of graphs/examples/motor_pid.yaml, the
// cost of one in-process hop through the executor, and one hop between two processes over the
// project's DDS transport. Prints medians and p99; asserts nothing.
//
//   build/bin/bench_runtime [--repeat N] [--only split|hop|hopx]

#include <sys/resource.h>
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

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <condition_variable>
#include <map>
#include <deque>
#include <mutex>

#include "security.hpp"
#include "servoflow/runner.hpp"
#include "servoflow_msgsPubSubTypes.h"
#include "transport.hpp"
#include "transport_qos.hpp"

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

long csw() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_nvcsw + u.ru_nivcsw;
}

double g_csw = 0;  // context switches per round trip of the last hop measured (ping process)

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

pid_t spawn_role(const std::string& role, int domain, int samples = 0, const std::string& extra = "-") {
  pid_t pid = fork();
  if (pid == 0) {
    std::string d = std::to_string(domain), n = std::to_string(samples);
    execl(g_self.c_str(), g_self.c_str(), "--role", role.c_str(), d.c_str(), n.c_str(), extra.c_str(),
          static_cast<char*>(nullptr));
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
[[noreturn]] void echo_main(int domain, int samples, const NetworkConfig& net = {}) {
  QosSpec q;
  {
    Transport t(domain, "bench-echo", false, net);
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

// The median hop in us (< 0 on failure).
double cross_process_hop(int domain, int samples, const std::string& security_dir, const char* label) {
  QosSpec q;
  NetworkConfig net;
  if (!security_dir.empty()) {
    net.security_dir = security_dir;
    net.identity = "ping";
  }
  pid_t echo = spawn_role(security_dir.empty() ? "echo" : "echo-secure", domain, samples, security_dir.empty() ? "-" : security_dir);
  Transport t(domain, "bench-ping", false, net);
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
  long c0 = csw();
  for (int i = 0; i < samples + 200; ++i) {
    s.seq = static_cast<std::uint64_t>(i + 1);
    auto t0 = Clock::now();
    out->write(s);
    while (true) {
      if (!in->wait(std::chrono::seconds(2))) {
        std::fprintf(stderr, "cross-process: no echo for sample %d\n", i);
        kill(echo, SIGKILL);
        waitpid(echo, nullptr, 0);
        return -1;
      }
      while (in->take_next(r))
        if (r.seq == s.seq) break;
      if (r.seq == s.seq) break;
    }
    double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2.0;
    if (i >= 200) hop_us.push_back(us);  // the first 200 warm up caches and history
  }
  g_csw = static_cast<double>(csw() - c0) / (samples + 200);
  waitpid(echo, nullptr, 0);
  std::printf("cross-process hop, %s (reliable, ping-pong / 2): median %.1f us, p99 %.1f us over %d samples\n", label,
              median(hop_us), percentile(hop_us, 0.99), samples);
  return median(hop_us);
}

// --- raw Fast DDS ping-pong with the transport's own QoS functions, no servoflow in between ----

namespace fdds = eprosima::fastdds::dds;
bool g_work = false;  // RawSide's listener also does what TypedReader's does per sample

// One side of the raw ping-pong: a participant with the transport's participant QoS, a writer
// and a reader with its writer/reader QoS. The listener queues the received sequence numbers and
// wakes the main thread (the structure of servoflow's hop: middleware thread -> executor), or,
// with `echo_in_listener`, writes the sample back from the middleware's thread (the fastest
// structure Fast DDS allows).
class RawSide : public fdds::DataReaderListener {
 public:
  RawSide(int domain, const std::string& name, const std::string& in, const std::string& out, bool echo_in_listener)
      : echo_in_listener_(echo_in_listener) {
    auto* f = fdds::DomainParticipantFactory::get_instance();
    p_ = f->create_participant(domain, participant_qos(name, false, {}));
    fdds::TypeSupport ts(new msg::ActuatorCommandPubSubType());
    ts.register_type(p_);
    auto* pub = p_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    auto* sub = p_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    QosSpec q;
    auto* tout = p_->create_topic(out, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    auto* tin = p_->create_topic(in, ts.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    w_ = pub->create_datawriter(tout, writer_qos(pub, q));
    r_ = sub->create_datareader(tin, reader_qos(sub, q), this, fdds::StatusMask::data_available());
    out_.value().assign(4, 0.0);
  }
  ~RawSide() override {
    r_->set_listener(nullptr);
    p_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }
  void on_data_available(fdds::DataReader* r) override {
    static thread_local msg::ActuatorCommand in;
    fdds::SampleInfo info;
    while (r->take_next_sample(&in, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      if (echo_in_listener_) {
        w_->write(&in);
        continue;
      }
      if (g_work) {
        Work e;
        e.slot.seq = in.header().seq();
        e.slot.stamp_ns = in.header().stamp_ns();
        e.pub = in.header().publish_ns();
        timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        e.rx = ts.tv_nsec;
        clock_gettime(CLOCK_MONOTONIC, &ts);
        e.rx_mono = ts.tv_nsec;
        std::snprintf(e.source, sizeof e.source, "%s", in.header().source().c_str());
        e.slot.value.value.resize(static_cast<int>(in.value().size()));
        for (std::size_t i = 0; i < in.value().size(); ++i) e.slot.value.value[static_cast<int>(i)] = in.value()[i];
        {
          std::lock_guard<std::mutex> lock(m_);
          wq_.push_back(e);
          if (wq_.size() > 1) wq_.pop_front();
          q_.push_back(in.header().seq());
        }
        cv_.notify_all();
        continue;
      }
      std::lock_guard<std::mutex> lock(m_);
      q_.push_back(in.header().seq());
      cv_.notify_one();
    }
  }
  bool matched() {
    fdds::PublicationMatchedStatus ps;
    fdds::SubscriptionMatchedStatus ss;
    w_->get_publication_matched_status(ps);
    r_->get_subscription_matched_status(ss);
    return ps.current_count > 0 && ss.current_count > 0;
  }
  void send(std::uint64_t seq) {
    out_.header().seq(seq);
    w_->write(&out_);
  }
  // The next received seq; 0 on timeout.
  std::uint64_t next(std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    if (!cv_.wait_for(lock, timeout, [&] { return !q_.empty(); })) return 0;
    std::uint64_t s = q_.front();
    q_.pop_front();
    return s;
  }

 private:
  bool echo_in_listener_;
  fdds::DomainParticipant* p_ = nullptr;
  fdds::DataWriter* w_ = nullptr;
  fdds::DataReader* r_ = nullptr;
  msg::ActuatorCommand out_;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::uint64_t> q_;
  struct Work {
    Slot<ActuatorCommand> slot;
    std::int64_t pub = 0, rx = 0, rx_mono = 0;
    char source[32] = {};
  };
  std::deque<Work> wq_;
};

[[noreturn]] void raw_echo_main(int domain, int samples, bool in_listener) {
  {
    RawSide side(domain, "bench-raw-echo", "sf/bench/ping", "sf/bench/pong", in_listener);
    if (in_listener) {
      pause();
    } else {
      for (int i = 0; i < samples + 400;) {
        std::uint64_t s = side.next(std::chrono::seconds(5));
        if (s == 0) break;
        side.send(s);
        ++i;
      }
    }
  }
  _exit(0);
}

double raw_hop(int domain, int samples, bool in_listener) {
  pid_t echo = spawn_role(in_listener ? "raw-echo-listener" : g_work ? "raw-echo-work" : "raw-echo", domain, samples);
  double result = -1;
  {
    RawSide side(domain, "bench-raw-ping", "sf/bench/pong", "sf/bench/ping", false);
    while (!side.matched()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    for (std::uint64_t s = 1000000; side.next(std::chrono::milliseconds(20)) == 0;) side.send(s);
    std::vector<double> hop_us;
    long c0 = csw();
    bool ok = true;
    for (int i = 0; i < samples + 200 && ok; ++i) {
      const std::uint64_t seq = static_cast<std::uint64_t>(i + 1);
      auto t0 = Clock::now();
      side.send(seq);
      std::uint64_t got = 0;
      while (ok && got != seq) ok = (got = side.next(std::chrono::seconds(2))) != 0;
      if (i >= 200) hop_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / 2.0);
    }
    g_csw = static_cast<double>(csw() - c0) / (samples + 200);
    if (ok) {
      result = median(hop_us);
      std::printf("raw Fast DDS hop, same QoS, %s (ping-pong / 2): median %.1f us, p99 %.1f us over %d samples\n",
                  in_listener ? "echo written from the listener" : "echo through a waiting thread", result,
                  percentile(hop_us, 0.99), samples);
    } else {
      std::fprintf(stderr, "raw hop: no echo\n");
    }
  }
  kill(echo, SIGTERM);
  waitpid(echo, nullptr, 0);
  return result;
}

// --only hopx: rounds of raw, servoflow, and raw with servoflow's listener work added (arrival
// times, writer's name, a queued Slot entry, notify after unlock), interleaved so that an order or
// load effect hits every variant; with the ping process's context switches per round trip.
void bench_hop_decompose(int rounds, int samples) {
  const int domain = 232;
  std::map<std::string, std::vector<double>> us, sw;
  for (int r = 0; r < rounds; ++r) {
    g_work = false;
    us["raw"].push_back(raw_hop(domain, samples, false)); sw["raw"].push_back(g_csw);
    us["sf"].push_back(cross_process_hop(domain, samples, "", "servoflow")); sw["sf"].push_back(g_csw);
    g_work = true;
    us["rawwork"].push_back(raw_hop(domain, samples, false)); sw["rawwork"].push_back(g_csw);
    g_work = false;
  }
  for (auto& [k, v] : us) std::printf("%-8s median of round medians %.1f us, ping-process context switches per round trip %.2f\n", k.c_str(), median(v), median(sw[k]));
}

// The project's hop beside raw Fast DDS in the same run, then the hop with DDS Security.
void bench_cross_process_hop(int samples) {
  const int domain = 232;
  double servoflow_hop = cross_process_hop(domain, samples, "", "servoflow transport");
  double raw_thread = raw_hop(domain, samples, false);
  double raw_listener = raw_hop(domain, samples, true);
  if (servoflow_hop > 0 && raw_thread > 0)
    std::printf("  ratio servoflow / raw (same thread structure): %.2f; / raw echo in listener: %.2f\n",
                servoflow_hop / raw_thread, servoflow_hop / raw_listener);
  fs::path sec = fs::temp_directory_path() / ("servoflow_bench_sec_" + std::to_string(getpid()));
  fs::remove_all(sec);
  write_credentials(sec.string(), "bench", {{"ping", {"sf/bench/ping"}, {"sf/bench/pong"}}, {"echo", {"sf/bench/pong"}, {"sf/bench/ping"}}},
                    -3600, 86400);
  double secured = cross_process_hop(domain, samples, sec.string(), "servoflow transport with DDS Security");
  if (secured > 0 && servoflow_hop > 0) std::printf("  ratio secured / unsecured: %.2f\n", secured / servoflow_hop);
  fs::remove_all(sec);
}

// motor_pid split into its two processes (this one runs control, a child runs rig), lockstep.
[[noreturn]] void rig_main(int domain, int cpu) {
  RunOptions o;
  o.cpu = cpu;
  o.graph_file = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";
  o.domain = domain;
  o.process = "rig";
  o.progress = false;
  RunReport r = run_graph(o);
  _exit(r.exit_code);
}

// With `cpu` >= 0 both processes are pinned to that CPU (run --cpu in lockstep).
void bench_split_lockstep(int repeat, int cpu) {
  const int domain = 232;
  std::vector<double> rtf;
  for (int i = 0; i < repeat; ++i) {
    pid_t rig = spawn_role("rig", domain, cpu);
    RunOptions o;
    o.cpu = cpu;
    o.graph_file = SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_pid.yaml";
    o.domain = domain;
    o.process = "control";
    o.progress = false;
    RunReport r = run_graph(o);
    int status = 0;
    waitpid(rig, &status, 0);
    if (r.exit_code != 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      std::fprintf(stderr, "split run failed: %s\n", r.message.c_str());
      return;
    }
    rtf.push_back(r.simulated_s / r.wall_s);
  }
  std::printf("motor_pid.yaml split into control and rig processes, lockstep, 10 s simulated, %s:\n"
              "  real-time factor median %.1fx (min %.1fx, max %.1fx) over %d runs\n",
              cpu < 0 ? "not pinned" : ("both pinned to CPU " + std::to_string(cpu)).c_str(), median(rtf), *std::min_element(rtf.begin(), rtf.end()), *std::max_element(rtf.begin(), rtf.end()), repeat);
}

}  // namespace

int main(int argc, char** argv) {
  g_self = fs::canonical("/proc/self/exe").string();
  if (argc == 6 && std::string(argv[1]) == "--role") {
    std::string role = argv[2];
    int domain = std::atoi(argv[3]), samples = std::atoi(argv[4]);
    if (role == "observer") observer_main(domain);
    if (role == "echo") echo_main(domain, samples);
    if (role == "echo-secure") echo_main(domain, samples, NetworkConfig{{}, argv[5], "echo"});
    if (role == "raw-echo") raw_echo_main(domain, samples, false);
    if (role == "raw-echo-listener") raw_echo_main(domain, samples, true);
    if (role == "raw-echo-work") {
      g_work = true;
      raw_echo_main(domain, samples, false);
    }
    if (role == "rig") rig_main(domain, samples);
    return 2;
  }
  std::string only;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--only") only = argv[i + 1];
  setvbuf(stdout, nullptr, _IOLBF, 0);
  int repeat = 7;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--repeat") repeat = std::atoi(argv[i + 1]);
  std::printf("servoflow runtime benchmarks (%u hardware threads)\n", std::thread::hardware_concurrency());
  // --only split|hop: just the multi-process figures (docs/benchmarks.md).
  if (only.empty()) {
    bench_rtf(repeat);
    bench_two_link(repeat);
    bench_in_process_hop(repeat);
  }
  if (only.empty() || only == "split") {
    bench_split_lockstep(std::min(repeat, 5), -1);
    bench_split_lockstep(std::min(repeat, 5), 1);
  }
  if (only.empty() || only == "hop") bench_cross_process_hop(10000);
  if (only == "hopx") bench_hop_decompose(3, 3000);
  return 0;
}
