// Runs a built graph in this process: binds ports to slots and DDS topics, then steps the nodes
// in the global schedule, in lockstep (simulated time) or realtime (wall clock, absolute deadlines).

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>
#include <type_traits>

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include "graph_builder.hpp"
#include "node_logger.hpp"
#include "replay_feed.hpp"
#include "topic_sink.hpp"
#include "servoflow/runner.hpp"
#include "supervisor.hpp"
#include "transport.hpp"

namespace servoflow {

extern const char* const kGitRevision;  // build_info.cpp, generated
extern const char* const kVersion;

namespace {

std::string run_yaml_text(const BuiltGraph& g, const RunOptions& opt);  // below: run.yaml's content

std::atomic<int> g_signal{0};
extern "C" void on_stop_signal(int s) { g_signal.store(s); }

std::int64_t now_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t t) {
  timespec ts{static_cast<time_t>(t / 1000000000LL), static_cast<long>(t % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    if (g_signal.load()) return;
  }
}

// Type-erased operations on slots of each message type.
struct SlotOps {
  std::unique_ptr<SlotBase> (*make)(int size, int aux);
  void (*copy)(SlotBase& dst, const SlotBase& src);
  bool (*finite)(const SlotBase& s);
};

// Integer fields (encoder counts) are finite by construction.
template <class T> bool all_finite(const T& m) {
  bool ok = true;
  for_each_field(m, [&ok](const char*, const auto& v, FieldSize) {
    if constexpr (std::is_floating_point_v<typename std::decay_t<decltype(v)>::Scalar>) ok = ok && v.allFinite();
  });
  return ok;
}

template <class T> const SlotOps* ops_for() {
  static const SlotOps ops{
      [](int size, int aux) -> std::unique_ptr<SlotBase> {
        auto s = std::make_unique<Slot<T>>();
        resize_message(s->value, size, aux);
        return s;
      },
      [](SlotBase& dst, const SlotBase& src) {
        auto& d = static_cast<Slot<T>&>(dst);
        const auto& s = static_cast<const Slot<T>&>(src);
        d.value = s.value;
        d.seq = s.seq;
        d.stamp_ns = s.stamp_ns;
      },
      [](const SlotBase& s) { return all_finite(static_cast<const Slot<T>&>(s).value); }};
  return &ops;
}

const SlotOps* slot_ops(MessageType t) {
  return visit_message_type(t, [](auto tag) { return ops_for<typename decltype(tag)::type>(); });
}

// Realtime runs hand the samples of topics that no other process of the graph reads (so every
// reader there is an observer: servoflow echo, record, view) to a publishing thread, so the loop
// does not serialise and send them itself: with `record --all` on motor_pid that sending was most
// of what the observer cost the 10 kHz loop. One single-producer/single-consumer ring per topic
// (0.2 s of samples); the thread drains them every millisecond at normal priority, also when the
// loop runs SCHED_FIFO. A full ring drops the sample and counts it (reported at the end); with
// no reader matched nothing is copied at all.
class ObserverFeed {
 public:
  static constexpr int kObserverFeedNice = 10;
  ObserverFeed() = default;
  ObserverFeed(const ObserverFeed&) = delete;
  ObserverFeed& operator=(const ObserverFeed&) = delete;
  ~ObserverFeed() { stop(); }
  int add(TopicWriter* writer, const SlotOps* ops, const SlotBase& prototype, std::int64_t period_ns) {
    auto r = std::make_unique<Ring>();
    r->writer = writer;
    r->ops = ops;
    std::size_t n = static_cast<std::size_t>(std::clamp<std::int64_t>(200'000'000 / std::max<std::int64_t>(period_ns, 1), 64, 4096));
    for (std::size_t i = 0; i < n; ++i) {
      r->slots.push_back(copy_of(ops, prototype));
    }
    rings_.push_back(std::move(r));
    return static_cast<int>(rings_.size()) - 1;
  }
  // Before the loop applies SCHED_FIFO or CPU pinning, so the thread inherits neither.
  void start() {
    if (rings_.empty()) return;
    thread_ = std::thread([this] { drain_loop(); });
  }
  // Loop side: never blocks, never allocates.
  void push(int ring, const SlotBase& slot) {
    Ring& r = *rings_[static_cast<std::size_t>(ring)];
    if (!r.writer->has_readers()) return;
    const std::size_t head = r.head.load(std::memory_order_relaxed);
    if (head - r.tail.load(std::memory_order_acquire) == r.slots.size()) {
      ++r.dropped;
      return;
    }
    r.ops->copy(*r.slots[head % r.slots.size()], slot);
    r.head.store(head + 1, std::memory_order_release);
  }
  // Sends what is queued and ends the thread; then returns the drops per ring.
  void stop() {
    if (!thread_.joinable()) return;
    stop_.store(true);
    thread_.join();
    drain();
  }
  std::uint64_t dropped(int ring) const { return rings_[static_cast<std::size_t>(ring)]->dropped; }

 private:
  struct Ring {
    TopicWriter* writer = nullptr;
    const SlotOps* ops = nullptr;
    std::vector<std::unique_ptr<SlotBase>> slots;
    std::atomic<std::size_t> head{0}, tail{0};
    std::uint64_t dropped = 0;  // loop side only
  };
  static std::unique_ptr<SlotBase> copy_of(const SlotOps* ops, const SlotBase& prototype) {
    // A slot of the prototype's sizes: make() needs them, so copy into a fresh one of size 0 and
    // let the message's vectors take the prototype's sizes (this is before the loop).
    auto s = ops->make(0, 0);
    ops->copy(*s, prototype);
    return s;
  }
  void drain() {
    for (auto& r : rings_) {
      std::size_t tail = r->tail.load(std::memory_order_relaxed);
      const std::size_t head = r->head.load(std::memory_order_acquire);
      for (; tail != head; ++tail) r->writer->write(*r->slots[tail % r->slots.size()]);
      r->tail.store(tail, std::memory_order_release);
    }
  }
  void drain_loop() {
    // Below the loop's priority (Linux: nice is per thread), so that on a small machine the loop
    // preempts the sending rather than waiting for it.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kObserverFeedNice);
    while (!stop_.load()) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  std::vector<std::unique_ptr<Ring>> rings_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// Command line first, then the graph's keys; the identity is the process ("all": the whole graph).
NetworkConfig network_of(const GraphSpec& spec, const RunOptions& opt) {
  NetworkConfig n;
  n.discovery_servers = opt.discovery_servers.empty() ? spec.discovery_servers : opt.discovery_servers;
  n.security_dir = opt.security_dir.empty() ? spec.security_dir : opt.security_dir;
  n.identity = opt.process.empty() ? "all" : opt.process;
  n.defer_start = true;
  return n;
}

struct LocalTopic {
  std::string name;        // "" for an output the graph does not map
  const SlotOps* ops = nullptr;
  std::unique_ptr<SlotBase> slot;
  std::unique_ptr<TopicWriter> writer;  // this process writes it
  std::unique_ptr<TopicReader> reader;  // another process writes it
  int writer_node = -1;
  int record_stream = -1;
  int observer_ring = -1;  // >= 0: written through the ObserverFeed (realtime, no graph reader elsewhere)
  std::int64_t rx_mono_ns = 0;  // remote: when the sample now in `slot` arrived (CLOCK_MONOTONIC)
};

struct InputBinding {
  LocalTopic* topic = nullptr;
  std::unique_ptr<SlotBase> latch;  // blocks without direct feedthrough read a copy made at instant start
  const DeclaredPort* decl = nullptr;
};

// A driver's guards and the topics they read (any process; remote ones through a reader here).
struct GuardBinding {
  std::unique_ptr<DriverGuards> guards;
  LocalTopic* stall_measured = nullptr;
  LocalTopic* reference = nullptr;
  LocalTopic* follow_measured = nullptr;
};

struct OutputBinding {
  LocalTopic* topic = nullptr;
};

struct LocalNode {
  BuiltNode* node = nullptr;
  int index = 0;
  std::int64_t period_ns = 0;
  int group = 0;
  std::vector<InputBinding> inputs;
  std::vector<OutputBinding> outputs;
  StepContext ctx;
  bool activated = false;
  bool replayed = false;           // servoflow replay: not stepped, its outputs come from the recording
  // Realtime supervision of a driver (docs/safety.md).
  bool holding = false;            // on_stale: hold_safe, in its safe state until its inputs are fresh
  std::int64_t hold_since_ns = 0;  // run time when it went safe
  GuardBinding guard;
};

struct GroupAccumulator {
  std::int64_t period_ns = 0;
  std::int64_t ticks = 0, overruns = 0, skipped = 0;
  std::int64_t run_at = -1;  // realtime, after falling behind: the one tick of this group run now
  double sum_late = 0, max_late = 0;
  std::vector<float> late_us;  // preallocated, for the p99
};

class Executor {
 public:
  Executor(BuiltGraph& g, const RunOptions& opt, ReplayFeed* feed) : g_(g), opt_(opt), feed_(feed) {}

  RunReport run();

 private:
  void bind();
  bool start_barrier(std::string& error);
  void bind_guards(std::map<std::string, LocalTopic*>& by_name);
  bool fetch(InputBinding& in, const LocalNode& reader, std::int64_t t, bool strict, std::string& error);
  void publish(LocalNode& n, std::int64_t t);
  void send(LocalTopic& topic);
  void feed_recorded(LocalNode& n, std::int64_t t, bool final_stop);
  void safe_stop(std::int64_t t);
  void go_safe(LocalNode& n, std::int64_t t);
  bool stale_input(LocalNode& n, std::int64_t t, std::int64_t now, std::string& why, bool& writer_completed);
  WriterInfo writer_info(const LocalTopic& topic);
  bool on_gap(std::int64_t t, std::int64_t gap, std::int64_t skipped, std::string& error);
  bool supervise(LocalNode& n, std::int64_t t, std::int64_t now, std::string& error, bool& stop_ok);
  bool run_guards(LocalNode& n, std::int64_t t, std::string& error);
  bool run_instant(std::int64_t t, std::int64_t now, std::string& error, bool& stop_ok);
  // A node runs at t when t is one of its ticks and, after the loop fell behind, the latest due one.
  bool due(const LocalNode& n, std::int64_t t) const {
    return t % n.period_ns == 0 && (!gated_ || groups_[static_cast<std::size_t>(n.group)].run_at == t);
  }
  bool is_local(const BuiltNode& n) const { return opt_.process.empty() || n.process == opt_.process; }

  BuiltGraph& g_;
  const RunOptions& opt_;
  ReplayFeed* feed_ = nullptr;
  std::int64_t final_t_ = 0;  // the last instant of the run
  bool lockstep_ = true;
  bool multi_process_ = false;
  std::int64_t duration_ns_ = 0;
  std::unique_ptr<Transport> transport_;
  // Lockstep across processes: the start barrier's tokens; realtime, one process of several: how
  // each process ended. Made in bind(), before the participant is enabled, and kept for the whole
  // run: a process that passes the barrier first must not take its token off the domain before a
  // slower peer has heard it.
  std::unique_ptr<SyncChannel> sync_;
  std::unique_ptr<TopicSink> recorder_;
  std::vector<std::unique_ptr<LocalTopic>> topics_;
  ObserverFeed observer_feed_;  // after topics_: stopped before their writers go
  std::vector<LocalNode> order_;  // local nodes in schedule order
  std::vector<GroupAccumulator> groups_;
  bool gated_ = false;                 // this wake runs each group's latest due tick only
  std::string host_;
  std::int64_t wall_start_ = 0;
};

void Executor::bind() {
  const std::string participant = "servoflow/" + g_.spec.name + (opt_.process.empty() ? "" : "/" + opt_.process);
  int domain = opt_.domain >= 0 ? opt_.domain : g_.spec.domain;
  // Realtime, one process of several: discovery names the host of a writer that goes silent.
  if (opt_.dds)
    transport_ = std::make_unique<Transport>(domain, participant, !lockstep_ && !opt_.process.empty(),
                                             network_of(g_.spec, opt_));
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  host_ = host;

  std::set<std::string> record_only(opt_.record_topics.begin(), opt_.record_topics.end());
  if (!opt_.record_dir.empty()) {
    const RecordFormat format = parse_record_format(opt_.record_format);
    RecordingMetadata meta;
    if (format == RecordFormat::mcap)
      meta = {{"graph_file", opt_.graph_file}, {"command_line", opt_.command_line},
              {"git_revision", kGitRevision}, {"run.yaml", run_yaml_text(g_, opt_)}};
    recorder_ = make_topic_sink(format, opt_.record_dir, meta, !lockstep_);
  }

  std::map<std::string, LocalTopic*> by_name;
  for (const auto& t : g_.topics) {
    if (t.writer < 0) continue;
    const BuiltNode& writer = g_.nodes[static_cast<std::size_t>(t.writer)];
    bool local_writer = is_local(writer);
    bool local_reader = false, remote_reader = false;
    for (const auto& [ni, pi] : t.readers) {
      (void)pi;
      (is_local(g_.nodes[static_cast<std::size_t>(ni)]) ? local_reader : remote_reader) = true;
    }
    if (!local_writer && !local_reader) continue;
    auto lt = std::make_unique<LocalTopic>();
    lt->name = t.name;
    lt->ops = slot_ops(t.spec.type);
    lt->slot = lt->ops->make(t.spec.size, t.spec.aux_size);
    lt->writer_node = t.writer;
    QosSpec qos = g_.spec.default_qos;
    if (auto it = g_.spec.topic_qos.find(t.name); it != g_.spec.topic_qos.end()) qos = it->second;
    if (!lockstep_) {
      // Freshness across processes: a writer offers the tightest bound of its remote readers, a
      // reader asks for the tightest of its local ones (DDS matches offered <= requested).
      for (const auto& [ni, pi] : t.readers) {
        const BuiltNode& r = g_.nodes[static_cast<std::size_t>(ni)];
        const std::int64_t b = r.inputs[static_cast<std::size_t>(pi)].max_age_ns;
        const bool counts = local_writer ? !is_local(r) : is_local(r);
        if (b <= 0 || !counts) continue;
        qos.deadline_ns = qos.deadline_ns == 0 ? b : std::min(qos.deadline_ns, b);
      }
    }
    if (lockstep_ && (remote_reader || !local_writer)) {
      // Lockstep across processes: every sample must arrive, in order.
      qos.reliable = true;
      qos.keep_all = false;
      qos.depth = std::max(qos.depth, 1000);
    }
    if (local_writer) {
      // Half a second of samples kept for repairs to a reliable observer (e.g. servoflow record).
      std::int64_t period = writer.spec->period_ns;
      qos.writer_history = static_cast<int>(std::clamp<std::int64_t>(500'000'000 / std::max<std::int64_t>(period, 1), 256, 5000));
      if (transport_) lt->writer = transport_->make_writer(t.name, t.spec.type, qos, writer.spec->name, t.spec.unit);
      if (lt->writer && !lockstep_ && !remote_reader)
        lt->observer_ring = observer_feed_.add(lt->writer.get(), lt->ops, *lt->slot, period);
      if (recorder_ && (record_only.empty() || record_only.count(t.name)))
        lt->record_stream = recorder_->add_topic({t.name, t.spec.type, t.spec.size, t.spec.aux_size, writer.spec->name, t.spec.unit});
    } else {
      QosSpec rq = qos;
      if (lockstep_) rq.keep_all = true;  // our own queue: never drop in lockstep
      lt->reader = transport_->make_reader(t.name, t.spec.type, rq);
    }
    by_name[t.name] = lt.get();
    topics_.push_back(std::move(lt));
  }

  std::map<std::int64_t, int> group_of_period;
  for (int idx : g_.schedule) {
    BuiltNode& bn = g_.nodes[static_cast<std::size_t>(idx)];
    if (!is_local(bn)) continue;
    LocalNode ln;
    ln.node = &bn;
    ln.index = idx;
    ln.period_ns = bn.spec->period_ns;
    if (!group_of_period.count(ln.period_ns)) {
      group_of_period[ln.period_ns] = static_cast<int>(groups_.size());
      GroupAccumulator acc;
      acc.period_ns = ln.period_ns;
      groups_.push_back(acc);
    }
    ln.group = group_of_period[ln.period_ns];
    ln.ctx.dt = ln.period_ns * 1e-9;
    ln.replayed = feed_ && feed_->replaced(idx);
    ln.ctx.log = bn.logger.get();
    for (auto& in : bn.inputs) {
      InputBinding b;
      b.decl = &in;
      if (!in.topic.empty()) {
        b.topic = by_name.at(in.topic);
        if (!bn.feedthrough) {
          b.latch = b.topic->ops->make(in.spec.size, in.spec.aux_size);
          in.input->bind(b.latch.get());
        } else {
          in.input->bind(b.topic->slot.get());
        }
      }
      ln.inputs.push_back(std::move(b));
    }
    for (auto& out : bn.outputs) {
      OutputBinding b;
      if (!out.topic.empty()) {
        b.topic = by_name.at(out.topic);
      } else {
        auto lt = std::make_unique<LocalTopic>();
        lt->ops = slot_ops(out.spec.type);
        lt->slot = lt->ops->make(out.spec.size, out.spec.aux_size);
        b.topic = lt.get();
        topics_.push_back(std::move(lt));
      }
      out.output->bind(b.topic->slot.get());
      ln.outputs.push_back(b);
    }
    order_.push_back(std::move(ln));
  }
  bind_guards(by_name);
  multi_process_ = false;
  for (const auto& t : topics_)
    if (t->reader || (t->writer && [&] {
          const TopicInfo* info = g_.topic(t->name);
          for (const auto& [ni, pi] : info->readers)
            if (!is_local(g_.nodes[static_cast<std::size_t>(ni)])) return true;
          return false;
        }()))
      multi_process_ = true;
  if ((lockstep_ && multi_process_) || (!lockstep_ && !opt_.process.empty())) sync_ = transport_->make_sync(g_.spec.name);
  if (transport_) transport_->start();
}

// A driver's guards read its applied output and the JointState topics the graph names, written
// in this process or another (then through a reader of their own, latest sample).
void Executor::bind_guards(std::map<std::string, LocalTopic*>& by_name) {
  auto topic = [&](const std::string& name) -> LocalTopic* {
    if (auto it = by_name.find(name); it != by_name.end()) return it->second;
    const TopicInfo* info = g_.topic(name);
    auto lt = std::make_unique<LocalTopic>();
    lt->name = name;
    lt->ops = slot_ops(info->spec.type);
    lt->slot = lt->ops->make(info->spec.size, info->spec.aux_size);
    lt->writer_node = info->writer;
    QosSpec q = g_.spec.default_qos;
    q.reliable = false;  // the latest is all a guard needs
    q.keep_all = false;
    q.depth = 1;
    lt->reader = transport_->make_reader(name, info->spec.type, q);
    LocalTopic* raw = lt.get();
    by_name[name] = raw;
    topics_.push_back(std::move(lt));
    return raw;
  };
  for (auto& n : order_) {
    const GuardsSpec& gs = n.node->spec->guards;
    if (n.node->role != Role::driver || !gs.any() || n.outputs.empty() || n.replayed) continue;
    const int channels = n.node->outputs.front().spec.size;
    n.guard.guards = std::make_unique<DriverGuards>(gs, n.node->spec->name, channels, n.period_ns);
    if (gs.stall.on) n.guard.stall_measured = topic(gs.stall.measured);
    if (gs.following_error.on) {
      n.guard.reference = topic(gs.following_error.reference);
      n.guard.follow_measured = topic(gs.following_error.measured);
    }
  }
}

// Lockstep across processes: every process waits until its cross-process writers and readers are
// matched, announces itself, and starts when it has heard every process of the graph.
bool Executor::start_barrier(std::string& error) {
  SyncChannel* sync = sync_.get();
  std::set<std::string> expected;
  for (const auto& [proc, members] : g_.spec.processes) expected.insert(proc);
  const std::int64_t deadline = now_ns() + 30'000'000'000LL;
  bool announced = false;
  while (true) {
    if (g_signal.load()) {
      error = "interrupted while waiting for the other processes";
      return false;
    }
    bool matched = true;
    std::string waiting;
    for (const auto& t : topics_) {
      if (t->reader && t->reader->matched_writers() > 1) {
        error = "lockstep start: " + t->name + " has more than one writer on this DDS domain (a second run of this "
                "graph?); give each run its own --domain";
        return false;
      }
      if (t->reader && t->reader->matched_writers() < 1) {
        matched = false;
        waiting = "the writer of " + t->name;
      }
      if (t->writer) {
        std::set<std::string> procs;
        for (const auto& [ni, pi] : g_.topic(t->name)->readers) {
          (void)pi;
          const BuiltNode& r = g_.nodes[static_cast<std::size_t>(ni)];
          if (!is_local(r)) procs.insert(r.process);
        }
        if (t->writer->matched_readers() < static_cast<int>(procs.size())) {
          matched = false;
          waiting = "the readers of " + t->name;
        }
      }
    }
    if (matched && !announced) {
      sync->announce(opt_.process, 0);
      announced = true;
    }
    std::set<std::string> heard;
    for (const auto& [p, tick] : sync->heard()) heard.insert(p);
    heard.insert(opt_.process);
    if (announced && heard == expected) return true;
    if (now_ns() > deadline) {
      std::vector<std::string> missing;
      for (const auto& p : expected)
        if (!heard.count(p)) missing.push_back(p);
      error = "lockstep start: no answer after 30 s from process(es) " + join(missing) +
              (waiting.empty() ? "" : " (waiting for " + waiting + ")") +
              "; start each with `servoflow run GRAPH --process NAME` on the same domain";
      return false;
    }
    timespec ts{0, 2'000'000};
    nanosleep(&ts, nullptr);
  }
}

bool Executor::fetch(InputBinding& in, const LocalNode& reader, std::int64_t t, bool strict, std::string& error) {
  LocalTopic* topic = in.topic;
  if (!topic || !topic->reader) return true;
  if (!lockstep_) {
    SampleMeta meta;
    if (topic->reader->take_latest(*topic->slot, &meta)) topic->rx_mono_ns = meta.receive_mono_ns;
    return true;
  }
  // The sample this reader would see in a single process: every run of the writer at earlier
  // instants, plus this instant's if the writer comes first in the schedule.
  const BuiltNode& w = g_.nodes[static_cast<std::size_t>(topic->writer_node)];
  const std::int64_t pw = w.spec->period_ns;
  std::uint64_t want = t == 0 ? 0 : static_cast<std::uint64_t>((t - 1) / pw + 1);
  if (!strict && t % pw == 0 && w.order < reader.node->order) ++want;
  std::int64_t give_up = 0;
  while (topic->slot->seq < want) {
    if (topic->reader->take_next(*topic->slot)) continue;
    if (give_up == 0) give_up = now_ns() + 10'000'000'000LL;
    if (g_signal.load()) {
      error = "interrupted";
      return false;
    }
    if (now_ns() > give_up) {
      error = "lockstep: waited 10 s for sample " + std::to_string(want) + " of " + topic->name + " from node '" +
              w.spec->name + "' (process '" + w.process + "'); last received " + std::to_string(topic->slot->seq);
      return false;
    }
    if (topic->reader->matched_writers() > 1) {
      error = "lockstep: " + topic->name + " has more than one writer on this DDS domain (a second run of this "
              "graph?); give each run its own --domain";
      return false;
    }
    topic->reader->wait(std::chrono::milliseconds(100));
  }
  if (want > 0 && topic->slot->seq != want) {
    error = "lockstep: expected sample " + std::to_string(want) + " of " + topic->name + " from node '" + w.spec->name +
            "', received " + std::to_string(topic->slot->seq) + " (a second writer on this DDS domain? give each run "
            "its own --domain)";
    return false;
  }
  return true;
}

void Executor::publish(LocalNode& n, std::int64_t t) {
  for (auto& out : n.outputs) {
    out.topic->slot->seq += 1;
    out.topic->slot->stamp_ns = t;
    send(*out.topic);
  }
}

void Executor::send(LocalTopic& topic) {
  if (topic.observer_ring >= 0) observer_feed_.push(topic.observer_ring, *topic.slot);
  else if (topic.writer) topic.writer->write(*topic.slot);
  if (topic.record_stream >= 0) recorder_->append(topic.record_stream, *topic.slot);
}

// A replaced node's recorded samples at instant t, at any instant (a realtime run's drivers also
// publish between their ticks, going safe). At the run's last instant only the first one: the
// others are the drivers' safe-state samples, published by safe_stop (final_stop) after it.
void Executor::feed_recorded(LocalNode& n, std::int64_t t, bool final_stop) {
  for (std::size_t k = 0; k < n.outputs.size(); ++k) {
    ReplayFeed::Topic* fed = feed_->topic(n.index, k);
    if (!fed) continue;
    LocalTopic& topic = *n.outputs[k].topic;
    while (ReplayFeed::next_at(*fed, t, *topic.slot)) {
      send(topic);
      if (t == final_t_ && !final_stop) break;
    }
  }
}

void Executor::safe_stop(std::int64_t t) {
  for (auto& n : order_)
    if (n.replayed) feed_recorded(n, t, true);
  for (auto& n : order_) {
    if (n.node->role != Role::driver || !n.activated) continue;
    try {
      n.node->handle.block->safe_state();
    } catch (const std::exception& e) {
      spdlog::error("[{}] safe_state failed: {}", n.node->spec->name, e.what());
    }
    publish(n, t);
  }
  for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
    if (!it->activated) continue;
    try {
      it->node->handle.block->deactivate();
    } catch (const std::exception& e) {
      spdlog::error("[{}] deactivate failed: {}", it->node->spec->name, e.what());
    }
    it->activated = false;
  }
  if (recorder_) {
    recorder_->close();
    if (!recorder_->error().empty()) spdlog::error("recording incomplete: {}", recorder_->error());
  }
  observer_feed_.stop();
  for (auto& t : topics_)
    if (t->observer_ring >= 0 && observer_feed_.dropped(t->observer_ring) > 0)
      spdlog::warn("{}: observers missed {} samples (the publishing thread fell behind the loop)", t->name,
                   observer_feed_.dropped(t->observer_ring));
  // Other processes (lockstep peers, recorders) get the last samples before this participant goes.
  for (auto& t : topics_)
    if (t->writer && !t->writer->flush(std::chrono::milliseconds(2000)))
      spdlog::warn("{}: not every reader acknowledged the last samples within 2 s", t->name);
}

// Safe state of one driver now, published (its recording shows it, other processes see it).
void Executor::go_safe(LocalNode& n, std::int64_t t) {
  try {
    n.node->handle.block->safe_state();
  } catch (const std::exception& e) {
    spdlog::error("[{}] safe_state failed: {}", n.node->spec->name, e.what());
  }
  publish(n, t);
}

WriterInfo Executor::writer_info(const LocalTopic& topic) {
  WriterInfo w;
  const BuiltNode& wn = g_.nodes[static_cast<std::size_t>(topic.writer_node)];
  w.node = wn.spec->name;
  w.process = is_local(wn) ? "" : wn.process;
  w.host = host_;
  if (topic.reader) w.dds = transport_->writers_of(topic.name);
  return w;
}

// Judges a node's inputs (realtime): false = all fresh (or not yet heard from). On a stale one,
// `why` says which and why, and writer_completed tells whether its writer's process ended its
// run normally. Texts are built only when stale.
bool Executor::stale_input(LocalNode& n, std::int64_t t, std::int64_t now, std::string& why, bool& writer_completed) {
  for (auto& in : n.inputs) {
    const std::int64_t bound = in.decl->max_age_ns;
    if (bound <= 0 || !in.topic) continue;
    const SlotBase* slot = in.latch ? in.latch.get() : in.topic->slot.get();
    if (slot->seq == 0) continue;  // nothing heard yet: a driver outputs its safe zero anyway
    const bool remote = in.topic->reader != nullptr;
    if (remote && in.topic->rx_mono_ns == 0) continue;
    const std::int64_t age = remote ? now - in.topic->rx_mono_ns : t - slot->stamp_ns;
    if (age <= bound) continue;
    StaleFacts f;
    f.reader_node = n.node->spec->name;
    f.port = in.decl->spec.name;
    f.topic = in.topic->name;
    f.max_age_ns = bound;
    f.max_age_default = in.decl->max_age_default;
    f.remote = remote;
    f.seq = slot->seq;
    f.stamp_ns = slot->stamp_ns;
    f.age_ns = age;
    f.now_ns = t;
    f.writer = writer_info(*in.topic);
    if (remote) {
      f.heard_at_ns = in.topic->rx_mono_ns - wall_start_;
      const ReaderHealth h = in.topic->reader->health();
      f.alive_writers = h.alive_writers;
      f.not_alive_writers = h.not_alive_writers;
      f.matched_writers = h.matched_writers;
      f.deadlines_missed = h.deadline_missed;
      if (sync_ && !lockstep_)
        for (const auto& [proc, token] : sync_->heard()) {
          if (proc != f.writer.process) continue;
          if (token == kSyncCompleted) f.ended = "completed";
          if (token == kSyncFailed) f.ended = "ended with an error";
        }
    }
    writer_completed = f.ended == "completed";
    why = stale_message(f);
    return true;
  }
  return false;
}

// The loop-gap rule: after a stall longer than a driver's bound, whatever it would send was
// computed from data that old, however fresh the stamps in this process look.
bool Executor::on_gap(std::int64_t t, std::int64_t gap, std::int64_t skipped, std::string& error) {
  for (auto& n : order_) {
    const std::int64_t bound = n.node->min_max_age_ns;
    if (n.node->role != Role::driver || !n.activated || bound <= 0 || gap <= bound) continue;
    go_safe(n, t);
    GapFacts f;
    f.driver = n.node->spec->name;
    f.gap_ns = gap;
    f.skipped_ticks = skipped;
    f.base_period_ns = g_.base_period_ns;
    f.max_age_ns = bound;
    f.now_ns = t;
    f.host = host_;
    for (const auto& in : n.inputs)
      if (in.topic && in.decl->max_age_ns == bound) {
        f.port = in.decl->spec.name;
        f.topic = in.topic->name;
        f.writer_node = g_.nodes[static_cast<std::size_t>(in.topic->writer_node)].spec->name;
        break;
      }
    if (n.node->spec->on_stale == OnStale::fault) {
      error = "driver '" + f.driver + "' is in its safe state: " + gap_message(f);
      return false;
    }
    if (!n.holding) {
      n.holding = true;
      n.hold_since_ns = t;
      spdlog::warn("[{}] {}; held in its safe state (on_stale: hold_safe) until its inputs are fresh", f.driver,
                   gap_message(f));
    }
  }
  return true;
}

// Realtime, before a due node with bounded inputs steps: fresh -> step (a held driver resumes);
// stale -> a driver goes to its safe state and either stops the run (on_stale: fault, exit 1, or
// exit 0 when the silent writer's process completed its run) or is held (hold_safe); any other
// node stops the run.
bool Executor::supervise(LocalNode& n, std::int64_t t, std::int64_t now, std::string& error, bool& stop_ok) {
  std::string why;
  bool completed = false;
  const std::string& name = n.node->spec->name;
  if (!stale_input(n, t, now, why, completed)) {
    if (n.holding) {
      n.holding = false;
      spdlog::warn("[{}] inputs fresh again at t = {:.4f} s: resuming after {} in its safe state", name, t * 1e-9,
                   ms_text(t - n.hold_since_ns));
    }
    return true;
  }
  if (n.node->role != Role::driver) {
    error = "node '" + name + "': " + why;
    return false;
  }
  go_safe(n, t);
  if (n.node->spec->on_stale == OnStale::fault) {
    error = "driver '" + name + "' is in its safe state: " + why;
    stop_ok = completed;
    return false;
  }
  if (!n.holding) {
    n.holding = true;
    n.hold_since_ns = t;
    spdlog::warn("[{}] {}; held in its safe state (on_stale: hold_safe) until its inputs are fresh", name, why);
  }
  return false;
}

bool Executor::run_guards(LocalNode& n, std::int64_t t, std::string& error) {
  GuardBinding& gb = n.guard;
  if (!gb.guards) return true;
  auto state = [&](LocalTopic* topic) -> const JointState* {
    if (!topic) return nullptr;
    if (topic->reader) topic->reader->take_latest(*topic->slot);
    return topic->slot->seq > 0 ? &static_cast<const Slot<JointState>&>(*topic->slot).value : nullptr;
  };
  const auto& applied = static_cast<const Slot<ActuatorCommand>&>(*n.outputs.front().topic->slot).value;
  return gb.guards->update(t * 1e-9, applied, state(gb.stall_measured), state(gb.reference), state(gb.follow_measured), error);
}

// One instant of the schedule at run time t: phase 1 (blocks without direct feedthrough latch
// their inputs), phase 2 (every due node in order: supervision, step, publish, guards), the
// recorder's hand-over and the statistics. `now`: when the loop woke for it (realtime). false on
// a fault (error set; stop_ok when the run may still end with exit 0).
bool Executor::run_instant(std::int64_t t, std::int64_t now, std::string& error, bool& stop_ok) {
  // Phase 1: blocks without direct feedthrough see what was published before this instant.
  for (auto& n : order_) {
    if (!due(n, t) || n.node->feedthrough || n.replayed) continue;
    for (auto& in : n.inputs) {
      if (!in.topic) continue;
      if (!fetch(in, n, t, true, error)) return false;
      in.topic->ops->copy(*in.latch, *in.topic->slot);
    }
  }
  // Phase 2: every due node in schedule order.
  for (auto& n : order_) {
    if (n.replayed) {
      feed_recorded(n, t, false);
      continue;
    }
    if (!due(n, t)) continue;
    if (n.node->feedthrough)
      for (auto& in : n.inputs)
        if (!fetch(in, n, t, false, error)) return false;
    if (!lockstep_ && n.node->min_max_age_ns > 0 && !supervise(n, t, now, error, stop_ok)) {
      if (!error.empty()) return false;
      continue;  // held in its safe state this tick
    }
    if (n.node->role == Role::driver) {
      for (auto& in : n.inputs) {
        const SlotBase* s = in.latch ? in.latch.get() : (in.topic ? in.topic->slot.get() : nullptr);
        if (s && s->seq > 0 && !in.topic->ops->finite(*s)) {
          error = "NaN/Inf reached driver '" + n.node->spec->name + "' on input '" + in.decl->spec.name + "' (" +
                  in.topic->name + ")";
          return false;
        }
      }
    }
    n.ctx.t = t * 1e-9;
    Status st = Status::ok();
    try {
      st = n.node->handle.block->step(n.ctx);
    } catch (const std::exception& e) {
      error = "node '" + n.node->spec->name + "' threw from step(): " + e.what();
      return false;
    } catch (...) {
      error = "node '" + n.node->spec->name + "' threw from step()";
      return false;
    }
    if (!st.is_ok()) {
      error = "node '" + n.node->spec->name + "' faulted at t = " + std::to_string(t * 1e-9) + " s: " + st.message();
      return false;
    }
    publish(n, t);
    ++n.ctx.tick;
    if (!run_guards(n, t, error)) return false;
  }
  if (recorder_) recorder_->service();
  // Statistics per group that ran at this instant.
  const std::int64_t done = lockstep_ ? 0 : now_ns();
  for (auto& gacc : groups_) {
    if (t % gacc.period_ns != 0 || (gated_ && gacc.run_at != t)) continue;
    ++gacc.ticks;
    if (!lockstep_) {
      const double late_us = static_cast<double>(now - (wall_start_ + t)) * 1e-3;
      gacc.sum_late += late_us;
      gacc.max_late = std::max(gacc.max_late, late_us);
      if (gacc.late_us.size() < gacc.late_us.capacity()) gacc.late_us.push_back(static_cast<float>(late_us));
      if (done > wall_start_ + t + gacc.period_ns) ++gacc.overruns;
    }
  }
  return true;
}

RunReport Executor::run() {
  RunReport report;
  lockstep_ = g_.spec.clock.mode == ClockMode::lockstep;
  duration_ns_ = g_.spec.clock.duration_ns;
  bind();
  observer_feed_.start();
  // Only now, with the participant's threads already started: threads inherit the policy of the
  // thread that creates them, and Fast DDS threads at SCHED_FIFO (spinning on its shared-memory
  // locks) starved the DDS processes of other runs on the same host.
  // A normal thread's sleeps may end up to 50 us late by design (the default timer slack lets the
  // kernel batch wake-ups); at 10 kHz that is half a period, so realtime runs ask for 1 us.
  if (!lockstep_) prctl(PR_SET_TIMERSLACK, 1000UL, 0UL, 0UL, 0UL);
  if (opt_.realtime_fifo) {
    sched_param sp{};
    sp.sched_priority = 80;
    if (pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) != 0) spdlog::warn("SCHED_FIFO refused (needs CAP_SYS_NICE)");
  }
  if (opt_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(opt_.cpu, &set);
    if (pthread_setaffinity_np(pthread_self(), sizeof set, &set) != 0) spdlog::warn("cannot pin to CPU {}", opt_.cpu);
  }
  if (order_.empty()) {
    report.exit_code = kExitError;
    report.message = "process '" + opt_.process + "' has no nodes";
    return report;
  }

  std::string error;
  if (lockstep_ && multi_process_ && !start_barrier(error)) {
    report.exit_code = kExitError;
    report.message = error;
    if (recorder_) recorder_->close();
    return report;
  }

  for (auto& n : order_) {
    if (n.replayed) continue;  // never activated: no hardware of a replaced driver is opened
    try {
      n.node->handle.block->activate();
      n.activated = true;
    } catch (const std::exception& e) {
      report.exit_code = kExitError;
      report.message = "node '" + n.node->spec->name + "': activate failed: " + e.what();
      safe_stop(0);
      return report;
    }
  }

  const std::int64_t base = g_.base_period_ns;
  const std::int64_t instants = duration_ns_ / base;  // t = 0 .. duration inclusive
  final_t_ = instants * base;
  for (auto& gacc : groups_)
    gacc.late_us.reserve(static_cast<std::size_t>(std::min<std::int64_t>(instants / (gacc.period_ns / base) + 2, 10'000'000)));
  const bool show_progress = opt_.progress && isatty(STDERR_FILENO) && lockstep_;
  const std::int64_t wall_start = now_ns();
  wall_start_ = wall_start;
  // The start on CLOCK_MONOTONIC: run time t of this process = monotonic - start (a test or an
  // operator can relate a kill or a log line to the recording).
  spdlog::info("running '{}'{} in {} mode: {} nodes, {} s{}; t = 0 at monotonic {:.6f} s", g_.spec.name,
               opt_.process.empty() ? "" : " (process " + opt_.process + ")", lockstep_ ? "lockstep" : "realtime",
               order_.size(), duration_ns_ * 1e-9, recorder_ ? ", recording to " + recorder_->dir() : "",
               wall_start * 1e-9);
  std::int64_t next_progress = wall_start + 500'000'000;
  std::int64_t t = 0;
  std::int64_t last_t = 0;
  std::int64_t prev_wake = 0, longest_gap = 0;
  bool faulted = false, stop_ok = false;

  for (std::int64_t k = 0; k <= instants && !faulted;) {
    t = k * base;
    if (int s = g_signal.load()) {
      report.message = std::string("stopped by ") + (s == SIGINT ? "SIGINT" : "SIGTERM") + " at t = " +
                       std::to_string(t * 1e-9) + " s";
      report.interrupted = true;
      break;
    }
    std::int64_t now = 0, k_last = k;
    if (!lockstep_) {
      sleep_until_ns(wall_start + t);
      now = now_ns();
      k_last = std::clamp<std::int64_t>((now - wall_start) / base, k, instants);
      // Behind by a tick or more: each group runs only its latest due tick, never the missed ones
      // back to back (a burst on stale inputs); those are counted, and every group is back on
      // the clock.
      gated_ = k_last > k;
      for (auto& gacc : groups_) {
        const std::int64_t p = gacc.period_ns, first = (k * base + p - 1) / p * p, last = k_last * base / p * p;
        gacc.run_at = last >= first ? last : -1;
        if (last > first) gacc.skipped += (last - first) / p;
      }
      if (prev_wake > 0) longest_gap = std::max(longest_gap, now - prev_wake);
      if (prev_wake > 0 && !on_gap(k_last * base, now - prev_wake, k_last - k, error)) {
        faulted = true;
        last_t = k_last * base;
        break;
      }
      prev_wake = now;
    }
    for (std::int64_t j = k; j <= k_last && !faulted; ++j) {
      t = j * base;
      if (gated_ && std::none_of(groups_.begin(), groups_.end(), [&](const GroupAccumulator& g) { return g.run_at == t; }))
        continue;
      if (j > k) now = now_ns();
      if (!run_instant(t, now, error, stop_ok)) faulted = true;
      last_t = t;
    }
    k = k_last + 1;
    if (show_progress && (k & 1023) == 0) {
      std::int64_t w = now_ns();
      if (w > next_progress) {
        double sim = t * 1e-9, wall = (w - wall_start) * 1e-9;
        double rtf = sim / std::max(wall, 1e-9);
        double eta = (duration_ns_ - t) * 1e-9 / std::max(rtf, 1e-9);
        std::fprintf(stderr, "\r  t = %.2f / %.2f s   %.0fx real time   ETA %.1f s   ", sim, duration_ns_ * 1e-9, rtf, eta);
        next_progress = w + 500'000'000;
      }
    }
  }
  if (show_progress) std::fprintf(stderr, "\r%70s\r", "");
  report.wall_s = (now_ns() - wall_start) * 1e-9;
  report.simulated_s = last_t * 1e-9;
  report.longest_gap_ms = longest_gap * 1e-6;
  if (faulted) {
    report.exit_code = stop_ok ? kExitOk : kExitError;
    report.message = stop_ok ? "stopped at t = " + std::to_string(last_t * 1e-9) + " s: " + error : error;
    if (stop_ok) spdlog::info("{}; drivers to safe state", error);
    else spdlog::error("{}; drivers to safe state", error);
  }
  // Tell the other processes how this one ended before its writers go quiet.
  if (sync_ && !lockstep_) sync_->announce(opt_.process, faulted && !stop_ok ? kSyncFailed : kSyncCompleted);
  safe_stop(last_t);
  for (auto& gacc : groups_) {
    GroupStats s;
    s.rate_hz = 1e9 / static_cast<double>(gacc.period_ns);
    s.ticks = gacc.ticks;
    s.overruns = gacc.overruns;
    s.skipped = gacc.skipped;
    if (!lockstep_ && gacc.ticks > 0) {
      s.jitter_mean_us = gacc.sum_late / static_cast<double>(gacc.ticks);
      s.jitter_max_us = gacc.max_late;
      if (!gacc.late_us.empty()) {
        auto v = gacc.late_us;
        std::size_t i = static_cast<std::size_t>(0.99 * static_cast<double>(v.size() - 1));
        std::nth_element(v.begin(), v.begin() + static_cast<long>(i), v.end());
        s.jitter_p99_us = v[i];
      }
    }
    report.groups.push_back(s);
  }
  if (report.message.empty()) report.message = "completed";
  return report;
}

std::string run_yaml_text(const BuiltGraph& g, const RunOptions& opt) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "graph_file" << YAML::Value << opt.graph_file;
  out << YAML::Key << "command_line" << YAML::Value << opt.command_line;
  out << YAML::Key << "git_revision" << YAML::Value << kGitRevision;
  out << YAML::Key << "servoflow_version" << YAML::Value << kVersion;
  out << YAML::Key << "variants" << YAML::Value << YAML::Flow << opt.variants;
  out << YAML::Key << "sets" << YAML::Value << YAML::Flow << opt.sets;
  out << YAML::Key << "process" << YAML::Value << (opt.process.empty() ? std::string("all") : opt.process);
  out << YAML::Key << "resolved" << YAML::Value << g.spec.resolved;
  out << YAML::Key << "definitions" << YAML::Value << g.spec.definitions.root;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n" + opt.run_yaml_extra;
}

void write_run_yaml(const BuiltGraph& g, const RunOptions& opt) {
  std::ofstream f(opt.record_dir + "/run.yaml");
  f << run_yaml_text(g, opt);
}

}  // namespace

GraphSpec load_for_run(const GraphOptions& opt);

struct RunSession::Plugins {
  PluginRegistry registry;
};

RunSession::RunSession() : plugins_(std::make_unique<Plugins>()) {}
RunSession::~RunSession() = default;

RunReport run_graph(const RunOptions& opt) { return RunSession().run(opt); }

RunReport RunSession::run(const RunOptions& opt) {
  RunReport report;
  PluginRegistry& registry = plugins_->registry;
  BuiltGraph g;
  if (opt.domain != -1) {
    if (std::string e = check_domain_id(opt.domain); !e.empty()) {
      report.exit_code = kExitUsage;
      report.message = "--domain: " + e;
      return report;
    }
  }
  for (const auto& s : opt.discovery_servers) {
    try {
      parse_discovery_server(s);
    } catch (const std::invalid_argument& e) {
      report.exit_code = kExitUsage;
      report.message = std::string("--discovery-server: ") + e.what();
      return report;
    }
  }
  if (!opt.dds && !opt.process.empty()) {
    report.exit_code = kExitUsage;
    report.message = "--process " + opt.process + ": a run without DDS has no other processes to talk to";
    return report;
  }
  try {
    GraphSpec spec = load_for_run(opt);
    if (!opt.replay_recording.empty() && spec.clock.mode == ClockMode::realtime) spec.configured_realtime = opt.replay_nodes;
    if (!opt.mode.empty()) spec.clock.mode = opt.mode == "realtime" ? ClockMode::realtime : ClockMode::lockstep;
    if (opt.duration_s >= 0) spec.clock.duration_ns = static_cast<std::int64_t>(std::llround(opt.duration_s * 1e9));
    if (!opt.process.empty()) {
      std::vector<std::string> names;
      bool found = false;
      for (const auto& [p, m] : spec.processes) {
        names.push_back(p);
        found = found || p == opt.process;
      }
      if (!found) {
        report.exit_code = kExitUsage;
        report.message = "--process " + opt.process + ": " + valid_list(opt.process, names);
        return report;
      }
    }
    g = build_graph(std::move(spec), registry);
  } catch (const GraphError& e) {
    report.exit_code = kExitError;
    report.message = e.what();
    return report;
  }
  std::unique_ptr<ReplayFeed> feed;
  if (!opt.replay_recording.empty()) {
    if (!opt.process.empty() || g.spec.clock.mode != ClockMode::lockstep) {
      report.exit_code = kExitUsage;
      report.message = "replay runs the whole graph in lockstep (no --process, no realtime)";
      return report;
    }
    try {
      std::vector<std::string> notes;
      feed = ReplayFeed::load(g, opt, notes);
      for (const auto& n : notes) spdlog::info("replay: {}", n);
    } catch (const std::exception& e) {
      report.exit_code = kExitError;
      report.message = std::string("replay: ") + e.what();
      return report;
    }
  }
  if (!opt.record_dir.empty()) {
    try {
      parse_record_format(opt.record_format);
    } catch (const std::invalid_argument& e) {
      report.exit_code = kExitUsage;
      report.message = e.what();
      return report;
    }
    try {
      std::filesystem::create_directories(opt.record_dir);
      write_run_yaml(g, opt);
    } catch (const std::exception& e) {
      report.exit_code = kExitError;
      report.message = std::string("cannot write the recording: ") + e.what();
      return report;
    }
  }
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  if (opt.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) spdlog::warn("mlockall failed (needs CAP_IPC_LOCK)");
  // Lockstep: the whole process on one CPU, its DDS threads too (they inherit the mask). Two
  // processes of a graph on one host then hand samples over without waking another CPU, the
  // most expensive step of a hop on a VM (docs/benchmarks.md).
  cpu_set_t saved_mask;
  CPU_ZERO(&saved_mask);
  const bool pin_process = opt.cpu >= 0 && g.spec.clock.mode == ClockMode::lockstep &&
                           sched_getaffinity(0, sizeof saved_mask, &saved_mask) == 0;
  if (pin_process) {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(opt.cpu, &one);
    if (sched_setaffinity(0, sizeof one, &one) != 0) spdlog::warn("cannot pin to CPU {}", opt.cpu);
  }
  // SCHED_FIFO and pinning are applied by the executor after the DDS participant exists, so that
  // only the executor thread gets them (see Executor::run).
  try {
    Executor ex(g, opt, feed.get());
    report = ex.run();
  } catch (const std::exception& e) {
    report.exit_code = kExitError;
    report.message = e.what();
  }
  if (opt.realtime_fifo) {
    sched_param sp{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);  // the caller's thread gets its policy back
  }
  if (pin_process) sched_setaffinity(0, sizeof saved_mask, &saved_mask);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return report;
}

}  // namespace servoflow
