#include "graph_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <queue>
#include <set>

#include "node_logger.hpp"
#include "param_binder.hpp"

namespace servoflow {

BuiltGraph::~BuiltGraph() = default;

const TopicInfo* BuiltGraph::topic(const std::string& name) const {
  for (const auto& t : topics)
    if (t.name == name) return &t;
  return nullptr;
}

std::string canonical_unit(const std::string& unit) {
  std::string u;
  for (std::size_t i = 0; i < unit.size(); ++i) {
    unsigned char c = static_cast<unsigned char>(unit[i]);
    if (c == ' ') continue;
    if (c == 0xC2 && i + 1 < unit.size() && static_cast<unsigned char>(unit[i + 1]) == 0xB7) {  // U+00B7 middle dot
      u += '*';
      ++i;
      continue;
    }
    u += static_cast<char>(c);
  }
  if (u == "Nm") u = "N*m";
  if (u == "-" || u.empty()) u = "1";
  return u;
}

namespace {

// Collects ports during configure().
class CollectingContext : public ConfigureContext {
 public:
  CollectingContext(const std::string& node, Logger& log, double period, bool realtime,
                    std::vector<DeclaredPort>& in, std::vector<DeclaredPort>& out)
      : node_(node), log_(log), period_(period), realtime_(realtime), in_(in), out_(out) {}
  const std::string& node_name() const override { return node_; }
  Logger& log() override { return log_; }
  double period() const override { return period_; }
  bool realtime() const override { return realtime_; }

 protected:
  int declare_input(const PortSpec& spec, InputBase& port) override {
    check_unique(spec.name);
    in_.push_back(DeclaredPort{spec, &port, nullptr, ""});
    return static_cast<int>(in_.size()) - 1;
  }
  int declare_output(const PortSpec& spec, OutputBase& port) override {
    check_unique(spec.name);
    out_.push_back(DeclaredPort{spec, nullptr, &port, ""});
    return static_cast<int>(out_.size()) - 1;
  }
  PortSpec& declared_port(bool input, int index) override {
    return (input ? in_ : out_)[static_cast<std::size_t>(index)].spec;
  }

 private:
  void check_unique(const std::string& name) {
    for (const auto& p : in_)
      if (p.spec.name == name) throw ConfigError("port '" + name + "' declared twice");
    for (const auto& p : out_)
      if (p.spec.name == name) throw ConfigError("port '" + name + "' declared twice");
    if (name.empty()) throw ConfigError("a port needs a name");
  }
  std::string node_;
  Logger& log_;
  double period_;
  bool realtime_;
  std::vector<DeclaredPort>& in_;
  std::vector<DeclaredPort>& out_;
};

std::vector<std::string> port_names(const std::vector<DeclaredPort>& ports) {
  std::vector<std::string> names;
  for (const auto& p : ports) names.push_back(p.spec.name);
  return names;
}

std::string describe_port(const PortSpec& s) {
  std::string text = std::string(message_type_name(s.type)) + "[" + std::to_string(s.size) + "]";
  if (message_has_aux(s.type)) text += "+" + std::to_string(s.aux_size) + " load cells";
  return text + " in " + canonical_unit(s.unit);
}

std::string ms_text(std::int64_t ns) {
  char b[32];
  std::snprintf(b, sizeof b, "%g ms", static_cast<double>(ns) * 1e-6);
  return b;
}

// Freshness bounds of every input (explicit, node-level or the drivers' default), on_stale and
// guards: only drivers have a safe state; a bound must leave its writer room for one late tick;
// a guard's topics must be JointStates of the driver's size.
void resolve_safety(BuiltGraph& g, Diagnostics& diag) {
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    BuiltNode& bn = g.nodes[i];
    const NodeSpec& ns = *bn.spec;
    const bool driver = bn.role == Role::driver;
    if (!driver && ns.on_stale == OnStale::hold_safe)
      diag.error(ns.on_stale_where, ns.name, "on_stale",
                 "on_stale: hold_safe needs a safe state, and only drivers have one (this is a " +
                     std::string(role_name(bn.role)) + ")");
    if (!driver && ns.guards.any())
      diag.error(ns.guards.where, ns.name, "guards", "guards watch a driver's output; this node is a " +
                                                         std::string(role_name(bn.role)));
    for (auto& in : bn.inputs) {
      if (in.topic.empty()) continue;
      const TopicInfo* t = g.topic(in.topic);
      if (!t || t->writer < 0) continue;
      const std::int64_t wp = g.nodes[static_cast<std::size_t>(t->writer)].spec->period_ns;
      const PortMapping* m = nullptr;
      for (const auto& pm : ns.inputs)
        if (pm.port == in.spec.name) m = &pm;
      const FreshnessSpec& f = m && m->freshness.set() ? m->freshness : ns.freshness;
      if (f.set()) {
        in.max_age_ns = f.max_age_ns > 0 ? f.max_age_ns : std::llround(f.writer_periods * static_cast<double>(wp));
        if (in.max_age_ns < 2 * wp)
          diag.error(f.where, ns.name, "inputs." + in.spec.name + ".max_age",
                     "max_age " + ms_text(in.max_age_ns) + " is less than 2 periods of its writer '" +
                         g.nodes[static_cast<std::size_t>(t->writer)].spec->name + "' (" + ms_text(wp) +
                         "): one late tick would make it stale");
      } else if (driver) {
        in.max_age_ns = std::max<std::int64_t>(std::llround(kDefaultMaxAgePeriods * static_cast<double>(wp)), kDefaultMaxAgeFloorNs);
        in.max_age_default = true;
      }
      if (in.max_age_ns > 0 && (bn.min_max_age_ns == 0 || in.max_age_ns < bn.min_max_age_ns)) bn.min_max_age_ns = in.max_age_ns;
    }
    if (!driver || !ns.guards.any()) continue;
    if (bn.outputs.empty() || bn.outputs.front().spec.type != MessageType::actuator_command) {
      diag.error(ns.guards.where, ns.name, "guards", "guards need the driver's first output to be an ActuatorCommand");
      continue;
    }
    const int size = bn.outputs.front().spec.size;
    auto check_topic = [&](const std::string& topic, const SourceLocation& where, const std::string& key) {
      const TopicInfo* t = g.topic(topic);
      if (!t || t->writer < 0) {
        std::vector<std::string> joint;
        for (const auto& x : g.topics)
          if (x.writer >= 0 && x.spec.type == MessageType::joint_state) joint.push_back(x.name);
        diag.error(where, ns.name, key, "no node writes " + topic + "; " + valid_list(topic, joint));
      } else if (t->spec.type != MessageType::joint_state || t->spec.size != size) {
        diag.error(where, ns.name, key,
                   topic + " is " + describe_port(t->spec) + "; this guard needs JointState[" + std::to_string(size) +
                       "], one channel per output of the driver");
      }
    };
    const GuardsSpec& gs = ns.guards;
    if (gs.stall.on) check_topic(gs.stall.measured, gs.stall.measured_where, "guards.stall.measured");
    if (gs.following_error.on) {
      check_topic(gs.following_error.reference, gs.following_error.reference_where, "guards.following_error.reference");
      check_topic(gs.following_error.measured, gs.following_error.measured_where, "guards.following_error.measured");
    }
  }
}

}  // namespace

BuiltGraph build_graph(GraphSpec spec, PluginRegistry& registry) {
  BuiltGraph g;
  g.spec = std::move(spec);
  Diagnostics diag;
  const std::string& file = g.spec.file;

  // 1. Create, bind and configure every block (also other processes' nodes: their ports define
  //    the edges, and every process must compute the same schedule).
  g.nodes.resize(g.spec.nodes.size());
  for (std::size_t i = 0; i < g.spec.nodes.size(); ++i) {
    const NodeSpec& ns = g.spec.nodes[i];
    BuiltNode& bn = g.nodes[i];
    bn.spec = &ns;
    bn.process = g.spec.process_of(ns.name);
    bn.logger = std::make_unique<NodeLogger>(ns.name);
    try {
      bn.handle = registry.create(ns.plugin);
    } catch (const PluginError& e) {
      diag.error(location_of(file, g.spec.resolved["nodes"][ns.name]["plugin"]), ns.name, "plugin", e.what());
      bn.failed = true;
      continue;
    }
    Block& block = *bn.handle.block;
    ParamSchema schema;
    block.declare_params(schema);
    Diagnostics param_diag;
    bind_params(schema, ns, g.spec, param_diag);
    if (!param_diag.ok()) {
      diag.append(param_diag);
      bn.failed = true;
      continue;
    }
    const bool realtime = g.spec.clock.mode == ClockMode::realtime ||
                          std::count(g.spec.configured_realtime.begin(), g.spec.configured_realtime.end(), ns.name) > 0;
    CollectingContext ctx(ns.name, *bn.logger, ns.period_ns * 1e-9, realtime, bn.inputs,
                          bn.outputs);
    try {
      block.configure(ctx);
    } catch (const std::exception& e) {
      diag.error(ns.where, ns.name, "", std::string("configure failed: ") + e.what());
      bn.failed = true;
      continue;
    }
    bn.role = block.role();
    bn.feedthrough = block.direct_feedthrough();
    for (auto& p : bn.outputs) {
      if (p.spec.size < 0 || p.spec.size > kMaxChannels)
        diag.error(ns.where, ns.name, p.spec.name, "port size " + std::to_string(p.spec.size) + " is outside 0.." +
                                                       std::to_string(kMaxChannels));
      if (p.spec.aux_size < 0 || p.spec.aux_size > kMaxChannels)
        diag.error(ns.where, ns.name, p.spec.name, "load cells " + std::to_string(p.spec.aux_size) + " is outside 0.." +
                                                       std::to_string(kMaxChannels));
    }
  }

  // 2. Map ports to topics; every mapping must name a declared port.
  std::map<std::string, int> topic_index;
  std::set<std::string> unchecked;  // topics touched by a failed node
  auto topic_of = [&](const std::string& name) -> TopicInfo& {
    auto it = topic_index.find(name);
    if (it == topic_index.end()) {
      topic_index[name] = static_cast<int>(g.topics.size());
      g.topics.push_back(TopicInfo{name, {}, -1, {}});
      return g.topics.back();
    }
    return g.topics[static_cast<std::size_t>(it->second)];
  };
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    BuiltNode& bn = g.nodes[i];
    const NodeSpec& ns = *bn.spec;
    if (bn.failed) {  // its topics exist as far as the graph says; their types are unknown
      for (const auto& m : ns.outputs) unchecked.insert(m.topic);
      for (const auto& m : ns.inputs) unchecked.insert(m.topic);
      continue;
    }
    for (const auto& m : ns.outputs) {
      auto it = std::find_if(bn.outputs.begin(), bn.outputs.end(), [&](auto& p) { return p.spec.name == m.port; });
      if (it == bn.outputs.end()) {
        diag.error(m.where, ns.name, "outputs." + m.port,
                   ns.plugin + " has no output '" + m.port + "'; " + valid_list(m.port, port_names(bn.outputs)));
        continue;
      }
      it->topic = m.topic;
      TopicInfo& t = topic_of(m.topic);
      if (t.writer >= 0) {
        diag.error(m.where, ns.name, "outputs." + m.port,
                   "topic " + m.topic + " already has a writer (node '" + g.nodes[t.writer].spec->name +
                       "'); a topic has exactly one writer");
        continue;
      }
      t.writer = static_cast<int>(i);
      t.spec = it->spec;
    }
  }
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    BuiltNode& bn = g.nodes[i];
    if (bn.failed) continue;
    const NodeSpec& ns = *bn.spec;
    for (const auto& m : ns.inputs) {
      auto it = std::find_if(bn.inputs.begin(), bn.inputs.end(), [&](auto& p) { return p.spec.name == m.port; });
      if (it == bn.inputs.end()) {
        diag.error(m.where, ns.name, "inputs." + m.port,
                   ns.plugin + " has no input '" + m.port + "'; " + valid_list(m.port, port_names(bn.inputs)));
        continue;
      }
      it->topic = m.topic;
      topic_of(m.topic).readers.emplace_back(static_cast<int>(i), static_cast<int>(it - bn.inputs.begin()));
    }
    for (const auto& p : bn.inputs)
      if (p.topic.empty() && p.spec.required)
        diag.error(ns.where, ns.name, "inputs." + p.spec.name,
                   "required input is not connected (" + describe_port(p.spec) + ": " + p.spec.description + ")");
  }

  // 3. Every read topic has a writer of the same type, size and unit.
  std::vector<std::string> written;
  for (const auto& t : g.topics)
    if (t.writer >= 0) written.push_back(t.name);
  for (const auto& t : g.topics) {
    if (unchecked.count(t.name)) continue;
    for (const auto& [ni, pi] : t.readers) {
      const BuiltNode& reader = g.nodes[static_cast<std::size_t>(ni)];
      const DeclaredPort& in = reader.inputs[static_cast<std::size_t>(pi)];
      SourceLocation where;
      for (const auto& m : reader.spec->inputs)
        if (m.port == in.spec.name) where = m.where;
      std::string key = "inputs." + in.spec.name;
      if (t.writer < 0) {
        diag.error(where, reader.spec->name, key, "no node writes " + t.name + "; " + valid_list(t.name, written));
        continue;
      }
      const PortSpec& w = t.spec;
      const std::string& writer = g.nodes[static_cast<std::size_t>(t.writer)].spec->name;
      if (w.type != in.spec.type) {
        diag.error(where, reader.spec->name, key,
                   "type mismatch on " + t.name + ": '" + writer + "' writes " + message_type_name(w.type) +
                       ", this input takes " + message_type_name(in.spec.type));
      } else if (w.size != in.spec.size || (message_has_aux(w.type) && w.aux_size != in.spec.aux_size)) {
        diag.error(where, reader.spec->name, key,
                   "size mismatch on " + t.name + ": '" + writer + "' writes " + describe_port(w) +
                       ", this input takes " + describe_port(in.spec));
      } else if (canonical_unit(w.unit) != canonical_unit(in.spec.unit)) {
        diag.error(where, reader.spec->name, key,
                   "unit mismatch on " + t.name + ": '" + writer + "' writes " + canonical_unit(w.unit) +
                       ", this input expects " + canonical_unit(in.spec.unit));
      }
    }
  }
  if (!diag.ok()) throw GraphError(diag);
  resolve_safety(g, diag);
  if (!diag.ok()) throw GraphError(diag);

  // 4. Dependencies within an instant: writer before reader, except into blocks without direct
  //    feedthrough (they read what was there at the start of the instant). A cycle left over is
  //    an algebraic loop.
  const std::size_t n = g.nodes.size();
  std::vector<std::set<std::size_t>> succ(n);
  std::vector<int> indeg(n, 0);
  for (const auto& t : g.topics) {
    for (const auto& [ni, pi] : t.readers) {
      (void)pi;
      auto r = static_cast<std::size_t>(ni);
      auto w = static_cast<std::size_t>(t.writer);
      if (!g.nodes[r].feedthrough) continue;
      if (succ[w].insert(r).second) ++indeg[r];
    }
  }
  std::priority_queue<std::size_t, std::vector<std::size_t>, std::greater<>> ready;
  for (std::size_t i = 0; i < n; ++i)
    if (indeg[i] == 0) ready.push(i);
  std::vector<int> remaining = indeg;
  while (!ready.empty()) {
    std::size_t i = ready.top();
    ready.pop();
    g.nodes[i].order = static_cast<int>(g.schedule.size());
    g.schedule.push_back(static_cast<int>(i));
    for (std::size_t s : succ[i])
      if (--remaining[s] == 0) ready.push(s);
  }
  if (g.schedule.size() != n) {
    // Find one cycle among the nodes left, to name it.
    std::vector<int> state(n, 0);
    std::vector<std::size_t> path;
    std::vector<std::string> cycle;
    std::function<bool(std::size_t)> dfs = [&](std::size_t v) {
      state[v] = 1;
      path.push_back(v);
      for (std::size_t s : succ[v]) {
        if (remaining[s] <= 0) continue;
        if (state[s] == 1) {
          auto it = std::find(path.begin(), path.end(), s);
          for (; it != path.end(); ++it) cycle.push_back(g.nodes[*it].spec->name);
          cycle.push_back(g.nodes[s].spec->name);
          return true;
        }
        if (state[s] == 0 && dfs(s)) return true;
      }
      state[v] = 2;
      path.pop_back();
      return false;
    };
    for (std::size_t i = 0; i < n && cycle.empty(); ++i)
      if (remaining[i] > 0 && state[i] == 0) dfs(i);
    diag.error(g.spec.find_node(cycle.front())->where, "", "",
               "algebraic loop: " + join(cycle, " -> ") +
                   "; every feedback loop needs a block without direct feedthrough (e.g. a plant)");
    throw GraphError(diag);
  }

  // 5. The base tick: every node's period is a multiple of it.
  std::int64_t base = 0;
  for (const auto& ns : g.spec.nodes) base = std::gcd(base, ns.period_ns);
  g.base_period_ns = base > 0 ? base : g.spec.clock.period_ns;
  return g;
}

BlockDescription describe_block(const BlockFactory& factory) {
  BlockDescription d;
  std::unique_ptr<Block> block(factory.create());
  ParamSchema schema;
  block->declare_params(schema);
  d.params = schema.entries();
  for (auto& p : d.params) p.target = nullptr;
  std::vector<DeclaredPort> in, out;
  NodeLogger log(factory.name);
  CollectingContext ctx(factory.name, log, 1e-3, true, in, out);  // describe: as a block would run
  try {
    block->configure(ctx);
  } catch (const std::exception& e) {
    d.configure_error = e.what();
  }
  for (const auto& p : in) d.inputs.push_back(p.spec);
  for (const auto& p : out) d.outputs.push_back(p.spec);
  d.role = block->role();
  d.feedthrough = block->direct_feedthrough();
  return d;
}

}  // namespace servoflow
