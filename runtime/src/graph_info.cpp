// describe_graph: a built (not run) graph's nodes, ports and bound parameters, for tools such as
// `servoflow tune` that address a node's ports and parameters by name.

#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "graph_builder.hpp"
#include "node_logger.hpp"
#include "servoflow/runner.hpp"

namespace servoflow {

GraphSpec load_for_run(const GraphOptions& opt);

namespace {

template <class T>
const T* find_by(const std::vector<T>& v, const std::string& key, std::string T::*member) {
  for (const auto& x : v)
    if (x.*member == key) return &x;
  return nullptr;
}

PortInfo port_info(const DeclaredPort& p) {
  PortInfo i;
  i.port = p.spec.name;
  i.topic = p.topic;
  i.type = message_type_name(p.spec.type);
  i.unit = p.spec.unit;
  i.size = p.spec.size;
  i.required = p.spec.required;
  return i;
}

}  // namespace

const PortInfo* NodeInfo::input(const std::string& port) const { return find_by(inputs, port, &PortInfo::port); }
const PortInfo* NodeInfo::output(const std::string& port) const { return find_by(outputs, port, &PortInfo::port); }
const ParamInfo* NodeInfo::param(const std::string& key) const { return find_by(params, key, &ParamInfo::key); }
const NodeInfo* GraphInfo::node(const std::string& name) const { return find_by(nodes, name, &NodeInfo::name); }

GraphInfo describe_graph(const GraphOptions& options) {
  PluginRegistry registry;
  BuiltGraph g;
  try {
    g = build_graph(load_for_run(options), registry);
  } catch (const GraphError& e) {
    throw std::runtime_error(e.what());
  }
  GraphInfo info;
  info.name = g.spec.name;
  info.file = g.spec.file;
  info.period_s = static_cast<double>(g.spec.clock.period_ns) * 1e-9;
  info.duration_s = static_cast<double>(g.spec.clock.duration_ns) * 1e-9;
  info.lockstep = g.spec.clock.mode == ClockMode::lockstep;
  for (const BuiltNode& n : g.nodes) {
    NodeInfo ni;
    ni.name = n.spec->name;
    ni.plugin = n.spec->plugin;
    ni.period_s = static_cast<double>(n.spec->period_ns) * 1e-9;
    for (const auto& p : n.inputs) ni.inputs.push_back(port_info(p));
    for (const auto& p : n.outputs) ni.outputs.push_back(port_info(p));
    // Declaring the schema again points it at the bound members: its default texts are the
    // values the block now holds.
    if (n.handle.block) {
      ParamSchema schema;
      n.handle.block->declare_params(schema);
      for (const auto& e : schema.entries()) ni.params.push_back({e.key, e.default_text, e.unit, e.description});
    }
    info.nodes.push_back(std::move(ni));
  }
  return info;
}

}  // namespace servoflow
