// The systems family through the harness: continuous models discretised by zero-order hold
// reproduce the continuous step responses at the samples (a lag 1 - exp(-a t), a double
// integrator t^2/2), a z-domain transfer function is its difference equation, feedthrough
// follows D, and the plant-like tick (latched u_{k-1}) of a model without D.

#include <cmath>

#include "block_test.hpp"

namespace servoflow::test {
namespace {

constexpr double kDt = 1e-3;

double out(const BlockHarness& h, int i = 0) { return h.output<ActuatorCommand>("out").value[i]; }

TEST(SystemsStateSpace, ZohLagAndDoubleIntegratorMatchTheirContinuousStepResponses) {
  // A unit step held from t = 0: y(t_k) = 1 - exp(-a t_k) and t_k^2 / 2, published at tick k
  // (no direct feedthrough: tick k advances with the input of tick k - 1).
  auto lag = plugin_block("systems.state_space");
  lag.configure("{a: [[-30]], b: [[30]], c: [[1]], input_unit: V, output_unit: rad}");
  EXPECT_FALSE(lag.block().direct_feedthrough());
  auto di = plugin_block("systems.state_space");
  di.configure("{a: [[0, 1], [0, 0]], b: [[0], [1]], c: [[1, 0]]}");
  lag.activate();
  di.activate();
  for (int k = 0; k < 500; ++k) {
    lag.set_input("in", actuator(lag, "in", {1.0}));
    di.set_input("in", actuator(di, "in", {1.0}));
    ASSERT_TRUE(lag.step().is_ok());
    ASSERT_TRUE(di.step().is_ok());
    ASSERT_EQ(lag.allocations(), 0);
    ASSERT_EQ(di.allocations(), 0);
    const double t = k * kDt;
    EXPECT_NEAR(out(lag), 1 - std::exp(-30 * t), 1e-14) << k;
    EXPECT_NEAR(out(di), t * t / 2, 1e-15 + 1e-13 * t * t) << k;
  }
}

TEST(SystemsStateSpace, DiscreteWithFeedthroughAndInitialState) {
  auto h = plugin_block("systems.state_space");
  h.configure("{time: discrete, a: [[0.5, 0], [0, -0.25]], b: [[1, 0], [0, 1]], c: [[1, 1]], d: [[2, 0]], x0: [1, 4]}");
  EXPECT_TRUE(h.block().direct_feedthrough());
  EXPECT_EQ(h.input_spec("in").size, 2);
  EXPECT_EQ(h.output_spec("out").size, 1);
  h.activate();
  double x1 = 1, x2 = 4;
  for (int k = 0; k < 6; ++k) {
    const double u1 = 0.1 * k, u2 = -1.0;
    h.set_input("in", actuator(h, "in", {u1, u2}));
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_NEAR(out(h), x1 + x2 + 2 * u1, 1e-15) << k;  // y_k = C x_k + D u_k
    x1 = 0.5 * x1 + u1;
    x2 = -0.25 * x2 + u2;
  }
  EXPECT_NE(plugin_block("systems.state_space").configure_error("{a: [[1, 0]], b: [[1]], c: [[1]]}").find("A is 1x2"),
            std::string::npos);
  EXPECT_NE(plugin_block("systems.state_space").configure_error("{b: [[1]], c: [[1]]}").find("key 'a'"),
            std::string::npos);
}

TEST(SystemsTransferFunction, ZDomainIsItsDifferenceEquation) {
  // (z + 0.5)/(z^2 - 0.9 z + 0.2): y_k = 0.9 y_{k-1} - 0.2 y_{k-2} + u_{k-1} + 0.5 u_{k-2}.
  auto h = plugin_block("systems.transfer_function");
  h.configure("{channels: 2, numerator: [1, 0.5], denominator: [1, -0.9, 0.2], domain: z}");
  EXPECT_FALSE(h.block().direct_feedthrough());
  h.activate();
  double y1 = 0, y2 = 0, u1 = 0, u2 = 0;
  for (int k = 0; k < 40; ++k) {
    const double y = 0.9 * y1 - 0.2 * y2 + u1 + 0.5 * u2;
    const double u = std::sin(0.3 * k);
    ASSERT_TRUE(h.step().is_ok());  // publishes y_k from u_{k-1}, u_{k-2} set before
    ASSERT_EQ(h.allocations(), 0);
    EXPECT_NEAR(out(h, 0), y, 1e-13) << k;
    EXPECT_NEAR(out(h, 1), 2 * y, 1e-13) << k;
    h.set_input("in", actuator(h, "in", {u, 2 * u}));  // latched for tick k + 1
    y2 = y1;
    y1 = y;
    u2 = u1;
    u1 = u;
  }
}

TEST(SystemsTransferFunction, ContinuousZohStepAndTustinFeedthrough) {
  // 20/(s + 20) by ZOH: y_k = 1 - exp(-20 t_k) for a step; by Tustin D != 0 (feedthrough) and
  // the DC gain is 1.
  auto zoh = plugin_block("systems.transfer_function");
  zoh.configure("{numerator: [20], denominator: [1, 20]}");
  auto tustin = plugin_block("systems.transfer_function");
  tustin.configure("{numerator: [20], denominator: [1, 20], discretisation: tustin}");
  EXPECT_TRUE(tustin.block().direct_feedthrough());
  for (int k = 0; k < 3000; ++k) {
    zoh.set_input("in", actuator(zoh, "in", {1.0}));
    tustin.set_input("in", actuator(tustin, "in", {1.0}));
    ASSERT_TRUE(zoh.step().is_ok());
    ASSERT_TRUE(tustin.step().is_ok());
    EXPECT_NEAR(out(zoh), 1 - std::exp(-20 * k * kDt), 1e-14) << k;
  }
  EXPECT_NEAR(out(tustin), 1.0, 1e-14);
  EXPECT_NE(plugin_block("systems.transfer_function")
                .configure_error("{numerator: [1, 0, 0], denominator: [1, 1]}")
                .find("improper"),
            std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
