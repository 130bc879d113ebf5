// servoflow view: a web page on this machine that shows the graphs on a DDS domain and plots
// chosen topics live.
//
// Threads and who waits for whom:
// - DDS listener threads: TopicReader (transport.cpp) copies each sample into its own bounded
//   queue under its own mutex and returns; nothing here ever runs in, or locks against, them
//   beyond that queue's pop.
// - The drain thread (one): every kDrainPeriod it empties the readers' queues into a local
//   batch and then, under mutex_, into one bounded ring per topic; it measures rates, and every
//   kDiscoveryPeriod (or when a page asks for a new topic) it rescans discovery and creates or
//   deletes best-effort readers.
// - HTTP worker threads (cpp-httplib's pool): read the rings under mutex_ and answer JSON. A
//   slow browser only slows its own requests; it holds the drain thread back for at most one
//   pass over the rings it asked for (microseconds), never the DDS threads.
//
// Which topics are read (--watch): every topic a page plots, continuously; the others either
// 1 s out of every 10 s ("survey", the default: rates, writer node names and liveness for the
// whole table at a tenth of the cost), always ("all"), or never ("plotted"). Reading a topic
// is not free for the graph: its writer serialises and sends every sample once a reader is
// matched (with none, it skips that work).
//
// Transport to the browser: polling JSON with a cursor (GET /api/data?since=N). The page asks
// for the next batch only after it has drawn the previous one, so a slow or hidden tab throttles
// itself and nothing queues up on the server; the server keeps no per-client state (the cursor
// is the client's); any number of tabs or curl can read the same rings; and the page caps itself
// at 20 updates/s. Server-Sent Events would save a request per update but tie one of the pool's
// eight threads to each open tab and need pacing and back-pressure per connection on the server.
// An optional long poll (wait_ms) answers as soon as new data is there (used by tests and curl).

#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "diagnostics.hpp"
#include "install_layout.hpp"
#include "monitor_internal.hpp"
#include "recorder.hpp"
#include "servoflow/monitor.hpp"
#include "servoflow/runner.hpp"
#include "transport.hpp"

// Last: it pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers if they come after it.
#include <httplib.h>

namespace servoflow {

namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kDrainPeriod = std::chrono::milliseconds(10);
constexpr auto kDiscoveryPeriod = std::chrono::milliseconds(200);
constexpr double kRatePeriodS = 1.0;     // rates are measured over this long
constexpr double kSilentAfterS = 1.0;    // a topic read continuously with no sample for this long is "silent"
constexpr double kPlotHoldS = 5.0;       // a topic a page asked for within this long counts as plotted
constexpr double kSurveyPeriodS = 10.0;  // --watch survey: the other topics are read kSurveyLengthS
constexpr double kSurveyLengthS = 1.0;   //   out of every kSurveyPeriodS
constexpr std::size_t kRingMaxSamples = 1u << 15;
constexpr std::size_t kRingMaxBytes = 2u << 20;  // per topic: bounds memory whatever the message size
constexpr std::uint64_t kMaxBatch = 5000;        // samples per topic per drain pass
constexpr int kDefaultMaxPoints = 2000;
constexpr int kMaxMaxPoints = 20000;
constexpr int kMaxWaitMs = 10000;
constexpr const char* kParticipant = "servoflow/monitor/view";

// The last part of one topic's samples: stamps and all flattened fields, in a fixed-size ring.
// A sample closer than min_spacing to the previous stored one is skipped, so the ring always
// spans at least the window whatever the topic's rate. Indices count every stored sample since
// start-up; a client keeps the next index as its cursor. A gap marker (NaN values, always kept)
// stands where the observer lost samples, so the plot breaks its line there instead of drawing
// straight across.
class SampleRing {
 public:
  void reset(std::size_t fields, double window_s) {
    fields_ = fields;
    capacity_ = std::max<std::size_t>(16, std::min(kRingMaxSamples, kRingMaxBytes / (8 * (fields + 1))));
    stamps_.assign(capacity_, 0);
    gaps_.assign(capacity_, 0);
    values_.assign(capacity_ * fields_, 0.0);
    min_spacing_ns_ = static_cast<std::int64_t>(window_s * 1e9 / static_cast<double>(capacity_ - 1));
    first_ = head_;
  }
  void clear() { first_ = head_; }
  // Returns false when the stamp went backwards (the graph restarted): the ring is cleared first.
  bool push(std::int64_t stamp_ns, const double* v, bool gap = false) {
    bool restarted = false;
    if (head_ > first_) {
      std::int64_t last = stamp(head_ - 1);
      if (stamp_ns < last) {
        clear();
        restarted = true;
      } else if (!gap && stamp_ns - last < min_spacing_ns_ && !is_gap(head_ - 1)) {
        return true;
      }
    }
    std::size_t slot = static_cast<std::size_t>(head_ % capacity_);
    stamps_[slot] = stamp_ns;
    gaps_[slot] = gap;
    if (gap) std::fill_n(values_.begin() + static_cast<long>(slot * fields_), fields_, std::nan(""));
    else std::copy_n(v, fields_, values_.begin() + static_cast<long>(slot * fields_));
    ++head_;
    if (head_ - first_ > capacity_) first_ = head_ - capacity_;
    return !restarted;
  }
  std::uint64_t first() const { return first_; }
  std::uint64_t head() const { return head_; }
  std::int64_t stamp(std::uint64_t i) const { return stamps_[static_cast<std::size_t>(i % capacity_)]; }
  bool is_gap(std::uint64_t i) const { return gaps_[static_cast<std::size_t>(i % capacity_)] != 0; }
  double value(std::uint64_t i, std::size_t field) const {
    return values_[static_cast<std::size_t>(i % capacity_) * fields_ + field];
  }
  // First index in [first, head) whose stamp is >= t (stamps are non-decreasing).
  std::uint64_t lower_bound(std::int64_t t) const {
    std::uint64_t lo = first_, hi = head_;
    while (lo < hi) {
      std::uint64_t mid = lo + (hi - lo) / 2;
      if (stamp(mid) < t) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }

 private:
  std::size_t fields_ = 0, capacity_ = 16;
  std::vector<std::int64_t> stamps_;
  std::vector<std::uint8_t> gaps_;
  std::vector<double> values_;
  std::int64_t min_spacing_ns_ = 0;
  std::uint64_t first_ = 0, head_ = 0;
};

struct TopicWatch {
  std::string topic;
  std::string type_name;
  MessageType type = MessageType::joint_state;
  // Drain thread only.
  std::unique_ptr<TopicReader> reader;
  std::unique_ptr<SlotBase> slot;
  std::vector<double> scratch;
  std::vector<std::int64_t> batch_stamps;
  std::vector<double> batch_values;
  std::vector<std::uint8_t> batch_gaps;  // a sample that follows lost ones
  bool named = false;                    // fields known (from the first sample's sizes)
  std::size_t nfields = 0;
  std::uint64_t last_seq = 0;
  // Under ViewServer::mutex_.
  std::vector<std::string> fields;  // empty until the first sample arrived
  SampleRing ring;
  bool subscribed = false;          // reader exists (mirrors `reader` for the HTTP threads)
  std::string source;               // the writer's node name, from the sample header
  std::uint64_t received = 0, lost = 0, restarts = 0;
  // Rate: the writer's sequence numbers over the span of the writer's publish times within one
  // rate period, so neither a reader that matched late in the period (a survey), nor samples this
  // observer lost, nor samples it received in a burst after being descheduled bias it.
  double rate_hz = -1;  // < 0: not measured yet
  std::uint64_t rate_count = 0, rate_first_seq = 0, rate_last_seq = 0;
  std::int64_t rate_first_ns = 0, rate_last_ns = 0;
  Clock::time_point rate_since{}, rate_at{}, last_receive{}, last_request{};
  std::string error;
};

using monitor::json_string;

void json_number(std::string& out, double v) {
  if (std::isfinite(v)) append_number(out, v);
  else out += "null";
}

// Seconds from integer nanoseconds, exact in decimal (as in the recorder's CSV), trailing zeros cut.
void json_stamp(std::string& out, std::int64_t ns) {
  char buf[40];
  long long a = ns < 0 ? -static_cast<long long>(ns) : ns;
  int n = std::snprintf(buf, sizeof buf, "%s%lld.%09lld", ns < 0 ? "-" : "", a / 1000000000LL, a % 1000000000LL);
  while (n > 0 && buf[n - 1] == '0') --n;
  if (n > 0 && buf[n - 1] == '.') --n;
  out.append(buf, static_cast<std::size_t>(n));
}

void json_strings(std::string& out, const std::vector<std::string>& v) {
  out += '[';
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    json_string(out, v[i]);
  }
  out += ']';
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p <= s.size()) {
    std::size_t q = s.find(sep, p);
    if (q == std::string::npos) q = s.size();
    if (q > p) out.push_back(s.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

double seconds_since(Clock::time_point t, Clock::time_point now) {
  return std::chrono::duration<double>(now - t).count();
}

// "servoflow/motor_pid/rig" -> graph "motor_pid", process "rig".
void split_participant(const std::string& name, std::string& graph, std::string& process) {
  graph.clear();
  process.clear();
  if (name.rfind("servoflow/", 0) != 0) return;
  std::string rest = name.substr(10);
  std::size_t slash = rest.find('/');
  graph = rest.substr(0, slash);
  if (slash != std::string::npos) process = rest.substr(slash + 1);
}

bool is_monitor(const std::string& participant) { return participant.rfind("servoflow/monitor/", 0) == 0; }

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

std::string short_type(const std::string& t) {
  const std::string p = "servoflow::msg::";
  return t.rfind(p, 0) == 0 ? t.substr(p.size()) : t;
}

std::string find_assets(const std::string& given, std::vector<std::string>& tried) {
  std::vector<std::string> candidates;
  if (!given.empty()) {
    candidates.push_back(given);
  } else {
    if (const char* env = std::getenv("SERVOFLOW_VIEW_DIR")) candidates.push_back(env);
    candidates.push_back(install_layout().view_dir);
  }
  namespace fs = std::filesystem;
  for (const auto& c : candidates) {
    tried.push_back(c);
    if (fs::exists(fs::path(c) / "index.html") && fs::exists(fs::path(c) / "uPlot.iife.min.js")) return c;
  }
  return "";
}

bool plotted(const TopicWatch& w, Clock::time_point now) {
  return w.last_request != Clock::time_point{} && seconds_since(w.last_request, now) < kPlotHoldS;
}

// alive: samples arrive (or arrived in the last survey); silent: a writer exists but sends
// nothing; waiting: read, nothing arrived yet; not watched: not read (--watch plotted, or before
// the first survey).
const char* state_of(const TopicWatch* w, bool has_writer, const std::string& watch, Clock::time_point now) {
  if (w && !w->error.empty()) return "error";
  if (!has_writer) return "no writer";
  if (!w || (!w->subscribed && (watch == "plotted" || w->received == 0))) return "not watched";
  if (w->received == 0) return "waiting";
  bool continuous = w->subscribed && (watch == "all" || plotted(*w, now));
  double limit = continuous ? kSilentAfterS : kSurveyPeriodS + 2 * kSurveyLengthS;
  return seconds_since(w->last_receive, now) > limit ? "silent" : "alive";
}

class ViewServer {
 public:
  explicit ViewServer(const ViewOptions& opt) : opt_(opt), transport_(opt.domain, kParticipant, true, monitor::observer_network(opt)) {}
  ~ViewServer() { stop(); }

  void start() { drain_ = std::thread([this] { drain_loop(); }); }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    data_cv_.notify_all();
    stop_cv_.notify_all();
    if (drain_.joinable()) drain_.join();
  }

  std::string graph_json();
  std::string data_json(const httplib::Request& req);

 private:
  void drain_loop();
  void rescan(Clock::time_point now);
  bool drain(TopicWatch& w);  // true if anything was stored
  void subscribe(TopicWatch& w);
  const char* watched(const TopicWatch& w, Clock::time_point now) const;

  const ViewOptions& opt_;
  Transport transport_;
  std::thread drain_;
  std::mutex mutex_;                 // guards watches_ (the map and each watch's shared part)
  std::condition_variable data_cv_;  // new data (long polls wait on it)
  std::condition_variable stop_cv_;  // wakes the drain thread to stop
  bool stopping_ = false;
  std::uint64_t data_requests_ = 0;  // answered /api/data requests (shown in /api/graph)
  const Clock::time_point started_ = Clock::now();
  std::atomic<bool> rescan_now_{false};  // a page asked for a topic nobody reads: subscribe now
  std::map<std::string, std::unique_ptr<TopicWatch>> watches_;
};

void ViewServer::subscribe(TopicWatch& w) {
  try {
    w.reader = transport_.make_reader(w.topic, w.type, monitor::observer_qos());
    w.slot = monitor::make_slot(w.type);
    w.last_seq = 0;
    std::lock_guard<std::mutex> lock(mutex_);
    w.subscribed = true;
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(mutex_);
    w.error = e.what();
  }
}

void ViewServer::rescan(Clock::time_point now) {
  for (const auto& e : transport_.discovered()) {
    std::string g = Transport::graph_topic_name(e.topic);
    MessageType mt;
    if (!e.writer || g.empty() || !Transport::message_type_of(e.type, mt)) continue;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (watches_.count(g)) continue;
    }
    auto w = std::make_unique<TopicWatch>();
    w->topic = g;
    w->type_name = e.type;
    w->type = mt;
    w->rate_since = now;
    std::lock_guard<std::mutex> lock(mutex_);
    watches_[g] = std::move(w);
  }
  // Which topics to read now: all (--watch all), what pages plot, and during a survey the rest.
  const bool survey =
      opt_.watch == "survey" && std::fmod(seconds_since(started_, now), kSurveyPeriodS) < kSurveyLengthS;
  std::vector<TopicWatch*> want, drop;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [name, w] : watches_) {
      bool wanted = opt_.watch == "all" || survey || plotted(*w, now);
      if (wanted && !w->reader && w->error.empty()) want.push_back(w.get());
      if (!wanted && w->reader) drop.push_back(w.get());
    }
  }
  for (TopicWatch* w : want) subscribe(*w);
  for (TopicWatch* w : drop) {
    w->reader.reset();  // the writer stops serialising for us once it sees the reader go
    std::lock_guard<std::mutex> lock(mutex_);
    w->subscribed = false;
  }
}

bool ViewServer::drain(TopicWatch& w) {
  if (!w.reader) return false;
  w.batch_stamps.clear();
  w.batch_values.clear();
  w.batch_gaps.clear();
  std::size_t nfields = w.nfields;
  std::uint64_t received = 0, lost = 0;
  std::int64_t first_publish_ns = 0;
  std::uint64_t first_seq = 0;
  SampleMeta meta;
  // Bounded per pass, so a flood on one topic cannot starve the others.
  while (received < kMaxBatch && w.reader->take_next(*w.slot, &meta)) {
    if (!w.named) {  // the first sample: its sizes name the fields
      int size = 0, aux = 0;
      monitor::sizes_of(w.type, *w.slot, size, aux);
      std::vector<std::string> names;
      field_names(w.type, size, aux, names);
      nfields = w.nfields = names.size();
      w.named = true;
      std::lock_guard<std::mutex> lock(mutex_);
      w.fields = std::move(names);
      w.ring.reset(nfields, opt_.window_s);
    }
    field_values(w.type, *w.slot, w.scratch);
    w.scratch.resize(nfields, std::nan(""));  // a later sample may carry fewer channels
    w.batch_stamps.push_back(w.slot->stamp_ns);
    w.batch_values.insert(w.batch_values.end(), w.scratch.begin(), w.scratch.end());
    // Sequence gaps are samples this best-effort observer lost; the graph itself lost nothing.
    bool gap = w.last_seq && w.slot->seq > w.last_seq + 1;
    if (gap) lost += w.slot->seq - w.last_seq - 1;
    w.batch_gaps.push_back(gap);
    w.last_seq = w.slot->seq;
    if (first_publish_ns == 0) {
      first_publish_ns = meta.publish_ns;
      first_seq = w.slot->seq;
    }
    ++received;
  }
  if (received == 0) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < w.batch_stamps.size(); ++i) {
    if (w.batch_gaps[i]) w.ring.push(w.batch_stamps[i] - 1, nullptr, true);
    if (!w.ring.push(w.batch_stamps[i], w.batch_values.data() + i * nfields)) ++w.restarts;
  }
  w.received += received;
  w.lost += lost;
  w.rate_count += received;
  if (w.rate_first_ns == 0 || first_seq < w.rate_first_seq) {  // (a restarted writer starts again)
    w.rate_first_ns = first_publish_ns;
    w.rate_first_seq = first_seq;
  }
  w.rate_last_ns = meta.publish_ns;
  w.rate_last_seq = w.last_seq;
  w.last_receive = Clock::now();
  w.source = meta.source;
  return true;
}

void ViewServer::drain_loop() {
  Clock::time_point next_scan{};
  while (true) {
    auto now = Clock::now();
    if (now >= next_scan || rescan_now_.exchange(false)) {
      rescan(now);
      next_scan = now + kDiscoveryPeriod;
    }
    std::vector<TopicWatch*> all;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
      for (auto& [name, w] : watches_) all.push_back(w.get());
    }
    bool any = false;
    for (TopicWatch* w : all) any = drain(*w) || any;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (TopicWatch* w : all) {
        if (seconds_since(w->rate_since, now) < kRatePeriodS) continue;
        if (w->rate_count >= 2 && w->rate_last_ns > w->rate_first_ns && w->rate_last_seq > w->rate_first_seq) {
          w->rate_hz = static_cast<double>(w->rate_last_seq - w->rate_first_seq) /
                       (static_cast<double>(w->rate_last_ns - w->rate_first_ns) * 1e-9);
          w->rate_at = now;
        } else if (w->subscribed && w->received && seconds_since(w->last_receive, now) > kRatePeriodS) {
          w->rate_hz = 0;  // read, and nothing came for a whole period
          w->rate_at = now;
        }
        w->rate_count = 0;
        w->rate_first_ns = w->rate_last_ns = 0;
        w->rate_first_seq = w->rate_last_seq = 0;
        w->rate_since = now;
      }
    }
    if (any) data_cv_.notify_all();
    std::unique_lock<std::mutex> lock(mutex_);
    stop_cv_.wait_until(lock, now + kDrainPeriod, [&] { return stopping_; });
    if (stopping_) return;
  }
}

const char* ViewServer::watched(const TopicWatch& w, Clock::time_point now) const {
  if (opt_.watch == "all" || (w.subscribed && plotted(w, now))) return "continuously";
  return opt_.watch == "survey" ? "survey" : "no";
}

std::string ViewServer::graph_json() {
  auto endpoints = transport_.discovered();
  auto now = Clock::now();
  struct Participant {
    std::string host;
    std::set<std::string> writes, reads;
  };
  std::map<std::string, Participant> participants;
  std::map<std::string, std::set<std::string>> writers, readers;  // topic -> participants
  std::map<std::string, std::string> types;
  std::map<std::string, bool> reliable;
  for (const auto& e : endpoints) {
    std::string g = Transport::graph_topic_name(e.topic);
    if (g.empty()) continue;
    // No participant name: our own readers (discovery reports them too) or a participant whose
    // announcement has not arrived yet.
    if (e.participant.empty() || e.participant == kParticipant) continue;
    const std::string& who = e.participant;
    (e.writer ? writers : readers)[g].insert(who);
    if (e.writer) {
      types[g] = e.type;
      reliable[g] = e.reliable;
    }
    if (is_monitor(who)) continue;
    Participant& p = participants[who];
    if (!e.host.empty()) p.host = e.host;
    (e.writer ? p.writes : p.reads).insert(g);
  }
  std::string out;
  out.reserve(8192);
  out += "{\"domain\":" + std::to_string(opt_.domain) + ",\"window_s\":";
  json_number(out, opt_.window_s);
  out += ",\"watch\":";
  json_string(out, opt_.watch);
  std::lock_guard<std::mutex> lock(mutex_);
  out += ",\"data_requests\":" + std::to_string(data_requests_);
  out += ",\"participants\":[";
  bool first = true;
  for (const auto& [name, p] : participants) {
    std::string graph, process;
    split_participant(name, graph, process);
    out += first ? "{" : ",{";
    first = false;
    out += "\"name\":";
    json_string(out, name);
    out += ",\"host\":";
    json_string(out, p.host);
    out += ",\"graph\":";
    json_string(out, graph);
    out += ",\"process\":";
    json_string(out, process);
    out += ",\"writes\":";
    json_strings(out, {p.writes.begin(), p.writes.end()});
    out += ",\"reads\":";
    json_strings(out, {p.reads.begin(), p.reads.end()});
    out += "}";
  }
  // Nodes are the writers' names from the sample headers: known once a topic has been read.
  struct Node {
    std::string participant;
    std::vector<std::string> topics;
    int alive = 0, silent = 0, gone = 0;
  };
  std::map<std::string, Node> nodes;
  out += "],\"topics\":[";
  std::set<std::string> names;
  for (const auto& [name, w] : watches_) names.insert(name);
  for (const auto& [name, ws] : writers) names.insert(name);
  first = true;
  for (const auto& name : names) {
    auto wi = watches_.find(name);
    const TopicWatch* w = wi == watches_.end() ? nullptr : wi->second.get();
    auto wr = writers.find(name);
    const bool has_writer = wr != writers.end();
    std::vector<std::string> wlist;
    if (has_writer) wlist.assign(wr->second.begin(), wr->second.end());
    std::vector<std::string> rlist;
    auto rr = readers.find(name);
    if (rr != readers.end()) rlist.assign(rr->second.begin(), rr->second.end());
    const char* state = state_of(w, has_writer, opt_.watch, now);
    out += first ? "{" : ",{";
    first = false;
    out += "\"name\":";
    json_string(out, name);
    out += ",\"type\":";
    json_string(out, short_type(w ? w->type_name : types[name]));
    out += ",\"state\":";
    json_string(out, state);
    out += ",\"node\":";
    json_string(out, w ? w->source : "");
    out += ",\"writers\":";
    json_strings(out, wlist);
    out += ",\"readers\":";
    json_strings(out, rlist);
    out += std::string(",\"reliable\":") + (reliable[name] ? "true" : "false");
    out += ",\"rate_hz\":";
    json_number(out, w ? w->rate_hz : -1);
    out += ",\"rate_age_s\":";
    json_number(out, w && w->rate_hz >= 0 ? seconds_since(w->rate_at, now) : -1);
    out += ",\"watched\":";
    json_string(out, w ? watched(*w, now) : "no");
    out += ",\"received\":" + std::to_string(w ? w->received : 0);
    out += ",\"lost\":" + std::to_string(w ? w->lost : 0);
    out += ",\"restarts\":" + std::to_string(w ? w->restarts : 0);
    out += ",\"fields\":";
    json_strings(out, w ? w->fields : std::vector<std::string>{});
    out += ",\"error\":";
    json_string(out, w ? w->error : "");
    out += "}";
    if (w && !w->source.empty()) {
      Node& n = nodes[w->source + '\x01' + (wlist.empty() ? "" : wlist.front())];
      n.participant = wlist.empty() ? "" : wlist.front();
      n.topics.push_back(name);
      std::string st = state;
      (st == "alive" ? n.alive : st == "no writer" ? n.gone : n.silent)++;
    }
  }
  out += "],\"nodes\":[";
  first = true;
  for (const auto& [key, n] : nodes) {
    out += first ? "{" : ",{";
    first = false;
    out += "\"name\":";
    json_string(out, key.substr(0, key.find('\x01')));
    out += ",\"participant\":";
    json_string(out, n.participant);
    out += ",\"state\":";
    json_string(out, n.gone == static_cast<int>(n.topics.size()) ? "gone" : (n.silent || n.gone) ? "silent" : "alive");
    out += ",\"writes\":";
    json_strings(out, n.topics);
    out += "}";
  }
  out += "]}";
  return out;
}

std::string ViewServer::data_json(const httplib::Request& req) {
  auto int_param = [&](const char* key, int def, int lo, int hi) {
    if (!req.has_param(key)) return def;
    try {
      return std::clamp(std::stoi(req.get_param_value(key)), lo, hi);
    } catch (const std::exception&) {
      return def;
    }
  };
  const int max_points = int_param("max_points", kDefaultMaxPoints, 10, kMaxMaxPoints);
  const int wait_ms = int_param("wait_ms", 0, 0, kMaxWaitMs);
  struct Ask {
    std::string topic;
    std::vector<std::string> fields;
    std::uint64_t since = 0;
  };
  std::vector<Ask> asks;
  for (std::size_t i = 0; i < req.get_param_value_count("topic"); ++i) {
    Ask a;
    a.topic = req.get_param_value("topic", i);
    if (i < req.get_param_value_count("fields")) a.fields = split(req.get_param_value("fields", i), ',');
    if (i < req.get_param_value_count("since")) {
      try {
        a.since = std::stoull(req.get_param_value("since", i));
      } catch (const std::exception&) {
        a.since = 0;
      }
    }
    asks.push_back(std::move(a));
  }
  const auto window_ns = static_cast<std::int64_t>(opt_.window_s * 1e9);
  const std::int64_t bucket_ns = std::max<std::int64_t>(1, window_ns / max_points);
  std::unique_lock<std::mutex> lock(mutex_);
  auto now = Clock::now();
  for (const auto& a : asks) {
    auto it = watches_.find(a.topic);
    if (it == watches_.end()) continue;
    if (!it->second->subscribed) rescan_now_.store(true);
    it->second->last_request = now;
  }
  auto fresh = [&] {
    for (const auto& a : asks) {
      auto it = watches_.find(a.topic);
      if (it == watches_.end() || it->second->fields.empty()) continue;
      const SampleRing& r = it->second->ring;
      if (r.head() != a.since || a.since < r.first()) return true;
    }
    return false;
  };
  // A long poll (wait_ms) returns as soon as any asked-for topic has something new.
  if (wait_ms > 0) data_cv_.wait_for(lock, std::chrono::milliseconds(wait_ms), [&] { return stopping_ || fresh(); });
  now = Clock::now();
  ++data_requests_;
  std::string out;
  out.reserve(4096);
  out += "{\"window_s\":";
  json_number(out, opt_.window_s);
  out += ",\"topics\":[";
  for (std::size_t ai = 0; ai < asks.size(); ++ai) {
    const Ask& a = asks[ai];
    if (ai) out += ',';
    out += "{\"topic\":";
    json_string(out, a.topic);
    auto it = watches_.find(a.topic);
    if (it == watches_.end()) {
      out += ",\"state\":\"unknown\",\"error\":";
      json_string(out, "no writer of " + a.topic + " has been discovered on domain " + std::to_string(opt_.domain));
      out += "}";
      continue;
    }
    TopicWatch& w = *it->second;
    w.last_request = now;
    out += ",\"state\":";
    json_string(out, state_of(&w, true, opt_.watch, now));
    out += ",\"node\":";
    json_string(out, w.source);
    out += ",\"rate_hz\":";
    json_number(out, w.rate_hz);
    out += ",\"lost\":" + std::to_string(w.lost);
    out += ",\"fields\":";
    json_strings(out, w.fields);
    // fields "*" (or none given): the first field; "-": none (only the cursor moves).
    std::vector<std::string> wanted = a.fields;
    if ((wanted.empty() || wanted == std::vector<std::string>{"*"}) && !w.fields.empty()) wanted = {w.fields.front()};
    if (wanted == std::vector<std::string>{"-"}) wanted.clear();
    std::vector<std::size_t> cols;
    std::vector<std::string> names, missing;
    for (const auto& f : wanted) {
      auto fi = std::find(w.fields.begin(), w.fields.end(), f);
      if (fi == w.fields.end()) {
        missing.push_back(f);
      } else {
        cols.push_back(static_cast<std::size_t>(fi - w.fields.begin()));
        names.push_back(f);
      }
    }
    out += ",\"columns\":";
    json_strings(out, names);
    out += ",\"missing\":";
    json_strings(out, w.fields.empty() ? std::vector<std::string>{} : missing);
    const SampleRing& r = w.ring;
    const std::uint64_t first = r.first(), head = r.head();
    const bool reset = a.since == 0 || a.since < first || a.since > head;
    std::uint64_t start = head;
    if (head > first) {
      std::uint64_t in_window = r.lower_bound(r.stamp(head - 1) - window_ns);
      start = reset ? in_window : std::max(a.since, in_window);
    }
    out += ",\"next\":" + std::to_string(head);
    out += std::string(",\"reset\":") + (reset ? "true" : "false");
    // Decimation on a fixed time grid: the first sample of each bucket, so successive polls pick
    // the same points and the page never sees more than max_points per window; plus, in a bucket
    // where samples were lost, its first gap marker, so the line breaks there (at most twice
    // max_points in all).
    auto bucket = [&](std::uint64_t i) {
      std::int64_t s = r.stamp(i);
      return s >= 0 ? s / bucket_ns : (s - bucket_ns + 1) / bucket_ns;
    };
    // Whether i depends only on the ring, not on where this poll started: polls agree.
    auto earlier_gap_in_bucket = [&](std::uint64_t i) {
      const std::int64_t b = bucket(i);
      for (std::uint64_t j = i; j > first && bucket(j - 1) == b; --j)
        if (r.is_gap(j - 1)) return true;
      return false;
    };
    std::vector<std::uint64_t> pick;
    for (std::uint64_t i = start; i < head; ++i)
      if (i == first || bucket(i) != bucket(i - 1) || (r.is_gap(i) && !earlier_gap_in_bucket(i))) pick.push_back(i);
    out += ",\"t\":[";
    for (std::size_t k = 0; k < pick.size(); ++k) {
      if (k) out += ',';
      json_stamp(out, r.stamp(pick[k]));
    }
    out += "],\"y\":[";
    for (std::size_t c = 0; c < cols.size(); ++c) {
      out += c ? ",[" : "[";
      for (std::size_t k = 0; k < pick.size(); ++k) {
        if (k) out += ',';
        json_number(out, r.value(pick[k], cols[c]));
      }
      out += "]";
    }
    out += "]}";
  }
  out += "]}";
  return out;
}

}  // namespace

int view_graphs(const ViewOptions& opt) {
  std::vector<std::string> tried;
  const std::string assets = find_assets(opt.assets_dir, tried);
  if (assets.empty()) {
    std::fprintf(stderr,
                 "error: the view's page (index.html, view.js, uPlot.iife.min.js) is in none of: %s\n"
                 "  build the 'servoflow' target (it installs uPlot with npm into the build tree), or pass --assets DIR\n",
                 join(tried).c_str());
    return kExitError;
  }
  monitor::yield_cpu_to_graph(opt.nice);
  monitor::SignalScope signals;
  ViewServer view(opt);
  httplib::Server http;
  if (!http.set_mount_point("/", assets)) {
    std::fprintf(stderr, "error: cannot serve %s\n", assets.c_str());
    return kExitError;
  }
  http.Get("/api/graph", [&](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(view.graph_json(), "application/json");
  });
  http.Get("/api/data", [&](const httplib::Request& req, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_content(view.data_json(req), "application/json");
  });
  // SO_REUSEADDR only: cpp-httplib's default adds SO_REUSEPORT, with which a second view on the
  // same port would bind too and silently share the connections.
  http.set_socket_options([](int sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  int port = opt.port;
  if (port == 0) port = http.bind_to_any_port(opt.bind);
  else if (!http.bind_to_port(opt.bind, port)) port = -1;
  if (port < 0) {
    std::fprintf(stderr,
                 "error: cannot listen on %s:%d (in use, or not an address of this machine); --port 0 picks a free port\n",
                 opt.bind.c_str(), opt.port);
    return kExitError;
  }
  if (!is_loopback(opt.bind))
    std::fprintf(stderr,
                 "warning: listening on %s, not loopback: anyone who reaches this address sees every topic "
                 "(the view has no authentication)\n",
                 opt.bind.c_str());
  view.start();
  std::atomic<bool> done{false};
  std::thread stopper([&] {
    while (!done.load() && !monitor::stop_requested()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    http.stop();
  });
  std::string host = opt.bind.find(':') != std::string::npos ? "[" + opt.bind + "]" : opt.bind;
  std::fprintf(stderr, "servoflow view: http://%s:%d/  (domain %d, window %g s, watch %s; Ctrl-C to stop)\n",
               host.c_str(), port, opt.domain, opt.window_s, opt.watch.c_str());
  std::fflush(stderr);
  bool ok = http.listen_after_bind();
  done.store(true);
  stopper.join();
  view.stop();
  return ok || monitor::stop_requested() ? kExitOk : kExitError;
}

}  // namespace servoflow
