#pragma once
// From GraphSpec to configured blocks: creates every block from its plugin, binds parameters,
// runs configure() to learn the ports, then validates the wiring (one writer per topic, every
// required input connected, types/sizes/units agree, no algebraic loop) and computes the global
// schedule every process of the graph agrees on.

#include <memory>
#include <string>
#include <vector>

#include "graph_spec.hpp"
#include "plugin_loader.hpp"
#include "servoflow/block.hpp"

namespace servoflow {

class NodeLogger;

struct DeclaredPort {
  PortSpec spec;
  InputBase* input = nullptr;    // exactly one of these is set
  OutputBase* output = nullptr;
  std::string topic;             // from the graph ("" if the graph does not map the port)
  // Inputs: the freshness bound in force (0 = none), and whether it is the drivers' default.
  std::int64_t max_age_ns = 0;
  bool max_age_default = false;
};

// A driver's command input gets this bound when the graph gives none: kDefaultMaxAgePeriods of
// its writer's periods, but at least kDefaultMaxAgeFloorNs (docs/safety.md says why).
constexpr double kDefaultMaxAgePeriods = 5;
constexpr std::int64_t kDefaultMaxAgeFloorNs = 20'000'000;

struct BuiltNode {
  const NodeSpec* spec = nullptr;
  BlockHandle handle;
  std::unique_ptr<NodeLogger> logger;
  std::vector<DeclaredPort> inputs;
  std::vector<DeclaredPort> outputs;
  Role role = Role::generic;
  bool feedthrough = true;
  bool failed = false;           // its plugin, parameters or configure() failed: no further checks
  std::string process;
  int order = 0;                 // position in the global schedule
  std::int64_t min_max_age_ns = 0;  // smallest bound of its inputs (0 = none): the loop-gap rule
};

struct TopicInfo {
  std::string name;
  PortSpec spec;                 // the writer's port
  int writer = -1;               // node index
  std::vector<std::pair<int, int>> readers;  // (node index, input index)
};

struct BuiltGraph {
  GraphSpec spec;
  std::vector<BuiltNode> nodes;  // same order as spec.nodes
  std::vector<TopicInfo> topics;
  std::vector<int> schedule;     // node indices in execution order within an instant
  std::int64_t base_period_ns = 0;
  ~BuiltGraph();
  BuiltGraph() = default;
  BuiltGraph(BuiltGraph&&) = default;
  BuiltGraph& operator=(BuiltGraph&&) = default;

  const TopicInfo* topic(const std::string& name) const;
};

// Throws GraphError with every problem found (and PluginError texts as diagnostics).
BuiltGraph build_graph(GraphSpec spec, PluginRegistry& registry);

// Ports and parameters of a block made with its defaults (for `servoflow plugins`).
struct BlockDescription {
  std::vector<PortSpec> inputs, outputs;
  std::vector<ParamEntry> params;
  Role role = Role::generic;
  bool feedthrough = true;
  std::string configure_error;  // set when defaults alone cannot configure it
};
BlockDescription describe_block(const BlockFactory& factory);

std::string canonical_unit(const std::string& unit);

}  // namespace servoflow
