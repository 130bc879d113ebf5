// topics, echo, hz, record: DDS-side observers of a running graph. They use best-effort readers
// (echo, hz, topics: never slow a reliable writer down with acknowledgements) or reliable keep-all
// readers (record: every sample, drops detected from sequence gaps).

#include "servoflow/monitor.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "diagnostics.hpp"
#include "monitor_internal.hpp"
#include "recorder.hpp"
#include "servoflow/runner.hpp"
#include "transport.hpp"

namespace servoflow {

namespace monitor {

namespace {
std::atomic<int> g_stop{0};
extern "C" void on_monitor_signal(int s) { g_stop.store(s); }
}  // namespace

struct SignalScope::Saved {
  struct sigaction old_int {}, old_term {};
};

SignalScope::SignalScope() : saved_(std::make_unique<Saved>()) {
  g_stop.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_monitor_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &saved_->old_int);
  sigaction(SIGTERM, &sa, &saved_->old_term);
}

SignalScope::~SignalScope() {
  sigaction(SIGINT, &saved_->old_int, nullptr);
  sigaction(SIGTERM, &saved_->old_term, nullptr);
}

bool stop_requested() { return g_stop.load() != 0; }

void yield_cpu_to_graph(int nice) {
  errno = 0;
  int now = getpriority(PRIO_PROCESS, 0);
  if (errno == 0 && now < nice) setpriority(PRIO_PROCESS, 0, nice);
}

std::unique_ptr<SlotBase> make_slot(MessageType t) {
  return visit_message_type(t, [](auto tag) -> std::unique_ptr<SlotBase> {
    return std::make_unique<Slot<typename decltype(tag)::type>>();
  });
}

// The first channel-sized and the first auxiliary field give the port's sizes.
void sizes_of(MessageType t, const SlotBase& s, int& size, int& aux) {
  size = -1;
  aux = -1;
  visit_message_type(t, [&](auto tag) {
    using T = typename decltype(tag)::type;
    for_each_field(static_cast<const Slot<T>&>(s).value, [&](const char*, const auto& v, FieldSize kind) {
      int& n = kind == FieldSize::aux ? aux : size;
      if (n < 0) n = static_cast<int>(v.size());
    });
  });
  if (aux < 0) aux = 0;
}

NetworkConfig observer_network(const MonitorOptions& opt) {
  NetworkConfig n;
  n.discovery_servers = opt.discovery_servers;
  n.security_dir = opt.security_dir;
  n.identity = "observer";
  return n;
}

QosSpec observer_qos() {
  QosSpec q;
  q.reliable = false;
  q.depth = 1000;
  return q;
}

void json_string(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}


}  // namespace monitor

namespace {

using monitor::make_slot;
using monitor::observer_qos;
using monitor::SignalScope;
using monitor::sizes_of;

bool stopping() { return monitor::stop_requested(); }

// Waits for the writer of `topic` and returns its message type; prints an error and returns
// false when none shows up (listing the topics that do exist).
bool find_topic_type(Transport& t, const std::string& topic, double wait_s, MessageType& type) {
  const std::string dds = Transport::dds_topic_name(topic);
  auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(wait_s);
  std::set<std::string> seen;
  while (!stopping()) {
    for (const auto& e : t.discovered()) {
      if (!e.writer) continue;
      std::string g = Transport::graph_topic_name(e.topic);
      if (!g.empty()) seen.insert(g);
      if (e.topic == dds) {
        if (!Transport::message_type_of(e.type, type)) {
          std::fprintf(stderr, "error: %s has type %s, which is not a servoflow message type\n", topic.c_str(),
                       e.type.c_str());
          return false;
        }
        return true;
      }
    }
    if (std::chrono::steady_clock::now() > until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::vector<std::string> names(seen.begin(), seen.end());
  std::fprintf(stderr, "error: no writer of %s found on this domain within %.1f s; %s\n", topic.c_str(), wait_s,
               valid_list(topic, names).c_str());
  return false;
}

}  // namespace

int print_topics(const MonitorOptions& opt, double measure_s) {
  monitor::yield_cpu_to_graph(opt.nice);
  SignalScope signals;
  Transport t(opt.domain, "servoflow/monitor/topics", true, monitor::observer_network(opt));
  std::this_thread::sleep_for(std::chrono::duration<double>(opt.discovery_s));
  auto endpoints = t.discovered();
  struct Row {
    std::string type;
    std::set<std::string> writers, readers;
    std::unique_ptr<TopicReader> reader;
    std::unique_ptr<SlotBase> slot;
    long samples = 0;
  };
  std::map<std::string, Row> rows;
  for (const auto& e : endpoints) {
    std::string g = Transport::graph_topic_name(e.topic);
    if (g.empty() || e.participant == "servoflow/monitor/topics") continue;
    Row& r = rows[g];
    r.type = e.type;
    std::string who = (e.participant.empty() ? e.guid : e.participant) + (e.host.empty() ? "" : "@" + e.host);
    (e.writer ? r.writers : r.readers).insert(who);
  }
  for (auto& [name, r] : rows) {
    MessageType mt;
    if (r.writers.empty() || !Transport::message_type_of(r.type, mt)) continue;
    r.reader = t.make_reader(name, mt, observer_qos());
    r.slot = make_slot(mt);
  }
  auto start = std::chrono::steady_clock::now();
  auto until = start + std::chrono::duration<double>(measure_s);
  while (std::chrono::steady_clock::now() < until && !stopping()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    for (auto& [name, r] : rows)
      if (r.reader)
        while (r.reader->take_next(*r.slot)) ++r.samples;
  }
  double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (rows.empty()) {
    std::printf("no servoflow topics on domain %d\n", opt.domain);
    return kExitOk;
  }
  std::printf("%-32s %-34s %10s  %s\n", "topic", "type", "rate", "writers -> readers");
  for (const auto& [name, r] : rows) {
    char rate[32];
    if (r.reader) std::snprintf(rate, sizeof rate, "%.1f Hz", r.samples / std::max(elapsed, 1e-9));
    else std::snprintf(rate, sizeof rate, "-");
    std::vector<std::string> w(r.writers.begin(), r.writers.end()), rd(r.readers.begin(), r.readers.end());
    std::printf("%-32s %-34s %10s  %s -> %s\n", name.c_str(), r.type.c_str(), rate, join(w).c_str(),
                rd.empty() ? "(none)" : join(rd).c_str());
  }
  return kExitOk;
}

int echo_topic(const EchoOptions& opt) {
  monitor::yield_cpu_to_graph(opt.nice);
  SignalScope signals;
  Transport t(opt.domain, "servoflow/monitor/echo", true, monitor::observer_network(opt));
  MessageType type;
  if (!find_topic_type(t, opt.topic, std::max(opt.discovery_s, 5.0), type)) return kExitError;
  auto reader = t.make_reader(opt.topic, type, observer_qos());
  auto slot = make_slot(type);
  std::vector<std::string> names;
  std::vector<double> values;
  int field_index = -1;
  long printed = 0;
  SampleMeta meta;
  std::string line;
  while (!stopping() && (opt.count < 0 || printed < opt.count)) {
    if (!reader->wait(std::chrono::milliseconds(200))) continue;
    while (reader->take_next(*slot, &meta) && (opt.count < 0 || printed < opt.count)) {
      if (names.empty()) {
        int size = 0, aux = 0;
        sizes_of(type, *slot, size, aux);
        field_names(type, size, aux, names);
        if (!opt.field.empty()) {
          auto it = std::find(names.begin(), names.end(), opt.field);
          if (it == names.end()) {
            std::fprintf(stderr, "error: %s has no field '%s'; %s\n", opt.topic.c_str(), opt.field.c_str(),
                         valid_list(opt.field, names).c_str());
            return kExitUsage;
          }
          field_index = static_cast<int>(it - names.begin());
        }
      }
      field_values(type, *slot, values);
      char head[96];
      std::snprintf(head, sizeof head, "%lld.%09lld", static_cast<long long>(slot->stamp_ns / 1000000000),
                    static_cast<long long>(slot->stamp_ns % 1000000000));
      line.clear();
      if (field_index >= 0) {
        line = std::string(head) + " ";
        append_number(line, values[static_cast<std::size_t>(field_index)]);
      } else if (opt.json) {
        line = "{\"topic\":\"" + opt.topic + "\",\"t\":" + head + ",\"seq\":" + std::to_string(slot->seq) +
               ",\"source\":\"" + meta.source + "\"";
        for (std::size_t i = 0; i < names.size(); ++i) {
          line += ",\"" + names[i] + "\":";
          append_number(line, values[i]);
        }
        line += "}";
      } else {
        line = "--- " + opt.topic + "  t: " + head + "  seq: " + std::to_string(slot->seq) + "  source: " + meta.source;
        std::string group;
        for (std::size_t i = 0; i < names.size(); ++i) {
          std::string g = names[i].substr(0, names[i].find('.'));
          if (g != group) {
            line += (group.empty() ? "\n" : "]\n") + g + ": [";
            group = g;
          } else {
            line += ", ";
          }
          append_number(line, values[i]);
        }
        if (!group.empty()) line += "]";
      }
      std::puts(line.c_str());
      ++printed;
    }
    std::fflush(stdout);
  }
  return kExitOk;
}

int hz_topic(const HzOptions& opt) {
  monitor::yield_cpu_to_graph(opt.nice);
  SignalScope signals;
  Transport t(opt.domain, "servoflow/monitor/hz", true, monitor::observer_network(opt));
  MessageType type;
  if (!find_topic_type(t, opt.topic, std::max(opt.discovery_s, 5.0), type)) return kExitError;
  auto reader = t.make_reader(opt.topic, type, observer_qos());
  auto slot = make_slot(type);
  SampleMeta meta;
  std::vector<double> periods, latencies;
  std::int64_t last_receive = 0;
  std::uint64_t last_seq = 0, gaps = 0;
  auto window_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.window_s);
  while (!stopping()) {
    reader->wait(std::chrono::milliseconds(50));
    while (reader->take_next(*slot, &meta)) {
      if (last_receive) periods.push_back((meta.receive_ns - last_receive) * 1e-9);
      if (last_seq && slot->seq > last_seq + 1) gaps += slot->seq - last_seq - 1;
      last_receive = meta.receive_ns;
      last_seq = slot->seq;
      latencies.push_back((meta.receive_ns - meta.publish_ns) * 1e-6);
    }
    if (std::chrono::steady_clock::now() < window_end) continue;
    if (periods.empty()) {
      std::printf("%s: no samples in %.1f s\n", opt.topic.c_str(), opt.window_s);
    } else {
      double sum = 0, sq = 0, mx = 0;
      for (double p : periods) {
        sum += p;
        sq += p * p;
        mx = std::max(mx, p);
      }
      double mean = sum / periods.size();
      double jitter = std::sqrt(std::max(0.0, sq / periods.size() - mean * mean));
      std::sort(latencies.begin(), latencies.end());
      std::printf("%s: rate %.2f Hz  period mean %.3f ms max %.3f ms  jitter (std) %.3f ms  latency median %.3f ms p99 "
                  "%.3f ms  missed %llu  (%zu samples)\n",
                  opt.topic.c_str(), 1.0 / mean, mean * 1e3, mx * 1e3, jitter * 1e3, latencies[latencies.size() / 2],
                  latencies[static_cast<std::size_t>(0.99 * (latencies.size() - 1))],
                  static_cast<unsigned long long>(gaps), periods.size() + 1);
    }
    std::fflush(stdout);
    if (!opt.repeat) break;
    periods.clear();
    latencies.clear();
    gaps = 0;
    window_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.window_s);
  }
  return kExitOk;
}

int record_topics(const RecordOptions& opt) {
  monitor::yield_cpu_to_graph(opt.nice);
  SignalScope signals;
  Transport t(opt.domain, "servoflow/monitor/record", true, monitor::observer_network(opt));
  std::vector<std::string> topics = opt.topics;
  if (opt.all) {
    std::this_thread::sleep_for(std::chrono::duration<double>(opt.discovery_s));
    std::set<std::string> found;
    MessageType mt;
    for (const auto& e : t.discovered())
      if (e.writer && !Transport::graph_topic_name(e.topic).empty() && Transport::message_type_of(e.type, mt))
        found.insert(Transport::graph_topic_name(e.topic));
    topics.assign(found.begin(), found.end());
    if (topics.empty()) {
      std::fprintf(stderr, "error: no servoflow topic has a writer on domain %d\n", opt.domain);
      return kExitError;
    }
  }
  struct Stream {
    std::string topic;
    MessageType type;
    std::unique_ptr<TopicReader> reader;
    std::unique_ptr<SlotBase> slot;
    int recorder_stream = -1;
    std::uint64_t last_seq = 0, samples = 0, missed = 0;
  };
  std::vector<Stream> streams;
  QosSpec q;  // reliable; keep-all in our own queue: nothing dropped while we keep up
  q.reliable = true;
  q.keep_all = true;
  for (const auto& topic : topics) {
    Stream s;
    s.topic = topic;
    if (!find_topic_type(t, topic, std::max(opt.discovery_s, 5.0), s.type)) return kExitError;
    s.reader = t.make_reader(topic, s.type, q);
    s.slot = make_slot(s.type);
    streams.push_back(std::move(s));
  }
  RecordFormat format;
  try {
    format = parse_record_format(opt.format);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: --format: %s\n", e.what());
    return kExitUsage;
  }
  std::unique_ptr<TopicSink> sink = make_topic_sink(
      format, opt.out_dir, {{"command_line", opt.command_line}, {"domain", std::to_string(opt.domain)}});
  TopicSink& recorder = *sink;
  {
    std::ofstream f(opt.out_dir + "/record.yaml");
    f << "command_line: \"" << opt.command_line << "\"\ndomain: " << opt.domain << "\ntopics:\n";
    for (const auto& s : streams) f << "  - " << s.topic << "\n";
  }
  std::fprintf(stderr, "recording %zu topic(s) to %s (Ctrl-C to stop)\n", streams.size(), opt.out_dir.c_str());
  auto until = opt.duration_s < 0 ? std::chrono::steady_clock::time_point::max()
                                  : std::chrono::steady_clock::now() + std::chrono::duration<double>(opt.duration_s);
  while (!stopping() && std::chrono::steady_clock::now() < until) {
    bool any = false;
    for (auto& s : streams) {
      while (s.reader->take_next(*s.slot)) {
        any = true;
        if (s.recorder_stream < 0) {
          int size = 0, aux = 0;
          sizes_of(s.type, *s.slot, size, aux);
          s.recorder_stream = recorder.add_topic({s.topic, s.type, size, aux, "", ""});
        }
        if (s.last_seq && s.slot->seq > s.last_seq + 1) s.missed += s.slot->seq - s.last_seq - 1;
        s.last_seq = s.slot->seq;
        ++s.samples;
        recorder.append(s.recorder_stream, *s.slot);
      }
    }
    recorder.service();
    if (!any) streams.front().reader->wait(std::chrono::milliseconds(5));
  }
  recorder.close();
  if (!recorder.error().empty()) std::fprintf(stderr, "error: recording: %s\n", recorder.error().c_str());
  int rc = kExitOk;
  for (const auto& s : streams) {
    std::fprintf(stderr, "  %-32s %8llu samples%s\n", s.topic.c_str(), static_cast<unsigned long long>(s.samples),
                 s.missed ? (", " + std::to_string(s.missed) + " MISSED (sequence gaps)").c_str() : "");
    if (s.missed) rc = kExitError;
  }
  return rc;
}

}  // namespace servoflow
