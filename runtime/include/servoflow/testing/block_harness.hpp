#pragma once
// A block under test without middleware: made by name through the real plugin loader (the
// plugin's .so) or from a class linked into the test, configured from a YAML parameter snippet
// with the graph's own binder (same validators, same messages), stepped at a given t and dt with
// inputs set by hand, its outputs and their freshness read back, and every step's heap
// allocations counted (interposed malloc: a block's code in any library of the process counts).
//
//   auto h = servoflow::testing::BlockHarness::load("control.pid");
//   h.configure("{kp: 2.0, output_unit: V}");
//   h.activate();
//   JointState r = h.message<JointState>("reference");
//   r.position[0] = 1.0;
//   h.set_input("reference", r);
//   h.set_input("measured", h.message<JointState>("measured"));
//   EXPECT_TRUE(h.step(0.0, 1e-3).is_ok());
//   EXPECT_EQ(h.allocations(), 0);
//   EXPECT_DOUBLE_EQ(h.output<ActuatorCommand>("command").value[0], 2.0);
//
// Link servoflow::testing (a static library: the allocation counter must be in the executable).
// A graph's executor publishes each output after every successful step; the harness does the
// same (output_seq() counts them), and an input reads new_data once after each set_input().

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "servoflow/sdk/block.hpp"

namespace servoflow::testing {

// Configuration or use errors; what() is the text a graph would print (file:line:col, node, key).
class HarnessError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Heap allocations (malloc, calloc, realloc, aligned allocations, and operator new through them)
// made by this thread while a Scope is alive.
class AllocationCounter {
 public:
  class Scope {
   public:
    Scope();
    ~Scope();
    long count() const;
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    long start_;
  };
};

class BlockHarness {
 public:
  // Block `name` ("family.block") from libservoflow_family.so, found along `search_path`
  // (empty: SERVOFLOW_PLUGIN_PATH, then the plugin folder beside libservoflow).
  static BlockHarness load(const std::string& name, const std::vector<std::string>& search_path = {});
  // A block compiled into the test; `name` is used in messages as the node and plugin name.
  template <class B> static BlockHarness of(const std::string& name = "block") {
    return BlockHarness(std::unique_ptr<Block>(new B()), name);
  }
  BlockHarness(std::unique_ptr<Block> block, const std::string& name);
  BlockHarness(BlockHarness&&) noexcept;
  BlockHarness& operator=(BlockHarness&&) noexcept;
  ~BlockHarness();

  // Binds `params_yaml` (a map written as a graph node's `params:`; its errors are located as
  // "<params>:LINE:COL") and runs configure() with the block's period. ${a.b} references resolve
  // into `definitions_file` (a robot file), as in a graph that includes it. Throws HarnessError.
  // configure() as in a realtime run (ConfigureContext::realtime(); default lockstep): hardware
  // blocks refuse to be configured in lockstep.
  BlockHarness& realtime(bool on = true);
  BlockHarness& configure(const std::string& params_yaml = "{}", double period = 1e-3,
                          const std::string& definitions_file = "");
  // The error configure() would throw, or "" when it succeeds (the block is then configured).
  std::string configure_error(const std::string& params_yaml, double period = 1e-3,
                              const std::string& definitions_file = "");

  void activate();
  void deactivate();
  void safe_state();

  const std::vector<PortSpec>& inputs() const;
  const std::vector<PortSpec>& outputs() const;
  const PortSpec& input_spec(const std::string& port) const;
  const PortSpec& output_spec(const std::string& port) const;

  // A zero message sized for the port (channels and load cells).
  template <class T> T message(const std::string& port) const {
    T m;
    const PortSpec& s = spec_of(port, MessageTraits<T>::type);
    resize_message(m, s.size, s.aux_size);
    return m;
  }
  // Writes one sample into the input (connecting it first, like a graph that maps the port).
  template <class T> void set_input(const std::string& port, const T& value) {
    write_input(port, MessageTraits<T>::type, &value);
  }
  // Connects an input without writing to it (a mapped topic whose writer has not published).
  void connect(const std::string& port);

  // One step at time t with period dt; publishes the outputs when it returns ok.
  Status step(double t, double dt);
  // The next tick: t = tick * period, dt = period (the period given to configure()).
  Status step();
  long allocations() const { return allocations_; }  // during the last step()
  std::int64_t ticks() const;

  template <class T> const T& output(const std::string& port) const {
    return *static_cast<const T*>(read_output(port, MessageTraits<T>::type));
  }
  std::uint64_t output_seq(const std::string& port) const;  // publications so far, 0 = none

  // What the block logged (configure, activate, step, deactivate), "level: text" per line.
  const std::vector<std::string>& log() const;
  Block& block();

 private:
  struct State;
  BlockHarness();
  const PortSpec& spec_of(const std::string& port, MessageType type) const;
  void write_input(const std::string& port, MessageType type, const void* value);
  const void* read_output(const std::string& port, MessageType type) const;

  std::unique_ptr<State> state_;
  long allocations_ = 0;
};

}  // namespace servoflow::testing
