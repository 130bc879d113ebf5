#pragma once
// Monitoring tools: watch any servoflow graph on a DDS domain from another process, without
// compiling anything per topic (the message type is found by discovery). Used by the CLI's
// topics, echo, hz, record and view commands. Each function prints to stdout (view: serves a web
// page) and returns an exit code.

#include <cstddef>
#include <string>
#include <vector>

namespace servoflow {

struct MonitorOptions {
  int domain = 0;
  double discovery_s = 1.5;  // how long to wait for writers to be discovered
  // The observer's CPU priority below the graph's (0 = the same): on a machine with few cores an
  // observer at the loop's priority takes its time slices (record --all at nice 0: 43 % of the
  // 10 kHz deadlines of motor_pid missed; see the README's monitoring table).
  int nice = 10;
  std::vector<std::string> discovery_servers;  // IPv4[:PORT] of discovery servers; empty = multicast
  std::string security_dir;  // credentials of `servoflow security init`: the observer identity is used
};

// Every servoflow topic with its type, writers and readers (participant @ host) and measured rate.
int print_topics(const MonitorOptions& opt, double measure_s);

struct EchoOptions : MonitorOptions {
  std::string topic;
  long count = -1;        // stop after this many samples (< 0: until SIGINT)
  std::string field;      // print only "t value" of this field (e.g. position.1)
  bool json = false;      // JSON lines instead of YAML-like blocks
};
int echo_topic(const EchoOptions& opt);

struct HzOptions : MonitorOptions {
  std::string topic;
  double window_s = 5.0;  // report every window; stop after one window unless `repeat`
  bool repeat = false;
};
int hz_topic(const HzOptions& opt);

struct RecordOptions : MonitorOptions {
  std::vector<std::string> topics;  // empty with all = every servoflow topic with a writer
  bool all = false;
  std::string out_dir;
  std::string format = "csv";       // csv (a file per topic) | mcap (out_dir/run.mcap)
  double duration_s = -1;           // < 0: until SIGINT
  std::string command_line;
};
int record_topics(const RecordOptions& opt);

// A web page on this machine: the graphs on the domain (participants, nodes, topics with type,
// measured rate and state) and live plots of chosen topic fields over a sliding window. The
// server keeps one bounded ring per topic (best-effort readers; at most ~2 MB each) and sends the
// browser at most max_points points per window. Runs until SIGINT/SIGTERM.
struct ViewOptions : MonitorOptions {
  int port = 8080;                 // 0: any free port (the URL is printed on stderr)
  std::string bind = "127.0.0.1";  // loopback by default: the page has no authentication
  double window_s = 10.0;          // history kept per topic, and the plots' time span
  // Topics a page plots are always read. The others: "survey" = 1 s out of every 10 s (rates,
  // writer nodes, liveness at a tenth of the cost), "all" = always, "plotted" = never.
  std::string watch = "survey";
  std::string assets_dir;          // page and uPlot; "" = $SERVOFLOW_VIEW_DIR, build tree, install tree
};
int view_graphs(const ViewOptions& opt);

// The Foxglove WebSocket protocol (foxglove.websocket.v1) over the domain's servoflow topics:
// Foxglove or Lichtblick connects to ws://bind:port and shows any topic live (CDR with the
// ros2msg schemas of MCAP recordings; timestamps are the graph's clock). Until SIGINT/SIGTERM.
struct BridgeOptions : MonitorOptions {
  int port = 8765;                 // Foxglove's default; 0: any free port (printed on stderr)
  std::string bind = "127.0.0.1";  // loopback by default: the protocol has no authentication
  std::size_t client_queue_bytes = 4u << 20;  // a client's send buffer; beyond it messages are dropped
};
int bridge_topics(const BridgeOptions& opt);

}  // namespace servoflow
