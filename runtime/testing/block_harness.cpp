// The block harness (servoflow/testing/block_harness.hpp): the runtime's own plugin loader and
// parameter binder around one block, with slots the test writes and reads instead of topics.

#include "servoflow/testing/block_harness.hpp"

#include <functional>
#include <utility>

#include "diagnostics.hpp"
#include "param_binder.hpp"
#include "plugin_loader.hpp"

namespace servoflow::testing {

namespace {

const char* level_name(Logger::Level l) {
  switch (l) {
    case Logger::Level::debug: return "debug";
    case Logger::Level::info: return "info";
    case Logger::Level::warn: return "warn";
    case Logger::Level::error: return "error";
  }
  return "?";
}

class CollectingLogger : public Logger {
 public:
  void log(Level level, const std::string& message) override { lines.push_back(std::string(level_name(level)) + ": " + message); }
  std::vector<std::string> lines;
};

std::unique_ptr<SlotBase> make_slot(const PortSpec& s) {
  return visit_message_type(s.type, [&](auto tag) -> std::unique_ptr<SlotBase> {
    auto slot = std::make_unique<Slot<typename decltype(tag)::type>>();
    resize_message(slot->value, s.size, s.aux_size);
    return slot;
  });
}

struct Port {
  PortSpec spec;
  InputBase* input = nullptr;
  OutputBase* output = nullptr;
  std::unique_ptr<SlotBase> slot;  // inputs: null until connected
};

// Ports as configure() declares them, with the builder's checks.
class HarnessContext : public ConfigureContext {
 public:
  HarnessContext(const std::string& node, Logger& log, double period, bool realtime, std::vector<Port>& in,
                 std::vector<Port>& out)
      : node_(node), log_(log), period_(period), realtime_(realtime), in_(in), out_(out) {}
  bool realtime() const override { return realtime_; }
  const std::string& node_name() const override { return node_; }
  Logger& log() override { return log_; }
  double period() const override { return period_; }

 protected:
  int declare_input(const PortSpec& spec, InputBase& port) override {
    check(spec);
    in_.push_back(Port{spec, &port, nullptr, nullptr});
    return static_cast<int>(in_.size()) - 1;
  }
  int declare_output(const PortSpec& spec, OutputBase& port) override {
    check(spec);
    out_.push_back(Port{spec, nullptr, &port, nullptr});
    return static_cast<int>(out_.size()) - 1;
  }
  PortSpec& declared_port(bool input, int index) override {
    return (input ? in_ : out_)[static_cast<std::size_t>(index)].spec;
  }

 private:
  void check(const PortSpec& spec) {
    if (spec.name.empty()) throw ConfigError("a port needs a name");
    for (const auto* ports : {&in_, &out_})
      for (const auto& p : *ports)
        if (p.spec.name == spec.name) throw ConfigError("port '" + spec.name + "' declared twice");
    if (spec.size < 0 || spec.size > kMaxChannels)
      throw ConfigError("port '" + spec.name + "': size " + std::to_string(spec.size) + " is outside 0.." +
                        std::to_string(kMaxChannels));
  }
  std::string node_;
  Logger& log_;
  double period_;
  bool realtime_;
  std::vector<Port>& in_;
  std::vector<Port>& out_;
};

}  // namespace

struct BlockHarness::State {
  std::string name;
  std::function<BlockHandle()> make;  // a fresh block for each configure(); empty = the given one only
  BlockHandle handle;
  bool configured_once = false;
  bool configured = false;
  CollectingLogger logger;
  std::vector<Port> inputs, outputs;
  std::vector<PortSpec> input_specs, output_specs;
  double period = 1e-3;
  bool realtime = false;  // what configure() tells the block
  StepContext ctx;

  Port& port(std::vector<Port>& ports, const std::string& name, const char* kind) {
    for (auto& p : ports)
      if (p.spec.name == name) return p;
    std::vector<std::string> names;
    for (const auto& p : ports) names.push_back(p.spec.name);
    throw HarnessError(this->name + " has no " + kind + " '" + name + "'; " + valid_list(name, names));
  }
  Block& block() {
    if (!handle.block) throw HarnessError(name + ": no block (the harness was moved from)");
    return *handle.block;
  }
  void require_configured() const {
    if (!configured) throw HarnessError(name + ": configure() has not succeeded");
  }
};

BlockHarness::BlockHarness() : state_(std::make_unique<State>()) {}

BlockHarness::BlockHarness(std::unique_ptr<Block> block, const std::string& name) : BlockHarness() {
  state_->name = name;
  state_->handle.block = std::move(block);
}

BlockHarness::BlockHarness(BlockHarness&&) noexcept = default;
BlockHarness& BlockHarness::operator=(BlockHarness&&) noexcept = default;
BlockHarness::~BlockHarness() = default;

BlockHarness BlockHarness::load(const std::string& name, const std::vector<std::string>& search_path) {
  auto registry = std::make_shared<PluginRegistry>(search_path.empty() ? PluginRegistry().search_path() : search_path);
  BlockHarness h;
  h.state_->name = name;
  h.state_->make = [registry, name] { return registry->create(name); };
  try {
    h.state_->handle = h.state_->make();
  } catch (const PluginError& e) {
    throw HarnessError(e.what());
  }
  return h;
}

std::string BlockHarness::configure_error(const std::string& params_yaml, double period, const std::string& definitions_file) {
  try {
    configure(params_yaml, period, definitions_file);
  } catch (const HarnessError& e) {
    return e.what();
  }
  return "";
}

BlockHarness& BlockHarness::realtime(bool on) {
  state_->realtime = on;
  return *this;
}

BlockHarness& BlockHarness::configure(const std::string& params_yaml, double period, const std::string& definitions_file) {
  State& s = *state_;
  if (s.configured_once) {
    if (!s.make) throw HarnessError(s.name + ": a harness made from a block instance configures it once");
    s.handle = s.make();  // as a graph does: a fresh block, its members at their defaults
  }
  s.configured_once = true;
  s.configured = false;
  s.inputs.clear();
  s.outputs.clear();
  s.input_specs.clear();
  s.output_specs.clear();
  s.logger.lines.clear();
  s.period = period;
  s.ctx = StepContext{};
  s.ctx.log = &s.logger;
  Block& b = s.block();
  ParamSchema schema;
  b.declare_params(schema);
  Diagnostics diag;
  const SourceLocation where{"<params>", 0, 0};
  bind_params_text(schema, params_yaml, ParamsSource{"<params>", s.name, s.name, definitions_file, where}, diag);
  if (!diag.ok()) throw HarnessError(diag.format());
  HarnessContext ctx(s.name, s.logger, period, s.realtime, s.inputs, s.outputs);
  try {
    b.configure(ctx);
  } catch (const std::exception& e) {
    diag.error(where, s.name, "", std::string("configure failed: ") + e.what());
    throw HarnessError(diag.format());
  }
  for (auto& p : s.outputs) {
    p.slot = make_slot(p.spec);
    p.output->bind(p.slot.get());
    s.output_specs.push_back(p.spec);
  }
  for (auto& p : s.inputs) {
    if (p.spec.required) connect(p.spec.name);
    s.input_specs.push_back(p.spec);
  }
  s.configured = true;
  return *this;
}

void BlockHarness::connect(const std::string& port) {
  Port& p = state_->port(state_->inputs, port, "input");
  if (p.slot) return;
  p.slot = make_slot(p.spec);
  p.input->bind(p.slot.get());
}

void BlockHarness::activate() {
  state_->require_configured();
  state_->block().activate();
}
void BlockHarness::deactivate() { state_->block().deactivate(); }
void BlockHarness::safe_state() { state_->block().safe_state(); }

const std::vector<PortSpec>& BlockHarness::inputs() const { return state_->input_specs; }
const std::vector<PortSpec>& BlockHarness::outputs() const { return state_->output_specs; }

const PortSpec& BlockHarness::input_spec(const std::string& port) const {
  return state_->port(state_->inputs, port, "input").spec;
}
const PortSpec& BlockHarness::output_spec(const std::string& port) const {
  return state_->port(state_->outputs, port, "output").spec;
}

const PortSpec& BlockHarness::spec_of(const std::string& port, MessageType type) const {
  for (auto* ports : {&state_->inputs, &state_->outputs})
    for (const auto& p : *ports)
      if (p.spec.name == port) {
        if (p.spec.type != type)
          throw HarnessError("port '" + port + "' of " + state_->name + " carries " + message_type_name(p.spec.type) +
                             ", not " + message_type_name(type));
        return p.spec;
      }
  throw HarnessError(state_->name + " has no port '" + port + "'");
}

void BlockHarness::write_input(const std::string& port, MessageType type, const void* value) {
  const PortSpec& spec = spec_of(port, type);
  connect(port);
  Port& p = state_->port(state_->inputs, port, "input");
  visit_message_type(type, [&](auto tag) {
    using T = typename decltype(tag)::type;
    const T& v = *static_cast<const T*>(value);
    // A sample of another size than the port's would be read out of bounds by the block.
    for_each_field(v, [&](const char* field, const auto& f, FieldSize kind) {
      const int want = kind == FieldSize::aux ? spec.aux_size : spec.size;
      if (f.size() != want)
        throw HarnessError("input '" + port + "': field " + field + " has " + std::to_string(f.size()) +
                           " entries, the port " + std::to_string(want) + " (use message<T>(port))");
    });
    static_cast<Slot<T>&>(*p.slot).value = v;
  });
  p.slot->seq += 1;
  p.slot->stamp_ns = static_cast<std::int64_t>(state_->ctx.t * 1e9);
}

Status BlockHarness::step(double t, double dt) {
  State& s = *state_;
  s.require_configured();
  s.ctx.t = t;
  s.ctx.dt = dt;
  Status st = Status::ok();
  long n = 0;
  try {
    AllocationCounter::Scope count;
    st = s.block().step(s.ctx);
    n = count.count();
  } catch (const std::exception& e) {
    throw HarnessError(s.name + ": step() threw at t = " + std::to_string(t) + ": " + e.what());
  }
  allocations_ = n;
  if (st.is_ok()) {
    for (auto& p : s.outputs) {
      p.slot->seq += 1;
      p.slot->stamp_ns = static_cast<std::int64_t>(t * 1e9);
    }
  }
  ++s.ctx.tick;
  return st;
}

Status BlockHarness::step() {
  const double t = static_cast<double>(state_->ctx.tick) * state_->period;
  return step(t, state_->period);
}

std::int64_t BlockHarness::ticks() const { return state_->ctx.tick; }

const void* BlockHarness::read_output(const std::string& port, MessageType type) const {
  spec_of(port, type);
  const Port& p = state_->port(state_->outputs, port, "output");
  return visit_message_type(type, [&](auto tag) -> const void* {
    return &static_cast<const Slot<typename decltype(tag)::type>&>(*p.slot).value;
  });
}

std::uint64_t BlockHarness::output_seq(const std::string& port) const {
  return state_->port(state_->outputs, port, "output").slot->seq;
}

const std::vector<std::string>& BlockHarness::log() const { return state_->logger.lines; }
Block& BlockHarness::block() { return state_->block(); }

}  // namespace servoflow::testing
