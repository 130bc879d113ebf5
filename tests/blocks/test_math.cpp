// The math family through the harness: each operation exactly (they are exact in floating
// point: products, sums, comparisons), units following the parameters, channel routing with its
// sizes, the validators' messages, and no allocation in step().

#include <cmath>
#include <limits>

#include "block_test.hpp"

namespace servoflow::test {
namespace {

const ChannelVector& out(const BlockHarness& h) { return h.output<ActuatorCommand>("out").value; }

TEST(MathGain, PerChannelAndMatrixWithTheirUnits) {
  auto h = plugin_block("math.gain");
  h.configure("{channels: 2, gains: [2.5, -4], input_unit: rad, output_unit: V}");
  EXPECT_EQ(h.input_spec("in").unit, "rad");
  EXPECT_EQ(h.output_spec("out").unit, "V");
  h.set_input("in", actuator(h, "in", {0.3, 0.7}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_EQ(out(h)[0], 2.5 * 0.3);
  EXPECT_EQ(out(h)[1], -4 * 0.7);

  auto m = plugin_block("math.gain");
  m.configure("{matrix: [[1, 2], [3, 4], [5, 6]]}");
  EXPECT_EQ(m.input_spec("in").size, 2);
  EXPECT_EQ(m.output_spec("out").size, 3);
  m.set_input("in", actuator(m, "in", {0.5, -1.0}));
  ASSERT_TRUE(m.step().is_ok());
  EXPECT_EQ(m.allocations(), 0);
  ASSERT_EQ(out(m).size(), 3);
  EXPECT_EQ(out(m)[0], 0.5 - 2.0);
  EXPECT_EQ(out(m)[1], 1.5 - 4.0);
  EXPECT_EQ(out(m)[2], 2.5 - 6.0);
  EXPECT_NE(plugin_block("math.gain").configure_error("{matrix: [[1, 2], [3]]}").find("row 1 has 1 numbers"),
            std::string::npos);
  EXPECT_NE(plugin_block("math.gain").configure_error("{channels: 3, gains: [1, 2]}").find("key 'gains'"),
            std::string::npos);
}

TEST(MathGain, EveryFieldOfAJointState) {
  auto h = plugin_block("math.gain");
  h.configure("{gain: 3, message: joint_state}");
  JointState x = h.message<JointState>("in");
  x.position[0] = 1;
  x.velocity[0] = 2;
  x.acceleration[0] = 3;
  x.effort[0] = 4;
  h.set_input("in", x);
  ASSERT_TRUE(h.step().is_ok());
  const JointState& y = h.output<JointState>("out");
  EXPECT_EQ(y.position[0], 3);
  EXPECT_EQ(y.velocity[0], 6);
  EXPECT_EQ(y.acceleration[0], 9);
  EXPECT_EQ(y.effort[0], 12);
}

TEST(MathSum, SignedSumOverThreeInputs) {
  auto h = plugin_block("math.sum");
  h.configure("{channels: 2, signs: \"+-+\", unit: V}");
  ASSERT_EQ(h.inputs().size(), 3u);
  h.set_input("in0", actuator(h, "in0", {1.0, 2.0}));
  h.set_input("in1", actuator(h, "in1", {0.25, -3.0}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(out(h)[0], 0.0);  // in2 has no data yet: nothing summed
  h.set_input("in2", actuator(h, "in2", {10.0, 0.5}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_EQ(out(h)[0], 1.0 - 0.25 + 10.0);
  EXPECT_EQ(out(h)[1], 2.0 + 3.0 + 0.5);
  EXPECT_NE(plugin_block("math.sum").configure_error("{signs: \"+x\"}").find("each + or -"), std::string::npos);
}

TEST(MathProduct, ProductsAndQuotientsWithTheOutputUnit) {
  auto h = plugin_block("math.product");
  h.configure("{channels: 2, operations: \"**/\", input_unit: \"1\", output_unit: V}");
  EXPECT_EQ(h.output_spec("out").unit, "V");
  h.set_input("in0", actuator(h, "in0", {3.0, -2.0}));
  h.set_input("in1", actuator(h, "in1", {0.5, 4.0}));
  h.set_input("in2", actuator(h, "in2", {4.0, 0.25}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_EQ(out(h)[0], 3.0 * 0.5 / 4.0);
  EXPECT_EQ(out(h)[1], -2.0 * 4.0 / 0.25);
  EXPECT_NE(plugin_block("math.product").configure_error("{operations: \"*+\"}").find("each * or /"),
            std::string::npos);
}

TEST(MathSaturation, PerChannelLimitsAndOpenSides) {
  auto h = plugin_block("math.saturation");
  h.configure("{channels: 3, lowers: [-1, 0, -.inf], uppers: [1, 2, 0.5]}");
  h.set_input("in", actuator(h, "in", {-3.0, 1.5, -1e300}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_EQ(out(h)[0], -1.0);
  EXPECT_EQ(out(h)[1], 1.5);
  EXPECT_EQ(out(h)[2], -1e300);
  EXPECT_NE(plugin_block("math.saturation").configure_error("{lower: 2, upper: 1}").find("lower 2"), std::string::npos);
}

TEST(MathDeadZone, ContinuousAtTheEdges) {
  auto h = plugin_block("math.dead_zone");
  h.configure("{channels: 3, lower: -0.5, upper: 0.25}");
  h.set_input("in", actuator(h, "in", {0.1, 1.25, -2.5}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(out(h)[0], 0.0);
  EXPECT_EQ(out(h)[1], 1.0);
  EXPECT_EQ(out(h)[2], -2.0);
}

TEST(MathRateLimiter, RampsAtTheRisingAndFallingRates) {
  auto h = plugin_block("math.rate_limiter");
  h.configure("{rising: 2.0, falling: 4.0}");
  h.activate();
  h.set_input("in", actuator(h, "in", {0.0}));
  ASSERT_TRUE(h.step().is_ok());  // the first sample passes
  h.set_input("in", actuator(h, "in", {1.0}));
  for (int k = 1; k <= 10; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_EQ(h.allocations(), 0);
    EXPECT_NEAR(out(h)[0], 2.0 * 1e-3 * k, 1e-15) << k;
  }
  h.set_input("in", actuator(h, "in", {-1.0}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_NEAR(out(h)[0], 0.02 - 4.0 * 1e-3, 1e-15);
}

TEST(MathQuantiser, RoundingModes) {
  auto floor = plugin_block("math.quantiser");
  floor.configure("{channels: 2, interval: 0.5, rounding: floor}");
  floor.set_input("in", actuator(floor, "in", {-0.1, 1.2}));
  ASSERT_TRUE(floor.step().is_ok());
  EXPECT_EQ(out(floor)[0], -0.5);
  EXPECT_EQ(out(floor)[1], 1.0);
  auto even = plugin_block("math.quantiser");
  even.configure("{channels: 2, interval: 1, rounding: nearest_even}");
  even.set_input("in", actuator(even, "in", {2.5, 3.5}));
  ASSERT_TRUE(even.step().is_ok());
  EXPECT_EQ(out(even)[0], 2.0);
  EXPECT_EQ(out(even)[1], 4.0);
  EXPECT_NE(plugin_block("math.quantiser").configure_error("{interval: 0}").find("key 'interval'"), std::string::npos);
}

TEST(MathAbs, AbsoluteValue) {
  auto h = plugin_block("math.abs");
  h.configure("{channels: 2}");
  h.set_input("in", actuator(h, "in", {-1.5, 2.0}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(out(h)[0], 1.5);
  EXPECT_EQ(out(h)[1], 2.0);
}

TEST(MathField, TakesOneFieldWithItsUnit) {
  auto h = plugin_block("math.field");
  h.configure("{channels: 2, field: velocity, unit: rad}");
  EXPECT_EQ(h.output_spec("out").unit, "rad/s");
  JointState x = h.message<JointState>("in");
  fill(x.position, {1, 2});
  fill(x.velocity, {3, 4});
  h.set_input("in", x);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_EQ(out(h)[0], 3);
  EXPECT_EQ(out(h)[1], 4);
}

TEST(MathJointState, AssemblesTheConnectedFields) {
  auto h = plugin_block("math.joint_state");
  h.configure("{channels: 2, unit: rad}");
  EXPECT_EQ(h.input_spec("velocity").unit, "rad/s");
  EXPECT_FALSE(h.input_spec("effort").required);
  h.set_input("position", actuator(h, "position", {1, 2}));
  h.set_input("velocity", actuator(h, "velocity", {3, 4}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  const JointState& y = h.output<JointState>("out");
  EXPECT_EQ(y.position[1], 2);
  EXPECT_EQ(y.velocity[0], 3);
  EXPECT_EQ(y.acceleration[0], 0);
  EXPECT_EQ(y.effort[1], 0);
}

TEST(MathSelect, RoutesChannelsInAnyOrder) {
  auto h = plugin_block("math.select");
  h.configure("{channels: 3, indices: [2, 0, 2]}");
  EXPECT_EQ(h.output_spec("out").size, 3);
  h.set_input("in", actuator(h, "in", {10, 11, 12}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_EQ(out(h)[0], 12);
  EXPECT_EQ(out(h)[1], 10);
  EXPECT_EQ(out(h)[2], 12);
  EXPECT_NE(plugin_block("math.select").configure_error("{channels: 3, indices: [3]}").find("valid 0..2"),
            std::string::npos);
}

TEST(MathConcat, StacksInputsOfTheirSizes) {
  auto h = plugin_block("math.concat");
  h.configure("{sizes: [2, 1], message: joint_state}");
  EXPECT_EQ(h.input_spec("in0").size, 2);
  EXPECT_EQ(h.input_spec("in1").size, 1);
  EXPECT_EQ(h.output_spec("out").size, 3);
  JointState a = h.message<JointState>("in0"), b = h.message<JointState>("in1");
  fill(a.position, {1, 2});
  fill(b.position, {3});
  fill(b.effort, {7});
  h.set_input("in0", a);
  h.set_input("in1", b);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  const JointState& y = h.output<JointState>("out");
  EXPECT_EQ(y.position[0], 1);
  EXPECT_EQ(y.position[2], 3);
  EXPECT_EQ(y.effort[2], 7);
  EXPECT_NE(plugin_block("math.concat").configure_error("{sizes: [10, 10]}").find("more than 16"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
