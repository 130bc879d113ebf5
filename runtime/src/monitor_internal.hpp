#pragma once
// What the monitoring tools share (monitor.cpp: topics/echo/hz/record; view_server.cpp: view):
// SIGINT/SIGTERM handling, the best-effort observer QoS, and sample slots for a message type that
// was found by discovery.

#include <memory>
#include <string>

#include "graph_spec.hpp"
#include "servoflow/monitor.hpp"
#include "transport.hpp"
#include "servoflow/sdk/messages.hpp"
#include "servoflow/sdk/ports.hpp"

namespace servoflow::monitor {

// While alive, SIGINT and SIGTERM set a flag (stop_requested()) instead of killing the process.
class SignalScope {
 public:
  SignalScope();
  ~SignalScope();
  SignalScope(const SignalScope&) = delete;
  SignalScope& operator=(const SignalScope&) = delete;

 private:
  struct Saved;
  std::unique_ptr<Saved> saved_;
};
bool stop_requested();
// Lowers this process to `nice` (never raises it). Call before the transport exists: every thread
// made afterwards (DDS receive threads, drain and HTTP threads) inherits the value.
void yield_cpu_to_graph(int nice);

// The observer's participant settings: discovery servers and the observer identity.
NetworkConfig observer_network(const MonitorOptions& opt);

// Best-effort, a deep queue: an observer never slows a reliable writer down with acknowledgements.
QosSpec observer_qos();
std::unique_ptr<SlotBase> make_slot(MessageType t);
// Sizes of the vectors in a received sample (for field names).
void sizes_of(MessageType t, const SlotBase& s, int& size, int& aux);
// Appends s as a JSON string (quotes, escapes) to out.
void json_string(std::string& out, const std::string& s);

}  // namespace servoflow::monitor
