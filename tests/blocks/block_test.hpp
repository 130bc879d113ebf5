#pragma once
// Helpers shared by the block tests: the harness on the build's plugins, and messages filled
// from lists.

#include <gtest/gtest.h>

#include <time.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "process.hpp"
#include "servoflow/testing/block_harness.hpp"

namespace servoflow::test {

using testing::BlockHarness;

inline BlockHarness plugin_block(const std::string& name) { return BlockHarness::load(name, {SERVOFLOW_PLUGIN_DIR}); }
// A hardware block, configured as in a realtime run (they refuse lockstep graphs).
inline BlockHarness board_block(const std::string& name) {
  BlockHarness h = plugin_block(name);
  h.realtime();
  return h;
}

// A message for `port` with the given values on the first entries of `field`.
template <class V> void fill(V& v, std::initializer_list<double> values) {
  int i = 0;
  for (double x : values) v[i++] = static_cast<typename V::Scalar>(x);
}

// An ActuatorCommand for input `port` with the given values on its first channels.
inline ActuatorCommand actuator(const BlockHarness& h, const std::string& port, std::initializer_list<double> values) {
  ActuatorCommand m = h.message<ActuatorCommand>(port);
  fill(m.value, values);
  return m;
}

// `servoflow board-emu ARGS` on a pseudo-terminal; `device` is its path ("" if it did not start).
struct BoardEmulator {
  explicit BoardEmulator(std::vector<std::string> args)
      : proc([&] {
          args.insert(args.begin(), {SERVOFLOW_BINARY, "board-emu"});
          return args;
        }()) {
    if (!proc.wait_for_stdout_line(device, 10000)) device.clear();
  }
  Process proc;
  std::string device;
};

// Seconds on the monotonic clock: a board block refuses a t ahead of the wall clock.
inline double wall_s() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace servoflow::test
