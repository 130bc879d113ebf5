// mylib.lowpass through the block harness: the exact step response of the sampled first-order
// filter, y_k = (1 - a^(k+1)) u with a = exp(-2 pi fc T), on each field of either message type.
#include <gtest/gtest.h>

#include <cmath>

#include "mylib/filters.hpp"
#include "servoflow/testing/block_harness.hpp"

using servoflow::ActuatorCommand;
using servoflow::JointState;
using servoflow::MessageType;
using servoflow::testing::BlockHarness;

namespace {

constexpr double kT = 1e-3;

TEST(LowPass, StepResponseOfACommandIsOneMinusAToTheKPlusOne) {
  BlockHarness h = BlockHarness::load("mylib.lowpass", {MYLIB_PLUGIN_DIR});
  h.configure("{channels: 2, cutoff_hz: 20}", kT);
  h.activate();
  const double a = std::exp(-mylib::kTwoPi * 20 * kT);
  ActuatorCommand in = h.message<ActuatorCommand>("in");
  in.value << 1.5, -2.0;
  for (int k = 0; k < 100; ++k) {
    h.set_input("in", in);
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_EQ(h.allocations(), 0);
    const ActuatorCommand& y = h.output<ActuatorCommand>("out");
    EXPECT_NEAR(y.value[0], 1.5 * (1 - std::pow(a, k + 1)), 1e-12) << k;
    EXPECT_NEAR(y.value[1], -2.0 * (1 - std::pow(a, k + 1)), 1e-12) << k;
  }
}

TEST(LowPass, JointStateFiltersEveryFieldAndCanStartSettled) {
  BlockHarness h = BlockHarness::load("mylib.lowpass", {MYLIB_PLUGIN_DIR});
  h.configure("{message: joint_state, cutoff_hz: 5, initial: input, unit: rad}", kT);
  EXPECT_EQ(h.input_spec("in").type, MessageType::joint_state);
  h.activate();
  const double a = std::exp(-mylib::kTwoPi * 5 * kT);
  JointState in = h.message<JointState>("in");
  in.position[0] = 0.3, in.velocity[0] = -1.0, in.acceleration[0] = 2.0, in.effort[0] = 4.0;
  h.set_input("in", in);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_DOUBLE_EQ(h.output<JointState>("out").position[0], 0.3);  // started at the first sample
  in.position[0] = 1.3;  // a step of 1 on the position only
  for (int k = 0; k < 10; ++k) {
    h.set_input("in", in);
    ASSERT_TRUE(h.step().is_ok());
  }
  const JointState& y = h.output<JointState>("out");
  EXPECT_NEAR(y.position[0], 0.3 + (1 - std::pow(a, 10)), 1e-12);
  EXPECT_NEAR(y.velocity[0], -1.0, 1e-12);
  EXPECT_NEAR(y.effort[0], 4.0, 1e-12);
  EXPECT_NE(h.configure_error("{message: jointstate}").find("did you mean 'joint_state'?"), std::string::npos);
}

}  // namespace
