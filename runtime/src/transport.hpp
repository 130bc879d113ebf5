#pragma once
// DDS transport: one DomainParticipant per process, a topic per graph edge. Only this file pair
// and the tools include Fast DDS headers; the executor sees writers and readers of SDK slots.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dds_address.hpp"
#include "graph_spec.hpp"
#include "servoflow/messages.hpp"
#include "servoflow/ports.hpp"

namespace servoflow {

class TopicWriter {
 public:
  virtual ~TopicWriter() = default;
  // Publishes the slot's value with its seq and stamp. Never blocks for long (reliable writers
  // may wait up to the QoS blocking time when a reader's history is full).
  virtual void write(const SlotBase& slot) = 0;
  virtual int matched_readers() const = 0;
  // Whether any reader is matched now (one atomic load; write() is a no-op without one).
  virtual bool has_readers() const = 0;
  // Waits until every reliable reader has acknowledged what was written (false on timeout): a
  // process that exits right after its last write would otherwise take that sample with it.
  virtual bool flush(std::chrono::milliseconds timeout) = 0;
};

// What arrived with a sample besides its value (for monitoring tools).
struct SampleMeta {
  std::int64_t publish_ns = 0;  // writer's CLOCK_REALTIME at write()
  std::int64_t receive_ns = 0;  // reader's CLOCK_REALTIME when the middleware handed it over
  std::int64_t receive_mono_ns = 0;  // the same instant on this host's CLOCK_MONOTONIC
  char source[32] = {};         // writer's node name
};

// What a reader knows about its writers, updated by the middleware's threads (atomics).
struct ReaderHealth {
  std::int64_t last_receive_mono_ns = 0;  // CLOCK_MONOTONIC of the newest sample's arrival, 0 = none yet
  std::int64_t deadline_missed = 0;       // DDS requested-deadline-missed count (QosSpec::deadline_ns)
  int alive_writers = 0;                  // DDS liveliness: writers asserting within their lease
  int not_alive_writers = 0;              // ... and those that stopped (died, froze, lost the network)
  int matched_writers = 0;                // writers matched now (a SIGKILLed one stays for the participant lease)
};

class TopicReader {
 public:
  virtual ~TopicReader() = default;
  // Moves the oldest unread sample into `slot` (value, seq, stamp); false if none is queued.
  virtual bool take_next(SlotBase& slot, SampleMeta* meta = nullptr) = 0;
  // Moves the newest sample into `slot`, dropping older ones; false if none is queued.
  virtual bool take_latest(SlotBase& slot, SampleMeta* meta = nullptr) = 0;
  // Blocks until a sample is queued or the timeout passes; true if one is queued.
  virtual bool wait(std::chrono::nanoseconds timeout) = 0;
  virtual int matched_writers() const = 0;
  virtual ReaderHealth health() const = 0;
};

// Readiness of the processes of one graph (lockstep start barrier), and how each ended (so a
// realtime reader can tell a writer whose run completed from one that went silent).
constexpr long long kSyncReady = 0;
constexpr long long kSyncCompleted = -1;
constexpr long long kSyncFailed = -2;
class SyncChannel {
 public:
  virtual ~SyncChannel() = default;
  virtual void announce(const std::string& process, long long tick) = 0;
  // Processes heard from so far, with the latest token each announced.
  virtual std::vector<std::pair<std::string, long long>> heard() = 0;
};

// A writer or reader seen on the domain by discovery.
struct DiscoveredEndpoint {
  std::string topic;        // DDS topic name (servoflow topics: "sf/...")
  std::string type;         // e.g. servoflow::msg::JointState
  std::string participant;  // e.g. servoflow/motor_pid/rig
  std::string host;         // from the participant's servoflow.host property ("" if not servoflow)
  std::string guid;
  bool writer = false;
  bool reliable = false;
};

// How a participant finds its peers and proves who it is (graph keys `discovery:` and
// `security:`, CLI --discovery-server and --security).
struct NetworkConfig {
  // "ADDR:PORT" of Fast DDS discovery servers (servoflow discovery, fastdds discovery -i 0);
  // empty: the default multicast discovery.
  std::vector<std::string> discovery_servers;
  // A folder made by `servoflow security init`; "" = no DDS Security.
  std::string security_dir;
  // Whose credentials of security_dir: a process name, "all" (the whole graph in one process)
  // or "observer" (monitoring: subscribe only).
  std::string identity;
  // The participant stays disabled (unknown to its peers) until Transport::start(): a graph
  // process makes every writer and reader first, so no peer discovers it half-built.
  bool defer_start = false;
};

// The DDS domain ids the default port mapping allows (Fast DDS 2.9 fails above 232 with
// "Calculated port number is too high"); "" if valid, else the usage error.
std::string check_domain_id(long long domain);

class Transport {
 public:
  // With `discovery`, the participant records every remote writer and reader (see discovered());
  // with discovery servers it then asks them for every endpoint (a super client), not only those
  // matching its own. Throws std::runtime_error with a readable message (bad credentials, a bad
  // server address) before Fast DDS is asked for anything.
  Transport(int domain, const std::string& participant_name, bool discovery = false, const NetworkConfig& net = {});
  ~Transport();
  Transport(const Transport&) = delete;
  Transport& operator=(const Transport&) = delete;

  std::unique_ptr<TopicWriter> make_writer(const std::string& topic, MessageType type, const QosSpec& qos,
                                           const std::string& source, const std::string& unit);
  std::unique_ptr<TopicReader> make_reader(const std::string& topic, MessageType type, const QosSpec& qos);
  std::unique_ptr<SyncChannel> make_sync(const std::string& graph_name);
  // Enables a participant made with defer_start (and the endpoints made so far); a no-op otherwise.
  void start();

  // Endpoints currently alive on the domain (empty unless constructed with discovery).
  std::vector<DiscoveredEndpoint> discovered() const;
  // "participant @ host" of each writer of a graph topic seen by discovery ("" none, or no discovery).
  std::string writers_of(const std::string& topic) const;
  // The graph topic of a DDS topic name ("sf/motor/voltage" -> "/motor/voltage"; "" if not servoflow's).
  static std::string graph_topic_name(const std::string& dds_topic);
  // MessageType of a discovered type name; false if it is not a servoflow message type.
  static bool message_type_of(const std::string& type_name, MessageType& out);

  // DDS topic name for a graph topic ("/motor/voltage" -> "sf/motor/voltage").
  static std::string dds_topic_name(const std::string& topic);
  static std::string dds_type_name(MessageType type);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace servoflow
