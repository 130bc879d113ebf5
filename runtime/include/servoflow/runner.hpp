#pragma once
// The runtime's entry points, as the `servoflow` CLI and the tests use them. Not part of the
// plugin SDK (and not covered by the plugin ABI version).

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace servoflow {

class ParamSchema;

enum ExitCode { kExitOk = 0, kExitError = 1, kExitUsage = 2 };

struct GraphOptions {
  std::string graph_file;
  std::vector<std::string> variants;
  std::vector<std::string> sets;
  // Variant bodies as YAML text ("{nodes: {pid: {plugin: control.relay, ...}}}"), applied after
  // `variants` and before `sets` by the same overlay rules (a changed plugin starts with fresh
  // params, null removes): how a tool substitutes a block without writing a graph file.
  std::vector<std::string> overlays;
};

struct RunOptions : GraphOptions {
  std::string process;                  // run only this process's nodes ("" = all)
  std::string record_dir;               // "" = no recording
  std::string record_format = "csv";    // csv (a file per topic) | mcap (DIR/run.mcap)
  std::vector<std::string> record_topics;  // empty = every topic this process writes
  std::string mode;                     // "" = the graph's clock.mode; else lockstep | realtime
  double duration_s = -1;               // < 0 = the graph's clock.duration
  int domain = -1;                      // < 0 = the graph's domain
  std::vector<std::string> discovery_servers;  // IPv4[:PORT]; empty = the graph's discovery: key
  std::string security_dir;             // servoflow security init folder; "" = the graph's security: key
  bool progress = true;                 // simulated time, real-time factor, ETA (only on a terminal)
  bool realtime_fifo = false;           // SCHED_FIFO for the executor thread
  bool lock_memory = false;             // mlockall
  int cpu = -1;                         // realtime: pin the executor thread; lockstep: the whole process
  std::string command_line;             // for run.yaml
  // false: no DDS participant at all, nothing published (a lockstep run of the whole graph in one
  // process that nobody watches, as the batched experiment runner makes them). Refused with
  // `process`; the recording and the results are the same as with DDS.
  bool dds = true;
  std::string run_yaml_extra;           // top-level YAML keys appended to run.yaml as they are
  // servoflow replay (docs/replay.md): these nodes are built but neither activated nor stepped;
  // every topic they write is published from this recording (a CSV folder or an .mcap) at its
  // recorded stamps, with its recorded seq. Lockstep, the whole graph in this process.
  std::string replay_recording;
  std::vector<std::string> replay_nodes;
};

// Per rate group, after a run.
struct GroupStats {
  double rate_hz = 0;
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;            // realtime: a tick finished after the group's next deadline
  std::int64_t skipped = 0;             // realtime: ticks not run because the loop was a whole tick late
  double jitter_mean_us = 0, jitter_p99_us = 0, jitter_max_us = 0;  // start lateness
};

struct RunReport {
  int exit_code = kExitOk;
  std::string message;                  // why it stopped
  bool interrupted = false;             // by SIGINT or SIGTERM (the exit code stays 0)
  double simulated_s = 0;
  double wall_s = 0;
  double longest_gap_ms = 0;            // realtime: the longest wall time between two executed instants
  std::vector<GroupStats> groups;
};

RunReport run_graph(const RunOptions& options);

// Many runs in one process (the batched experiment runner): the plugin libraries are loaded by
// the first run that needs them and kept for the session; every run builds its graph afresh, so a
// run's results are those of run_graph() in a process of its own. One run at a time.
class RunSession {
 public:
  RunSession();
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;
  RunReport run(const RunOptions& options);

 private:
  struct Plugins;
  std::unique_ptr<Plugins> plugins_;
};

// A graph as built (plugins loaded, parameters bound, ports declared), not run: what a tool needs
// to address a node's ports and parameters.
struct PortInfo {
  std::string port;
  std::string topic;  // "" when the graph leaves the port unmapped
  std::string type;   // JointState, ActuatorCommand, ...
  std::string unit;
  int size = 0;
  bool required = true;
};
struct ParamInfo {
  std::string key;    // dotted ("torque.kp")
  std::string value;  // the bound value as YAML text
  std::string unit;
  std::string description;
};
struct NodeInfo {
  std::string name;
  std::string plugin;
  double period_s = 0;
  std::vector<PortInfo> inputs, outputs;
  std::vector<ParamInfo> params;
  const PortInfo* input(const std::string& port) const;
  const PortInfo* output(const std::string& port) const;
  const ParamInfo* param(const std::string& key) const;
};
struct GraphInfo {
  std::string name;
  std::string file;
  double period_s = 0;    // clock.period
  double duration_s = 0;  // clock.duration
  bool lockstep = true;
  std::vector<NodeInfo> nodes;  // in file order
  const NodeInfo* node(const std::string& name) const;
};
// Throws std::runtime_error with the graph's diagnostics (the text check_graph prints).
GraphInfo describe_graph(const GraphOptions& options);
int check_graph(const GraphOptions& options);             // prints diagnostics; exit code
int print_plugins(const std::string& name);               // "" = all
int print_plugins_markdown();                             // docs/blocks.md: every block, every port and parameter

// This runtime's versions and the files it uses: beside the installed library (PREFIX/lib,
// PREFIX/share/servoflow) or, run from the build tree, the build's folders and the sources.
struct RuntimeInfo {
  std::string version, git_revision, sdk_version;
  unsigned abi_version = 0;
  bool build_tree = false;
  std::string library, view_dir, data_dir;
  std::vector<std::string> plugin_path;  // SERVOFLOW_PLUGIN_PATH's folders, then the runtime's own
};
RuntimeInfo runtime_info();
int print_version();
int print_graph_dot(const GraphOptions& options, const std::string& out_file);

// Every node of a graph (after variants and --set) with its parameters as bound, defaults
// included, each value as the YAML text `servoflow plugins` prints. Builds the graph (plugins
// loaded, configure() run) but activates nothing, so no hardware is opened. Throws
// std::runtime_error (a GraphError) with every problem, as `servoflow check` prints them.
struct NodeParameters {
  std::string name, plugin, role;  // role: driver, estimator, plant, controller, ...
  std::vector<std::pair<std::string, std::string>> values;  // key -> YAML text
  const std::string* find(const std::string& key) const {
    for (const auto& [k, v] : values)
      if (k == key) return &v;
    return nullptr;
  }
};
std::vector<NodeParameters> graph_parameters(const GraphOptions& options);

// Binds `params_yaml`, a YAML map written like a graph node's `params:`, onto `schema` with the
// graph's strict rules and messages; its ${a.b} references resolve into the top-level keys of
// `definitions_file` (and its includes), as in a graph that includes that file. `who` names the
// user in messages ("board-emu --model icasbot"). Throws std::runtime_error (a GraphError) listing
// every problem, each with file:line:col of the offending value.
void bind_params_from_yaml(const ParamSchema& schema, const std::string& params_yaml, const std::string& definitions_file,
                           const std::string& who);

}  // namespace servoflow
