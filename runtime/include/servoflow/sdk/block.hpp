#pragma once
// The block contract.
//
// Lifecycle, driven by the runtime:
//   declare_params(schema)  point the schema at the parameter members (defaults = current values)
//                           with their validators
//   configure(ctx)          parameters are bound and validated: check what validators cannot
//                           (relations between parameters), declare ports with sizes and units,
//                           allocate everything. Any exception (ConfigError, std::invalid_argument
//                           from a component, ...) is reported as the node's configuration error
//   activate()              reset state, enable hardware
//   step(ctx) ...           once per tick of the block's rate group: read inputs, write outputs.
//                           Must not allocate or throw; returns a Status (an escaped exception
//                           faults the node)
//   deactivate()            safe state; called once, in reverse order, however the run ends
//
// A block never picks its thread, rate, topic names or clock: t and dt arrive in StepContext.
//
// direct_feedthrough(): false for blocks whose outputs at a tick do not depend on that tick's
// inputs (a plant publishes its current state, then integrates the command it received). Only such
// blocks may close a feedback loop; the runtime runs them before the blocks that read them.

#include <cstdint>
#include <stdexcept>
#include <string>

#include "servoflow/sdk/logger.hpp"
#include "servoflow/sdk/params.hpp"
#include "servoflow/sdk/ports.hpp"
#include "servoflow/sdk/status.hpp"

namespace servoflow {

// Thrown from configure() for a bad parameter combination; the runtime reports it with the node.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a block is for. Drivers get a safe_state() call on any stop or fault.
enum class Role { generic, trajectory, controller, driver, plant, estimator };

struct StepContext {
  double t = 0.0;          // time of this tick, s (simulated in lockstep, since start in realtime)
  double dt = 0.0;         // the block's period, s
  std::int64_t tick = 0;   // index of this tick of the block's group, from 0
  Logger* log = nullptr;
};

class ConfigureContext;

// Named options of a port being declared, e.g. ctx.input(...).optional(). Each option edits the
// declaration in the context, so a declaration object may also be kept and changed later in
// configure().
template <class T> class InputDeclaration {
 public:
  InputDeclaration(ConfigureContext& ctx, int index) : ctx_(ctx), index_(index) {}
  // The graph may leave the input unconnected (it then never has data). optional(false) keeps it
  // required, for a port whose need depends on the parameters.
  InputDeclaration& optional(bool yes = true);
  // SensorFrame: the number of load cells besides the channels' encoder counts.
  InputDeclaration& load_cells(int n);

 private:
  ConfigureContext& ctx_;
  int index_;
};

template <class T> class OutputDeclaration {
 public:
  OutputDeclaration(ConfigureContext& ctx, int index) : ctx_(ctx), index_(index) {}
  OutputDeclaration& load_cells(int n);

 private:
  ConfigureContext& ctx_;
  int index_;
};

// Port declaration, during configure().
class ConfigureContext {
 public:
  virtual ~ConfigureContext() = default;

  // A required input of `size` channels; its unit must equal the writer's.
  template <class T>
  InputDeclaration<T> input(const std::string& name, Input<T>& port, int size, const std::string& unit,
                            const std::string& description) {
    PortSpec s{name, MessageTraits<T>::type, size, 0, unit, description, true};
    return InputDeclaration<T>(*this, declare_input(s, port));
  }
  template <class T>
  OutputDeclaration<T> output(const std::string& name, Output<T>& port, int size, const std::string& unit,
                              const std::string& description) {
    PortSpec s{name, MessageTraits<T>::type, size, 0, unit, description, true};
    return OutputDeclaration<T>(*this, declare_output(s, port));
  }

  virtual const std::string& node_name() const = 0;
  virtual Logger& log() = 0;
  virtual double period() const = 0;  // the block's step, s (known before the run starts)
  // Whether the run follows the wall clock (clock.mode realtime); false in lockstep, where time
  // is simulated and runs as fast as the CPU allows. Hardware blocks refuse lockstep here.
  virtual bool realtime() const { return false; }

 protected:
  // Each returns the index of the new port among the inputs (outputs) declared so far.
  virtual int declare_input(const PortSpec& spec, InputBase& port) = 0;
  virtual int declare_output(const PortSpec& spec, OutputBase& port) = 0;
  virtual PortSpec& declared_port(bool input, int index) = 0;

  template <class T> friend class InputDeclaration;
  template <class T> friend class OutputDeclaration;
};

template <class T> InputDeclaration<T>& InputDeclaration<T>::optional(bool yes) {
  ctx_.declared_port(true, index_).required = !yes;
  return *this;
}
template <class T> InputDeclaration<T>& InputDeclaration<T>::load_cells(int n) {
  static_assert(MessageTraits<T>::has_aux, "load_cells() applies to SensorFrame ports");
  ctx_.declared_port(true, index_).aux_size = n;
  return *this;
}
template <class T> OutputDeclaration<T>& OutputDeclaration<T>::load_cells(int n) {
  static_assert(MessageTraits<T>::has_aux, "load_cells() applies to SensorFrame ports");
  ctx_.declared_port(false, index_).aux_size = n;
  return *this;
}

class Block {
 public:
  virtual ~Block() = default;

  virtual void declare_params(ParamSchema& /*schema*/) {}
  virtual void configure(ConfigureContext& ctx) = 0;
  virtual void activate() {}
  virtual Status step(const StepContext& ctx) = 0;
  virtual void deactivate() {}

  virtual bool direct_feedthrough() const { return true; }
  virtual Role role() const { return Role::generic; }
  // Drivers: write a zero (safe) command to every output. Called before deactivate() on any
  // stop; the runtime then publishes the outputs once more.
  virtual void safe_state() {}
};

inline const char* role_name(Role r) {
  switch (r) {
    case Role::generic: return "generic";
    case Role::trajectory: return "trajectory";
    case Role::controller: return "controller";
    case Role::driver: return "driver";
    case Role::plant: return "plant";
    case Role::estimator: return "estimator";
  }
  return "?";
}

}  // namespace servoflow
