// The harness itself, on the runtime's test plugin (build/test_plugins/libservoflow_test.so):
// loading by name through the real loader, the graph binder's messages, freshness of inputs
// and outputs, and the allocation counter seeing allocations made inside a plugin library.

#include "block_test.hpp"

namespace servoflow::test {
namespace {

BlockHarness test_block(const std::string& name) { return BlockHarness::load(name, {SERVOFLOW_TEST_PLUGIN_DIR}); }

TEST(Harness, GainThroughThePluginLoader) {
  auto h = test_block("test.gain");
  h.configure("{channels: 2, gain: 3.0}");
  ASSERT_EQ(h.inputs().size(), 1u);
  EXPECT_EQ(h.input_spec("in").size, 2);
  h.activate();
  auto in = h.message<ActuatorCommand>("in");
  fill(in.value, {1.5, -2.0});
  h.set_input("in", in);
  EXPECT_EQ(h.output_seq("out"), 0u);
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  EXPECT_EQ(h.output_seq("out"), 1u);
  EXPECT_DOUBLE_EQ(h.output<ActuatorCommand>("out").value[0], 4.5);
  EXPECT_DOUBLE_EQ(h.output<ActuatorCommand>("out").value[1], -6.0);
  EXPECT_EQ(h.allocations(), 0);
}

TEST(Harness, ParameterErrorsAreTheGraphsMessages) {
  auto h = test_block("test.source");
  EXPECT_EQ(h.configure_error("{type: jiont}"),
            "<params>:1:8: error: node 'test.source': key 'type': 'jiont' is not allowed; did you mean 'joint'? "
            "valid: command, joint\n");
  EXPECT_EQ(h.configure_error("{channels: 3,\n offsets: [1, 2]}"),
            "<params>:2:11: error: node 'test.source': key 'offsets': expected 3 (channels) numbers or none, found 2\n");
  const std::string e = h.configure_error("{slop: 1}");
  EXPECT_NE(e.find("key 'slop': unknown parameter for test.source; did you mean 'slope'?"), std::string::npos) << e;
  EXPECT_EQ(h.configure_error("{channels: 2, offsets: [1, 2]}"), "");  // and a good one configures
  EXPECT_EQ(h.output_spec("out").size, 2);
}

TEST(Harness, ReconfiguringStartsFromTheDefaults) {
  auto h = test_block("test.source");
  h.configure("{slope: 5, offset: 1}");
  h.configure("{offset: 2}");  // slope is back at its default 1, as in a graph's fresh node
  ASSERT_TRUE(h.step(0.5, 1e-3).is_ok());
  EXPECT_DOUBLE_EQ(h.output<ActuatorCommand>("out").value[0], 2.0 + 1.0 * 0.5);
}

TEST(Harness, InputsAreNewOnceAfterEachWrite) {
  auto h = test_block("test.gain");
  h.configure("{gain: 2}");
  ASSERT_TRUE(h.step().is_ok());  // no data yet: the gain leaves its output alone
  EXPECT_DOUBLE_EQ(h.output<ActuatorCommand>("out").value[0], 0.0);
  auto in = h.message<ActuatorCommand>("in");
  in.value[0] = 1.0;
  h.set_input("in", in);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_DOUBLE_EQ(h.output<ActuatorCommand>("out").value[0], 2.0);
  EXPECT_EQ(h.ticks(), 2);
  EXPECT_EQ(h.output_seq("out"), 2u);  // published after every successful step
}

TEST(Harness, AStepThatFaultsPublishesNothing) {
  auto h = test_block("test.fault");
  h.configure("{at: 0.002}");
  EXPECT_TRUE(h.step().is_ok());
  EXPECT_TRUE(h.step().is_ok());
  Status s = h.step();  // t = 2 ms
  EXPECT_FALSE(s.is_ok());
  EXPECT_STREQ(s.message(), "test fault");
  EXPECT_EQ(h.output_seq("out"), 2u);
}

TEST(Harness, CountsAllocationsInsideThePlugin) {
  auto none = test_block("test.alloc");
  none.configure("{allocations: 0}");
  ASSERT_TRUE(none.step().is_ok());
  EXPECT_EQ(none.allocations(), 0);
  auto some = test_block("test.alloc");
  some.configure("{allocations: 3}");  // one operator new, two Eigen mallocs
  ASSERT_TRUE(some.step().is_ok());
  EXPECT_EQ(some.allocations(), 3);
}

TEST(Harness, MisuseIsReported) {
  auto h = test_block("test.gain");
  EXPECT_THROW(h.step(), testing::HarnessError);  // not configured
  h.configure("{channels: 2}");
  EXPECT_THROW(h.message<JointState>("in"), testing::HarnessError);  // the port carries ActuatorCommand
  ActuatorCommand wrong;
  wrong.value.setZero(3);
  EXPECT_THROW(h.set_input("in", wrong), testing::HarnessError);  // 3 entries for 2 channels
  EXPECT_THROW(h.output_seq("nope"), testing::HarnessError);
  EXPECT_THROW(BlockHarness::load("test.nope", {SERVOFLOW_TEST_PLUGIN_DIR}), testing::HarnessError);
}

}  // namespace
}  // namespace servoflow::test
