#pragma once
// The runtime's entry points, as the `servoflow` CLI and the tests use them. Not part of the
// plugin SDK (and not covered by the plugin ABI version).

#include <cstdint>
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
};

struct RunOptions : GraphOptions {
  std::string process;                  // run only this process's nodes ("" = all)
  std::string record_dir;               // "" = no recording
  std::vector<std::string> record_topics;  // empty = every topic this process writes
  std::string mode;                     // "" = the graph's clock.mode; else lockstep | realtime
  double duration_s = -1;               // < 0 = the graph's clock.duration
  int domain = -1;                      // < 0 = the graph's domain
  bool progress = true;                 // simulated time, real-time factor, ETA (only on a terminal)
  bool realtime_fifo = false;           // SCHED_FIFO for the executor thread
  bool lock_memory = false;             // mlockall
  int cpu = -1;                         // pin the executor thread
  std::string command_line;             // for run.yaml
};

// Per rate group, after a run.
struct GroupStats {
  double rate_hz = 0;
  std::int64_t ticks = 0;
  std::int64_t overruns = 0;            // realtime: a tick finished after the group's next deadline
  double jitter_mean_us = 0, jitter_p99_us = 0, jitter_max_us = 0;  // start lateness
};

struct RunReport {
  int exit_code = kExitOk;
  std::string message;                  // why it stopped
  double simulated_s = 0;
  double wall_s = 0;
  std::vector<GroupStats> groups;
};

RunReport run_graph(const RunOptions& options);
int check_graph(const GraphOptions& options);             // prints diagnostics; exit code
int print_plugins(const std::string& name);               // "" = all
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
