// The estimator family: estimator.encoder against the count-to-angle closed form and backward
// differences; estimator.cable's forward kinematics against the drum angles of a known pose
// (inverse kinematics, a second method); estimator.serial_board reading `servoflow board-emu`'s
// encoders while driver.serial_board turns its motors.

#include <cmath>

#include "block_test.hpp"
#include "kinematics/cable_robot.hpp"

namespace servoflow::test {
namespace {

constexpr double kTwoPi = 6.283185307179586;

SensorFrame counts(const BlockHarness& h, std::initializer_list<double> c) {
  SensorFrame f = h.message<SensorFrame>("sensors");
  fill(f.encoder_counts, c);
  return f;
}

TEST(EncoderEstimator, AnglesAndBackwardDifferences) {
  auto h = plugin_block("estimator.encoder");
  h.configure("{channels: 2, counts_per_rev: 4096, acceleration: true}");
  h.activate();
  const double dt = 1e-3, q = kTwoPi / 4096;
  const int c0[] = {0, 10, 30, 60};
  const int c1[] = {0, -4096, -8192, -12288};
  for (int k = 0; k < 4; ++k) {
    h.set_input("sensors", counts(h, {double(c0[k]), double(c1[k])}));
    ASSERT_TRUE(h.step(k * dt, dt).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    const JointState& e = h.output<JointState>("estimate");
    EXPECT_NEAR(e.position[0], c0[k] * q, 1e-15);
    EXPECT_DOUBLE_EQ(e.position[1], -k * kTwoPi);  // whole revolutions are exact
    if (k > 0) {
      EXPECT_NEAR(e.velocity[0], (c0[k] - c0[k - 1]) * q / dt, 1e-9);
      EXPECT_NEAR(e.velocity[1], -kTwoPi / dt, 1e-9);
    }
    if (k > 1) {
      EXPECT_NEAR(e.acceleration[0], ((c0[k] - c0[k - 1]) - (c0[k - 1] - c0[k - 2])) * q / (dt * dt), 1e-6);
    }
  }
  // No new sample: the estimate is held.
  const double held = h.output<JointState>("estimate").velocity[0];
  ASSERT_TRUE(h.step(4 * dt, dt).is_ok());
  EXPECT_EQ(h.output<JointState>("estimate").velocity[0], held);
  EXPECT_EQ(h.output_seq("estimate"), 5u);
}

TEST(EncoderEstimator, LoadCellsMustMatchTheWriter) {
  auto h = plugin_block("estimator.encoder");
  h.configure("{channels: 2, load_cells: 2}");
  EXPECT_EQ(h.input_spec("sensors").aux_size, 2);
  EXPECT_NE(h.configure_error("{load_cells: 17}").find("key 'load_cells': expected integer in [0, 16], found 17"),
            std::string::npos);
}

TEST(CableEstimator, ForwardKinematicsRecoversThePoseOfTheCounts) {
  // The block's default geometry, drum angles of a displaced, rotated pose by inverse kinematics.
  const kinematics::CableRobot robot(kinematics::make_icasbot_geometry(), kinematics::icasbot_home_pose());
  kinematics::Vector6d x = kinematics::icasbot_home_pose();
  x += (kinematics::Vector6d() << 0.02, -0.01, 0.03, 0.02, -0.015, 0.01).finished();
  Eigen::VectorXd beta(6);
  robot.drum_angles(x, beta);
  auto h = plugin_block("estimator.cable");
  h.configure("{counts_per_rev: 2400, load_cell_scale: 2.0, load_cell_offset: 0.5}");
  h.activate();
  SensorFrame f = h.message<SensorFrame>("sensors");
  for (int i = 0; i < 6; ++i) {
    f.encoder_counts[i] = static_cast<std::int32_t>(std::lround(beta[i] * 2400 / kTwoPi));
    f.load_cells[i] = 1.0 + i;
  }
  h.set_input("sensors", f);
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  EXPECT_EQ(h.allocations(), 0);
  const TaskState& p = h.output<TaskState>("pose");
  // One count of 2400 on a 15 mm drum is 39 µm of cable: the pose to about that.
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(p.pose[j], x[j], 2e-4) << j;
  for (int j = 3; j < 6; ++j) EXPECT_NEAR(p.pose[j], x[j], 2e-3) << j;
  const JointState& d = h.output<JointState>("drum_state");
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(d.position[i], f.encoder_counts[i] * kTwoPi / 2400, 1e-12);
    EXPECT_DOUBLE_EQ(d.effort[i], 2.0 * (1.0 + i) + 0.5);  // tension = scale x reading + offset
  }
}

TEST(CableEstimator, PublishesTheInitialEstimateBeforeData) {
  auto h = plugin_block("estimator.cable");
  h.configure("{}");
  EXPECT_EQ(h.input_spec("sensors").aux_size, 6);
  h.activate();
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  const kinematics::Vector6d home = kinematics::icasbot_home_pose();
  for (int j = 0; j < 6; ++j) EXPECT_DOUBLE_EQ(h.output<TaskState>("pose").pose[j], home[j]);
  EXPECT_NE(h.configure_error("{initial_pose: [0, 0, 1]}").find("expected 6 numbers or none, found 3"), std::string::npos);
}

TEST(SerialBoardEstimator, CountsFollowTheDrivenMotorsAndGiveTheAngle) {
  BoardEmulator emu({"--motors", "2", "--counts-per-rev", "4096"});
  ASSERT_FALSE(emu.device.empty()) << emu.proc.err();
  auto drv = board_block("driver.serial_board");
  drv.configure("{device: " + emu.device + ", channels: 2}");
  auto est = board_block("estimator.serial_board");
  est.configure("{device: " + emu.device + ", channels: 2, counts_per_rev: 4096}");
  drv.activate();
  est.activate();
  ActuatorCommand c = drv.message<ActuatorCommand>("command");
  fill(c.value, {0.4, -0.4});
  drv.set_input("command", c);
  // Run in real time until both motors have turned (the board answers every command).
  const double t0 = wall_s();
  bool moved = false;
  while (!moved && wall_s() - t0 < 5.0) {
    ASSERT_TRUE(drv.step(wall_s() - t0, 1e-3).is_ok()) << emu.proc.err();
    ASSERT_TRUE(est.step(wall_s() - t0, 1e-3).is_ok());
    ASSERT_EQ(est.allocations(), 0);
    const SensorFrame& s = est.output<SensorFrame>("sensors");
    moved = s.encoder_counts[0] > 200 && s.encoder_counts[1] < -200;
    emu.proc.wait_until([] { return false; }, 1);  // let the board's time pass (reads its stderr)
  }
  ASSERT_TRUE(moved) << emu.proc.err();
  const SensorFrame& s = est.output<SensorFrame>("sensors");
  const JointState& e = est.output<JointState>("estimate");
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(e.position[i], s.encoder_counts[i] * kTwoPi / 4096, 1e-12) << i;
  EXPECT_GT(e.velocity[0], 0.0);
  EXPECT_LT(e.velocity[1], 0.0);
  est.deactivate();
  drv.deactivate();
  EXPECT_NE(est.configure_error("{device: " + emu.device + ", load_cells: 2, load_cell_scale: [1]}")
                .find("key 'load_cell_scale': expected 2 (load_cells) numbers or none, found 1"),
            std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
