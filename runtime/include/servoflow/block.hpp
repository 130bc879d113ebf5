#pragma once
// The block contract (see design.md, "The block contract").
//
// Lifecycle, driven by the runtime:
//   declare_params(schema)  point the schema at the parameter struct (defaults = current values)
//   configure(ctx)          parameters are bound: validate them (throw ConfigError with a clear
//                           message), declare ports with sizes and units, allocate everything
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

#include "servoflow/logger.hpp"
#include "servoflow/params.hpp"
#include "servoflow/ports.hpp"
#include "servoflow/status.hpp"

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

// Port declaration, during configure().
class ConfigureContext {
 public:
  virtual ~ConfigureContext() = default;

  template <class T>
  void input(const std::string& name, Input<T>& port, int size, const std::string& unit,
             const std::string& description, bool required = true, int aux_size = 0) {
    PortSpec s{name, MessageTraits<T>::type, size, aux_size, unit, description, required};
    declare_input(s, port);
  }
  template <class T>
  void output(const std::string& name, Output<T>& port, int size, const std::string& unit,
              const std::string& description, int aux_size = 0) {
    PortSpec s{name, MessageTraits<T>::type, size, aux_size, unit, description, true};
    declare_output(s, port);
  }

  virtual const std::string& node_name() const = 0;
  virtual Logger& log() = 0;
  virtual double period() const = 0;  // the block's step, s (known before the run starts)
  // Whether the run follows the wall clock (clock.mode realtime); false in lockstep, where time
  // is simulated and runs as fast as the CPU allows. Hardware blocks refuse lockstep here.
  virtual bool realtime() const { return false; }

 protected:
  virtual void declare_input(const PortSpec& spec, InputBase& port) = 0;
  virtual void declare_output(const PortSpec& spec, OutputBase& port) = 0;
};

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
