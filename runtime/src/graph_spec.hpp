#pragma once
// A graph file, parsed: what to build, before any plugin is loaded. Includes are merged into
// `definitions` (robot descriptions, referenced from params as ${motors.m1}), variants and
// --set overrides are already applied.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "diagnostics.hpp"

namespace servoflow {

struct QosSpec {
  bool reliable = true;  // control defaults: reliable, keep-last 1
  bool keep_all = false;
  int depth = 1;
  int writer_history = 0;  // samples a writer keeps for repairs to reliable observers (0 = 256)
  // Realtime freshness across processes (docs/safety.md): a DDS deadline and a MANUAL_BY_TOPIC
  // liveliness lease of this length (0 = none, the DDS defaults).
  std::int64_t deadline_ns = 0;
};

// How old an input's sample may be before the runtime calls it stale (docs/safety.md): a
// duration, or a number of its writer's periods. Unset: no bound (drivers get a default).
struct FreshnessSpec {
  std::int64_t max_age_ns = 0;
  double writer_periods = 0;
  SourceLocation where;
  bool set() const { return max_age_ns > 0 || writer_periods > 0; }
};

struct PortMapping {
  std::string port;
  std::string topic;
  SourceLocation where;
  FreshnessSpec freshness;  // inputs only: `inputs: {port: {topic: /t, max_age: 20ms}}`
};

// Guards of a driver node (docs/safety.md), evaluated by the runtime after each of its steps on
// its applied output (first output port) and the topics named here. Each is off when absent.
struct SaturationGuardSpec {
  bool on = false;
  double level = 0;                 // |applied| >= level counts as saturated (the output's unit)
  std::int64_t window_ns = 0;       // over this much of the recent past ...
  double fraction = 0.5;            // ... saturated at least this fraction of the time: fault
  SourceLocation where;
};
struct StallGuardSpec {
  bool on = false;
  std::string measured;             // JointState topic: position of each channel's shaft
  double min_command = 0;           // |applied| >= this counts as commanded
  double min_motion = 0;            // the shaft must move at least this much (measured's unit) ...
  std::int64_t for_ns = 0;          // ... within this long of being commanded
  SourceLocation where, measured_where;
};
struct FollowingErrorGuardSpec {
  bool on = false;
  std::string reference, measured;  // JointState topics, positions compared channel by channel
  double max = 0;                   // |reference - measured| above this ...
  std::int64_t for_ns = 0;          // ... for longer than this: fault
  SourceLocation where, reference_where, measured_where;
};
struct GuardsSpec {
  SaturationGuardSpec saturation;
  StallGuardSpec stall;
  FollowingErrorGuardSpec following_error;
  SourceLocation where;
  bool any() const { return saturation.on || stall.on || following_error.on; }
};

enum class OnStale { fault, hold_safe };

struct NodeSpec {
  std::string name;
  std::string plugin;
  SourceLocation where;         // of the node's key
  YAML::Node params;            // a map, or null for none
  std::vector<PortMapping> inputs;
  std::vector<PortMapping> outputs;
  std::int64_t period_ns = 0;   // after loading: never 0 (the clock period when unset)
  FreshnessSpec freshness;      // node-level max_age: every input without its own
  OnStale on_stale = OnStale::fault;
  SourceLocation on_stale_where;
  GuardsSpec guards;
};

enum class ClockMode { lockstep, realtime };

struct ClockSpec {
  ClockMode mode = ClockMode::lockstep;
  std::int64_t period_ns = 1'000'000;
  std::int64_t duration_ns = 1'000'000'000;
};

// Top-level keys of included files, for ${a.b.c} references in params.
struct Definitions {
  YAML::Node root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> file_of_key;
};

struct GraphSpec {
  std::string name;
  std::string file;
  ClockSpec clock;
  std::vector<NodeSpec> nodes;  // in file order (ties in the schedule are broken by it)
  std::vector<std::pair<std::string, std::vector<std::string>>> processes;
  QosSpec default_qos;
  std::map<std::string, QosSpec> topic_qos;
  int domain = 0;
  std::vector<std::string> discovery_servers;  // discovery: {server: ...}; empty = multicast
  std::string security_dir;                    // security: {dir: ...}, resolved against the file
  Definitions definitions;
  YAML::Node resolved;          // the graph after variants and overrides, for run.yaml
  // servoflow replay of a realtime graph in lockstep: these nodes (the replaced ones, never
  // activated) are configured as in the realtime run, so a hardware block declares its ports.
  std::vector<std::string> configured_realtime;

  const NodeSpec* find_node(const std::string& name) const;
  // Process that runs `node` ("" when the graph has no processes map).
  std::string process_of(const std::string& node) const;
};

struct LoadOptions {
  std::vector<std::string> variants;  // applied in order
  std::vector<std::string> sets;      // "node.param=value" / "clock.key=value", YAML-typed values
  std::vector<std::string> overlays;  // YAML text of variant bodies ({nodes: {...}}), after the variants
};

// Parses and checks the file's structure; throws GraphError listing every problem found.
// A YAML shape no check anticipated is reported as kUnexpectedStructure + yaml-cpp's message.
inline const std::string kUnexpectedStructure = "unexpected structure: ";
GraphSpec load_graph(const std::string& path, const LoadOptions& options = {});

// The top-level keys of `path` and of what it includes, as a graph that includes it sees them;
// problems go to `diag`.
Definitions load_definitions(const std::string& path, Diagnostics& diag);

// What a "${a.b.0}" scalar names in the definitions, following chains of references (map keys and
// list indices); `n` itself when it is no reference, an undefined node when it names nothing.
YAML::Node resolve_reference(const Definitions& defs, const YAML::Node& n, int depth = 0);

// "1ms", "0.2 s", "5" (seconds) -> ns; "10kHz", "100 Hz", "1000" -> period in ns. false on junk.
bool parse_duration_ns(const std::string& text, std::int64_t& ns);
bool parse_rate_period_ns(const std::string& text, std::int64_t& ns);
// max_age: a duration ("20ms") or "N periods" (N > 0, of the writer). false on junk.
bool parse_max_age(const std::string& text, FreshnessSpec& out);

SourceLocation location_of(const std::string& file, const YAML::Node& node);

}  // namespace servoflow
