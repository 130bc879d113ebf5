// The driver family: driver.sim's limits against DriveLimits' rules by hand, and
// driver.serial_board against `servoflow board-emu` on a real pseudo-terminal (quantisation to the
// wire's 1e-4, refusal before the wire, clamping, and refusing to run ahead of real time).

#include <cmath>
#include <limits>

#include "block_test.hpp"

namespace servoflow::test {
namespace {

ActuatorCommand cmd(const BlockHarness& h, std::initializer_list<double> v) {
  ActuatorCommand c = h.message<ActuatorCommand>("command");
  fill(c.value, v);
  return c;
}
double applied(const BlockHarness& h, int i = 0) { return h.output<ActuatorCommand>("applied").value[i]; }

TEST(SimDriver, ClampsDeadBandAndSlew) {
  auto h = plugin_block("driver.sim");
  h.configure("{channels: 3, min: -2.0, max: 3.0, dead_band: 0.5, slew_rate: 100.0}");
  h.activate();
  EXPECT_EQ(h.step().is_ok(), true);
  EXPECT_EQ(applied(h), 0.0);  // no command yet
  // Slew 100/s at 1 ms: at most 0.1 per step from 0.
  h.set_input("command", cmd(h, {5.0, 0.4, -5.0}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_NEAR(applied(h, 0), 0.1, 1e-12);
  EXPECT_EQ(applied(h, 1), 0.0);  // inside the dead band
  EXPECT_NEAR(applied(h, 2), -0.1, 1e-12);
  for (int k = 0; k < 100; ++k) ASSERT_TRUE(h.step().is_ok());
  EXPECT_NEAR(applied(h, 0), 3.0, 1e-12);   // clamped at max
  EXPECT_NEAR(applied(h, 2), -2.0, 1e-12);  // clamped at min
}

TEST(SimDriver, NonFiniteCommandFaultsAndAppliesZero) {
  auto h = plugin_block("driver.sim");
  h.configure("{channels: 1}");
  h.set_input("command", cmd(h, {std::numeric_limits<double>::quiet_NaN()}));
  Status s = h.step();
  EXPECT_FALSE(s.is_ok());
  EXPECT_EQ(applied(h), 0.0);
  h.set_input("command", cmd(h, {1.0}));
  ASSERT_TRUE(h.step().is_ok());
  h.safe_state();
  EXPECT_EQ(applied(h), 0.0);
  EXPECT_NE(h.configure_error("{min: 1, max: -1}").find("DriveLimits: min and max must be set, finite and min < max"),
            std::string::npos);
}

TEST(SerialBoardDriver, QuantisesRefusesAndClampsBeforeTheWire) {
  BoardEmulator emu({"--motors", "2"});
  ASSERT_FALSE(emu.device.empty()) << emu.proc.err();
  {
  auto h = board_block("driver.serial_board");
  h.configure("{device: " + emu.device + ", channels: 2, min: -0.5, max: 0.5}");
  h.activate();
  const double t0 = wall_s();
  // The wire carries 1/10000 of full duty.
  h.set_input("command", cmd(h, {0.12344, -0.25}));
  ASSERT_TRUE(h.step(wall_s() - t0, 1e-3).is_ok()) << emu.proc.err();
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_DOUBLE_EQ(applied(h, 0), 0.1234);
  EXPECT_DOUBLE_EQ(applied(h, 1), -0.25);
  // Outside [min, max]: fault, nothing of it sent; the driver sends 0 instead.
  h.set_input("command", cmd(h, {0.6, 0.0}));
  Status s = h.step(wall_s() - t0, 1e-3);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("command 0.6 on channel 0 is outside the limits [-0.5, 0.5]"), std::string::npos)
      << s.message();
  EXPECT_EQ(applied(h, 0), 0.0);
  // A clock ahead of the wall clock is a lockstep run, which a real motor cannot follow.
  h.set_input("command", cmd(h, {0.1, 0.1}));
  s = h.step(wall_s() - t0 + 5.0, 1e-3);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("faster than real time"), std::string::npos) << s.message();
  h.deactivate();
  }  // one driver per device: this one must be gone before the next claims it

  auto c = board_block("driver.serial_board");
  c.configure("{device: " + emu.device + ", channels: 2, min: -0.5, max: 0.5, out_of_range: clamp}");
  c.activate();
  const double t1 = wall_s();
  c.set_input("command", cmd(c, {0.9, -0.9}));
  ASSERT_TRUE(c.step(wall_s() - t1, 1e-3).is_ok());
  EXPECT_DOUBLE_EQ(applied(c, 0), 0.5);
  EXPECT_DOUBLE_EQ(applied(c, 1), -0.5);
  c.deactivate();
}

TEST(SerialBoardDriver, LimitsAreValidatedWithoutHardware) {
  auto h = board_block("driver.serial_board");  // configure opens nothing
  EXPECT_EQ(h.configure_error("{device: /dev/none, min: 0.1}"),
            "<params>:1:26: error: node 'driver.serial_board': key 'min': expected number in [-1, 0], found 0.1\n");
  EXPECT_NE(h.configure_error("{device: /dev/none, out_of_range: saturate}").find("valid: fault, clamp"),
            std::string::npos);
  EXPECT_NE(h.configure_error("{device: /dev/none, baud: 1234}").find("baud 1234 is not supported; valid: "),
            std::string::npos);
  EXPECT_EQ(h.configure_error("{device: /dev/none, channels: 2}"), "");
  EXPECT_EQ(h.input_spec("command").unit, "1");
}

}  // namespace
}  // namespace servoflow::test
