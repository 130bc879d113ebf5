#include "transport.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/config.h>
#include <fastrtps/utils/IPLocator.h>

#include <atomic>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <arpa/inet.h>
#include <unistd.h>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>

#include "servoflow_msgsPubSubTypes.h"
#include "servoflow_msgsTypeObject.h"
#include "security.hpp"
#include "transport_qos.hpp"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace servoflow {

// --- conversions between SDK messages and the generated wire types ---------------------------

namespace {

std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
std::int64_t monotonic_ns() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}
eprosima::fastrtps::Duration_t duration_of(std::int64_t ns) {
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000));
}

// Realtime freshness across processes: the writer offers, and the reader requests, a deadline
// and a MANUAL_BY_TOPIC lease of the bound (docs/safety.md). MANUAL_BY_TOPIC: each write asserts
// liveliness, so a writer that is alive but hung loses it too (AUTOMATIC would not notice).
template <class Qos> void set_freshness(Qos& q, const QosSpec& spec) {
  if (spec.deadline_ns <= 0) return;
  q.deadline().period = duration_of(spec.deadline_ns);
  q.liveliness().kind = fdds::MANUAL_BY_TOPIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = duration_of(spec.deadline_ns);
}

template <class Vec, class Seq> void to_seq(const Vec& v, Seq& out) {
  out.assign(v.data(), v.data() + v.size());
}
template <class Vec, class Seq> void from_seq(const Seq& s, Vec& out) {
  int n = static_cast<int>(std::min<std::size_t>(s.size(), static_cast<std::size_t>(Vec::MaxRowsAtCompileTime)));
  out.resize(n);
  for (int i = 0; i < n; ++i) out[i] = s[static_cast<std::size_t>(i)];
}

void to_wire(const JointState& s, msg::JointState& d) {
  to_seq(s.position, d.position());
  to_seq(s.velocity, d.velocity());
  to_seq(s.acceleration, d.acceleration());
  to_seq(s.effort, d.effort());
}
void from_wire(const msg::JointState& d, JointState& s) {
  from_seq(d.position(), s.position);
  from_seq(d.velocity(), s.velocity);
  from_seq(d.acceleration(), s.acceleration);
  from_seq(d.effort(), s.effort);
}
void to_wire(const TaskState& s, msg::TaskState& d) {
  to_seq(s.pose, d.pose());
  to_seq(s.twist, d.twist());
  to_seq(s.acceleration, d.acceleration());
}
void from_wire(const msg::TaskState& d, TaskState& s) {
  from_seq(d.pose(), s.pose);
  from_seq(d.twist(), s.twist);
  from_seq(d.acceleration(), s.acceleration);
}
void to_wire(const ActuatorCommand& s, msg::ActuatorCommand& d) { to_seq(s.value, d.value()); }
void from_wire(const msg::ActuatorCommand& d, ActuatorCommand& s) { from_seq(d.value(), s.value); }
void to_wire(const SensorFrame& s, msg::SensorFrame& d) {
  to_seq(s.encoder_counts, d.encoder_counts());
  to_seq(s.load_cells, d.load_cells());
}
void from_wire(const msg::SensorFrame& d, SensorFrame& s) {
  from_seq(d.encoder_counts(), s.encoder_counts);
  from_seq(d.load_cells(), s.load_cells);
}

// The generated wire type of each message type (fastddsgen names them after the IDL structs).
template <class T> struct WireOf;
#define SERVOFLOW_WIRE_OF_(T, e)         \
  template <> struct WireOf<T> {         \
    using type = msg::T;                 \
    using pubsub = msg::T##PubSubType;   \
  };
SERVOFLOW_MESSAGE_TYPES(SERVOFLOW_WIRE_OF_)
#undef SERVOFLOW_WIRE_OF_

void set_unit(msg::ActuatorCommand& d, const std::string& unit) { d.unit(unit.substr(0, 7)); }
template <class W> void set_unit(W&, const std::string&) {}

constexpr int kWriterHistory = 256;

// A writer with no matched reader skips serialisation: nobody can observe the sample (durability
// is volatile), and it keeps a lockstep run fast. The match count comes from the listener, so the
// check costs one atomic load.
template <class T> class TypedWriter : public TopicWriter, public fdds::DataWriterListener {
 public:
  TypedWriter(fdds::Publisher* pub, fdds::Topic* topic, const QosSpec& qos, const std::string& source,
              const std::string& unit)
      : pub_(pub) {
    writer_ = pub->create_datawriter(topic, writer_qos(pub, qos), this, fdds::StatusMask::publication_matched());
    if (!writer_) throw std::runtime_error("DDS: cannot create a writer for " + topic->get_name());
    wire_.header().source(source.substr(0, 31));
    set_unit(wire_, unit);
  }
  ~TypedWriter() override {
    writer_->set_listener(nullptr);
    pub_->delete_datawriter(writer_);
  }

  void on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& info) override {
    matched_.store(info.current_count, std::memory_order_relaxed);
  }

  void write(const SlotBase& slot) override {
    if (matched_.load(std::memory_order_relaxed) == 0) return;
    const auto& s = static_cast<const Slot<T>&>(slot);
    wire_.header().seq(s.seq);
    wire_.header().stamp_ns(s.stamp_ns);
    wire_.header().publish_ns(realtime_ns());
    to_wire(s.value, wire_);
    writer_->write(&wire_);
  }
  bool flush(std::chrono::milliseconds timeout) override {
    if (matched_.load(std::memory_order_relaxed) == 0) return true;
    auto ms = timeout.count();
    return writer_->wait_for_acknowledgments(
               eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms / 1000), static_cast<uint32_t>((ms % 1000) * 1000000))) ==
           ReturnCode_t::RETCODE_OK;
  }
  bool has_readers() const override { return matched_.load(std::memory_order_relaxed) > 0; }
  // The listener's count, the one write() is gated on: the entity's own status is updated before
  // the listener runs, so a lockstep barrier that waited on the status could release a first
  // write() that still saw no reader and dropped the sample (both processes then waited 10 s).
  int matched_readers() const override { return matched_.load(std::memory_order_relaxed); }

 private:
  fdds::Publisher* pub_;
  fdds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
  typename WireOf<T>::type wire_;
};

constexpr std::size_t kMaxQueued = 200000;

// Samples are taken in the middleware's thread and queued, so a slow consumer never blocks a
// writer in another process; the executor drains the queue on its own thread.
template <class T> class TypedReader : public TopicReader, public fdds::DataReaderListener {
 public:
  TypedReader(fdds::Subscriber* sub, fdds::Topic* topic, const QosSpec& qos) : sub_(sub), keep_last_(!qos.keep_all) {
    depth_ = static_cast<std::size_t>(qos.depth);
    // Each mask from fresh temporaries: StatusMask::operator<< modifies its left operand.
    fdds::StatusMask mask = fdds::StatusMask::data_available();
    mask << fdds::StatusMask::subscription_matched();
    if (qos.deadline_ns > 0) mask << fdds::StatusMask::requested_deadline_missed() << fdds::StatusMask::liveliness_changed();
    reader_ = sub->create_datareader(topic, reader_qos(sub, qos), this, mask);
    if (!reader_) throw std::runtime_error("DDS: cannot create a reader for " + topic->get_name());
  }
  ~TypedReader() override {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
  }

  void on_data_available(fdds::DataReader* r) override {
    // One wire object per thread, reused: fastddsgen's constructors (with -typeobject) register
    // every type object again, which cost an observer more than the rest of the receive path.
    static thread_local typename WireOf<T>::type wire;
    fdds::SampleInfo info;
    while (r->take_next_sample(&wire, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      Entry s;
      s.slot.seq = wire.header().seq();
      s.slot.stamp_ns = wire.header().stamp_ns();
      s.meta.publish_ns = wire.header().publish_ns();
      s.meta.receive_ns = realtime_ns();
      s.meta.receive_mono_ns = monotonic_ns();
      last_receive_.store(s.meta.receive_mono_ns, std::memory_order_relaxed);
      std::snprintf(s.meta.source, sizeof s.meta.source, "%s", wire.header().source().c_str());
      from_wire(wire, s.slot.value);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back(std::move(s));
        // keep-all is bounded too: a consumer this far behind has lost (its sequence check says so).
        const std::size_t cap = keep_last_ ? std::max<std::size_t>(depth_, 1) : kMaxQueued;
        if (queue_.size() > cap) queue_.pop_front();
      }
      // After unlocking: a waiter woken while the lock is still held would only block on it again
      // (a second wake-up per sample, on a machine where wake-ups are the cost of a hop).
      cv_.notify_all();
    }
  }

  bool take_next(SlotBase& slot, SampleMeta* meta) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return false;
    assign(slot, queue_.front().slot);
    if (meta) *meta = queue_.front().meta;
    queue_.pop_front();
    return true;
  }
  bool take_latest(SlotBase& slot, SampleMeta* meta) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return false;
    assign(slot, queue_.back().slot);
    if (meta) *meta = queue_.back().meta;
    queue_.clear();
    return true;
  }
  bool wait(std::chrono::nanoseconds timeout) override {
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return !queue_.empty(); });
  }
  int matched_writers() const override {
    fdds::SubscriptionMatchedStatus st;
    reader_->get_subscription_matched_status(st);
    return st.current_count;
  }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& st) override {
    matched_.store(st.current_count, std::memory_order_relaxed);
  }
  void on_requested_deadline_missed(fdds::DataReader*, const fdds::RequestedDeadlineMissedStatus& st) override {
    deadline_missed_.store(st.total_count, std::memory_order_relaxed);
  }
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& st) override {
    alive_.store(st.alive_count, std::memory_order_relaxed);
    not_alive_.store(st.not_alive_count, std::memory_order_relaxed);
  }
  ReaderHealth health() const override {
    ReaderHealth h;
    h.last_receive_mono_ns = last_receive_.load(std::memory_order_relaxed);
    h.deadline_missed = deadline_missed_.load(std::memory_order_relaxed);
    h.alive_writers = alive_.load(std::memory_order_relaxed);
    h.not_alive_writers = not_alive_.load(std::memory_order_relaxed);
    h.matched_writers = matched_.load(std::memory_order_relaxed);
    return h;
  }

 private:
  static void assign(SlotBase& dst, const Slot<T>& src) {
    auto& d = static_cast<Slot<T>&>(dst);
    d.value = src.value;
    d.seq = src.seq;
    d.stamp_ns = src.stamp_ns;
  }

  fdds::Subscriber* sub_;
  fdds::DataReader* reader_ = nullptr;
  bool keep_last_;
  std::size_t depth_ = 1;
  struct Entry {
    Slot<T> slot;
    SampleMeta meta;
  };
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Entry> queue_;
  std::atomic<std::int64_t> last_receive_{0}, deadline_missed_{0};
  std::atomic<int> alive_{0}, not_alive_{0}, matched_{0};
};

class DdsSync : public SyncChannel, public fdds::DataReaderListener {
 public:
  DdsSync(fdds::Publisher* pub, fdds::Subscriber* sub, fdds::Topic* topic) : pub_(pub), sub_(sub) {
    fdds::DataWriterQos w = pub->get_default_datawriter_qos();
    w.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    w.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    w.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    w.history().depth = 1;
    // A token sent before the peer's reader knew this writer is dropped there and repaired at the
    // next heartbeat: 50 ms instead of Fast DDS's 3 s (seen as 3 s starts).
    w.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
    // Off like every other endpoint: a token sent by data-sharing was seen lost ("Failed to open
    // segment") and left one process waiting at the barrier while the other started.
    w.data_sharing().off();
    writer_ = pub->create_datawriter(topic, w);
    fdds::DataReaderQos r = sub->get_default_datareader_qos();
    r.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    r.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    r.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    r.history().depth = 16;
    r.data_sharing().off();
    reader_ = sub->create_datareader(topic, r, this, fdds::StatusMask::data_available());
    if (!writer_ || !reader_) throw std::runtime_error("DDS: cannot create the lockstep sync channel");
  }
  ~DdsSync() override {
    reader_->set_listener(nullptr);
    sub_->delete_datareader(reader_);
    pub_->delete_datawriter(writer_);
  }
  void announce(const std::string& process, long long tick) override {
    msg::SyncToken t;
    t.process(process.substr(0, 31));
    t.tick(tick);
    writer_->write(&t);
  }
  std::vector<std::pair<std::string, long long>> heard() override {
    std::lock_guard<std::mutex> lock(mutex_);
    return {heard_.begin(), heard_.end()};
  }
  void on_data_available(fdds::DataReader* r) override {
    msg::SyncToken t;
    fdds::SampleInfo info;
    while (r->take_next_sample(&t, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      heard_[t.process().to_string()] = t.tick();  // the latest: ready (0), then how it ended (< 0)
    }
  }

 private:
  fdds::Publisher* pub_;
  fdds::Subscriber* sub_;
  fdds::DataWriter* writer_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, long long> heard_;
};

}  // namespace

// Records remote endpoints and the participants they belong to.
class DiscoveryListener : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    std::string prefix = prefix_of(info.info.m_guid);
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.status == S::REMOVED_PARTICIPANT || info.status == S::DROPPED_PARTICIPANT) {
      participants_.erase(prefix);
      for (auto it = endpoints_.begin(); it != endpoints_.end();)
        it = it->second.guid.rfind(prefix, 0) == 0 ? endpoints_.erase(it) : std::next(it);
      return;
    }
    Participant p;
    p.name = info.info.m_participantName.to_string();
    for (const auto& prop : info.info.m_properties)
      if (prop.first() == "servoflow.host") p.host = prop.second();
    participants_[prefix] = p;
  }
  void on_publisher_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    bool gone = info.status == S::REMOVED_WRITER;
    record(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(), true,
           info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS, gone);
  }
  void on_subscriber_discovery(fdds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    bool gone = info.status == S::REMOVED_READER;
    record(info.info.guid(), info.info.topicName().to_string(), info.info.typeName().to_string(), false,
           info.info.m_qos.m_reliability.kind == fdds::RELIABLE_RELIABILITY_QOS, gone);
  }
  std::vector<DiscoveredEndpoint> snapshot() const {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<DiscoveredEndpoint> out;
    for (const auto& [guid, e] : endpoints_) {
      DiscoveredEndpoint d = e;
      auto p = participants_.find(guid.substr(0, guid.find('|')));
      if (p != participants_.end()) {
        d.participant = p->second.name;
        d.host = p->second.host;
      }
      out.push_back(d);
    }
    return out;
  }

 private:
  struct Participant {
    std::string name, host;
  };
  static std::string prefix_of(const eprosima::fastrtps::rtps::GUID_t& g) {
    std::ostringstream s;
    s << g.guidPrefix;
    return s.str();
  }
  void record(const eprosima::fastrtps::rtps::GUID_t& g, std::string topic, std::string type, bool writer, bool reliable,
              bool gone) {
    std::ostringstream id;
    id << g.guidPrefix << "|" << g.entityId;
    std::lock_guard<std::mutex> lock(mutex_);
    if (gone) {
      endpoints_.erase(id.str());
      return;
    }
    DiscoveredEndpoint& e = endpoints_[id.str()];
    e.topic = std::move(topic);
    e.type = std::move(type);
    e.writer = writer;
    e.reliable = reliable;
    e.guid = id.str();
  }
  mutable std::mutex mutex_;
  std::map<std::string, Participant> participants_;
  std::map<std::string, DiscoveredEndpoint> endpoints_;
};

// --- participant ------------------------------------------------------------------------------

struct Transport::Impl {
  std::unique_ptr<DiscoveryListener> discovery;
  fdds::DomainParticipant* participant = nullptr;
  fdds::Publisher* publisher = nullptr;
  fdds::Subscriber* subscriber = nullptr;
  std::map<std::string, fdds::Topic*> topics;

  fdds::Topic* topic(const std::string& name, const std::string& type) {
    auto it = topics.find(name);
    if (it != topics.end()) {
      if (it->second->get_type_name() != type)
        throw std::runtime_error("DDS: topic " + name + " already has type " + it->second->get_type_name());
      return it->second;
    }
    fdds::Topic* t = participant->create_topic(name, type, fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("DDS: cannot create topic " + name + " of type " + type);
    topics[name] = t;
    return t;
  }
};

namespace {

// The default announcement period is 3 s: a late joiner (a monitor, a second process) then waits
// for it. 200 ms bounds that.
void tune_announcements(fdds::DomainParticipantQos& pqos) {
  pqos.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod =
      eprosima::fastrtps::Duration_t(0, 200000000);
}

// UDP only, no shared memory: a SIGKILLed process leaves SHM ports and segments behind whose
// locks then stall or break discovery for later processes (seen here as one-way discovery
// after killed test runs); UDP loopback costs about the same per hop on this machine.
void select_transport(fdds::DomainParticipantQos& pqos) {
  pqos.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  // The default socket buffer (212 kB) overflows when a starved process catches up on a burst of
  // 10 kHz samples; the kernel caps these at net.core.rmem_max / wmem_max (4 MB here).
  udp->receiveBufferSize = 4u << 20;
  udp->sendBufferSize = 1u << 20;
  pqos.transport().user_transports.push_back(udp);
}

// Discovery through servers (unicast) instead of multicast. The server's GUID prefix is the one
// `fastdds discovery -i 0` uses, so that tool and `servoflow discovery` are interchangeable.
void use_discovery_servers(fdds::DomainParticipantQos& pqos, const std::vector<std::string>& servers, bool super_client) {
  if (servers.empty()) return;
  auto& dc = pqos.wire_protocol().builtin.discovery_config;
  dc.discoveryProtocol = super_client ? eprosima::fastrtps::rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                      : eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  // The client pings its servers every 450 ms by default until they answer; 100 ms matches a
  // graph in ~0.2 s instead of ~1 s.
  dc.discoveryServer_client_syncperiod = eprosima::fastrtps::Duration_t(0, 100000000);
  for (std::size_t i = 0; i < servers.size(); ++i) {
    DiscoveryServerAddress a = parse_discovery_server(servers[i]);
    eprosima::fastdds::rtps::RemoteServerAttributes server;
    eprosima::fastrtps::rtps::Locator_t loc;
    eprosima::fastrtps::rtps::IPLocator::setIPv4(loc, a.ip);
    loc.port = a.port;
    server.metatrafficUnicastLocatorList.push_back(loc);
    server.ReadguidPrefix(discovery_server_prefix(a.id).c_str());
    dc.m_DiscoveryServers.push_back(server);
  }
}

// DDS Security (builtin plugins): authentication by the identity's certificate, access control
// by the signed governance and permissions, AES-GCM for what the governance protects.
void add_security(fdds::DomainParticipantQos& pqos, const NetworkConfig& net) {
  if (net.security_dir.empty()) return;
  const Credentials c = check_credentials(net.security_dir, net.identity);
  auto& p = pqos.properties().properties();
  auto uri = [](const std::string& f) { return "file://" + f; };
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", uri(c.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", uri(c.certificate));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", uri(c.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", uri(c.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", uri(c.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", uri(c.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace

fdds::DataWriterQos writer_qos(fdds::Publisher* pub, const QosSpec& q) {
  fdds::DataWriterQos w = pub->get_default_datawriter_qos();
  w.reliability().kind = q.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  w.history().kind = q.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  // The writer keeps more than the graph's depth so a reliable observer (servoflow record) can
  // have a sample repaired after a loss; readers in the graph still see only their own depth.
  w.history().depth = std::max(q.depth, q.writer_history > 0 ? q.writer_history : kWriterHistory);
  w.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  // Heartbeats every 50 ms (default 3 s): a reliable reader that lost a packet asks for it while
  // the writer still has it in its history.
  w.reliable_writer_qos().times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
  w.data_sharing().off();
  set_freshness(w, q);
  if (q.deadline_ns > 0) w.liveliness().announcement_period = duration_of(std::max<std::int64_t>(q.deadline_ns / 2, 1'000'000));
  return w;
}

fdds::DataReaderQos reader_qos(fdds::Subscriber* sub, const QosSpec& q) {
  fdds::DataReaderQos r = sub->get_default_datareader_qos();
  r.reliability().kind = q.reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  r.history().kind = q.keep_all ? fdds::KEEP_ALL_HISTORY_QOS : fdds::KEEP_LAST_HISTORY_QOS;
  r.history().depth = q.depth;
  r.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  r.data_sharing().off();
  set_freshness(r, q);
  return r;
}

fdds::DomainParticipantQos participant_qos(const std::string& name, bool super_client, const NetworkConfig& net) {
  fdds::DomainParticipantQos pqos = fdds::PARTICIPANT_QOS_DEFAULT;
  pqos.name(name);
  tune_announcements(pqos);
  select_transport(pqos);
  use_discovery_servers(pqos, net.discovery_servers, super_client);
#if FASTRTPS_VERSION_MAJOR == 2 && FASTRTPS_VERSION_MINOR < 10
  // Fast DDS 2.9 aborts a secured discovery-server client (an assertion in
  // SecurityManager::encode_rtps_message, seen here); secure discovery servers came in 2.10.
  if (!net.security_dir.empty() && !net.discovery_servers.empty())
    throw std::runtime_error("DDS Security together with a discovery server needs Fast DDS 2.10 or later (this is " +
                             std::string(FASTRTPS_VERSION_STR) + "); use multicast discovery with --security, or a "
                             "discovery server without it");
#endif
  add_security(pqos, net);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  pqos.properties().properties().emplace_back("servoflow.host", host, true);  // propagated to peers
  return pqos;
}


std::string check_domain_id(long long domain) {
  if (domain >= 0 && domain <= kMaxDomainId) return "";
  return "DDS domain " + std::to_string(domain) + " is out of range: valid ids are 0.." + std::to_string(kMaxDomainId) +
         " (Fast DDS's default port mapping has no ports for higher ids)";
}

Transport::Transport(int domain, const std::string& participant_name, bool discovery, const NetworkConfig& net)
    : impl_(std::make_unique<Impl>()) {
  if (std::string e = check_domain_id(domain); !e.empty()) throw std::runtime_error(e);
  static std::once_flag types_once;
  std::call_once(types_once, [] { registerservoflow_msgsTypes(); });  // type objects for tools
  fdds::DomainParticipantQos pqos = participant_qos(participant_name, discovery, net);
  if (discovery) impl_->discovery = std::make_unique<DiscoveryListener>();
  // The listener gets discovery callbacks only: with data masks it would swallow readers' data.
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  fdds::DomainParticipantFactoryQos fq, deferred;
  factory->get_qos(fq);
  deferred = fq;
  deferred.entity_factory().autoenable_created_entities = !net.defer_start;
  factory->set_qos(deferred);
  impl_->participant = factory->create_participant(domain, pqos, impl_->discovery.get(), fdds::StatusMask::none());
  factory->set_qos(fq);
  if (!impl_->participant)
    throw std::runtime_error("DDS: cannot create a participant on domain " + std::to_string(domain) +
                             (net.security_dir.empty() ? "" : " with the credentials '" + net.identity + "' of " + net.security_dir));
  for (MessageType t : kMessageTypes)
    visit_message_type(t, [&](auto tag) {
      fdds::TypeSupport(new typename WireOf<typename decltype(tag)::type>::pubsub()).register_type(impl_->participant);
    });
  fdds::TypeSupport(new msg::SyncTokenPubSubType()).register_type(impl_->participant);
  impl_->publisher = impl_->participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  impl_->subscriber = impl_->participant->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
}

Transport::~Transport() {
  if (impl_->participant) {
    impl_->participant->set_listener(nullptr);
    impl_->participant->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(impl_->participant);
  }
}

void Transport::start() {
  if (!impl_->participant->is_enabled() && impl_->participant->enable() != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("DDS: cannot enable the participant");
}

std::string Transport::dds_topic_name(const std::string& topic) { return "sf" + topic; }

std::string Transport::graph_topic_name(const std::string& dds_topic) {
  return dds_topic.rfind("sf/", 0) == 0 ? dds_topic.substr(2) : "";
}

bool Transport::message_type_of(const std::string& type_name, MessageType& out) {
  for (MessageType t : kMessageTypes)
    if (type_name == dds_type_name(t)) {
      out = t;
      return true;
    }
  return false;
}

std::vector<DiscoveredEndpoint> Transport::discovered() const {
  return impl_->discovery ? impl_->discovery->snapshot() : std::vector<DiscoveredEndpoint>{};
}

std::string Transport::writers_of(const std::string& topic) const {
  std::string out;
  for (const auto& e : discovered())
    if (e.writer && e.topic == dds_topic_name(topic))
      out += (out.empty() ? "" : ", ") + (e.participant.empty() ? e.guid : e.participant) + " @ " +
             (e.host.empty() ? "unknown host" : e.host);
  return out;
}

std::string Transport::dds_type_name(MessageType type) {
  return std::string("servoflow::msg::") + message_type_name(type);
}

std::unique_ptr<TopicWriter> Transport::make_writer(const std::string& topic, MessageType type, const QosSpec& qos,
                                                    const std::string& source, const std::string& unit) {
  fdds::Topic* t = impl_->topic(dds_topic_name(topic), dds_type_name(type));
  return visit_message_type(type, [&](auto tag) -> std::unique_ptr<TopicWriter> {
    return std::make_unique<TypedWriter<typename decltype(tag)::type>>(impl_->publisher, t, qos, source, unit);
  });
}

std::unique_ptr<TopicReader> Transport::make_reader(const std::string& topic, MessageType type, const QosSpec& qos) {
  fdds::Topic* t = impl_->topic(dds_topic_name(topic), dds_type_name(type));
  return visit_message_type(type, [&](auto tag) -> std::unique_ptr<TopicReader> {
    return std::make_unique<TypedReader<typename decltype(tag)::type>>(impl_->subscriber, t, qos);
  });
}

std::unique_ptr<SyncChannel> Transport::make_sync(const std::string& graph_name) {
  fdds::Topic* t = impl_->topic("sf_sync/" + graph_name, "servoflow::msg::SyncToken");
  return std::make_unique<DdsSync>(impl_->publisher, impl_->subscriber, t);
}

}  // namespace servoflow
