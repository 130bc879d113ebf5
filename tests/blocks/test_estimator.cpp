// The estimator family: estimator.encoder against the count-to-angle closed form and backward
// differences; estimator.cable's forward kinematics against the drum angles of a known pose
// (inverse kinematics, a second method); estimator.serial_board reading `servoflow board-emu`'s
// encoders while driver.serial_board turns its motors; estimator.kalman's gain against the
// discrete Riccati equation's and estimator.luenberger's deadbeat convergence on a simulated plant.

#include <cmath>

#include "block_test.hpp"
#include "estimation/dare.hpp"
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

// --- estimator.kalman, estimator.luenberger ----------------------------------------------------

// A constant-velocity model sampled at 10 ms, position measured.
const char* const kTrackModel =
    "a: [[1, 0.01], [0, 1]], c: [[1, 0]], q: [[1e-6, 0], [0, 1e-4]], r: [[1e-4]], time: discrete,"
    " position_state: 0, velocity_state: 1, measurement_unit: m, estimate_unit: m";

Eigen::MatrixXd track_gain() {
  Eigen::MatrixXd a(2, 2), c(1, 2), q(2, 2), r(1, 1);
  a << 1, 0.01, 0, 1;
  c << 1, 0;
  q << 1e-6, 0, 0, 1e-4;
  r << 1e-4;
  return estimation::steady_state_kalman(a, c, q, r).gain;
}

TEST(KalmanBlock, GainConvergesToTheRiccatiGainAndTheInnovationIsPublished) {
  // From P0 = I, 3000 updates with y = 0 keep the estimate at 0; then y = 1 is an innovation of
  // exactly 1 and moves the estimate by the gain K, which by then is the DARE's steady gain.
  auto h = plugin_block("estimator.kalman");
  h.configure(std::string("{") + kTrackModel + ", p0: [[1, 0], [0, 1]]}");
  EXPECT_EQ(h.inputs().size(), 1u);  // no B: no input port
  h.activate();
  for (int k = 0; k < 3000; ++k) {
    h.set_input("measurement", actuator(h, "measurement", {0.0}));
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  h.set_input("measurement", actuator(h, "measurement", {1.0}));
  ASSERT_TRUE(h.step().is_ok());
  const Eigen::MatrixXd K = track_gain();
  EXPECT_EQ(h.output<ActuatorCommand>("innovation").value[0], 1.0);
  EXPECT_NEAR(h.output<ActuatorCommand>("state").value[0], K(0, 0), 1e-12 * K.norm());
  EXPECT_NEAR(h.output<ActuatorCommand>("state").value[1], K(1, 0), 1e-12 * K.norm());
  EXPECT_EQ(h.output<JointState>("estimate").position[0], h.output<ActuatorCommand>("state").value[0]);
  EXPECT_EQ(h.output<JointState>("estimate").velocity[0], h.output<ActuatorCommand>("state").value[1]);
  EXPECT_EQ(h.output_spec("estimate").unit, "m");
}

TEST(KalmanBlock, WithoutP0ItStartsInTheSteadyState) {
  auto h = plugin_block("estimator.kalman");
  h.configure(std::string("{") + kTrackModel + "}");
  h.activate();
  h.set_input("measurement", actuator(h, "measurement", {1.0}));
  ASSERT_TRUE(h.step().is_ok());
  const Eigen::MatrixXd K = track_gain();
  EXPECT_NEAR(h.output<ActuatorCommand>("state").value[0], K(0, 0), 1e-12 * K.norm());
  EXPECT_NEAR(h.output<ActuatorCommand>("state").value[1], K(1, 0), 1e-12 * K.norm());
  EXPECT_NE(plugin_block("estimator.kalman")
                .configure_error(std::string("{") + kTrackModel + ", velocity_state: 2}")
                .find("velocity_state 2 is not a state"),
            std::string::npos);
  EXPECT_NE(plugin_block("estimator.kalman").configure_error("{a: [[1]], c: [[1]], q: [[1]], r: [[-1]], time: discrete}"),
            "");
}

TEST(KalmanBlock, PredictedIsTheNextStatesEstimateWithoutFeedthrough) {
  // From the steady state, y = 1 moves x(0|0) to K and x(1|0) to A K.
  auto h = plugin_block("estimator.kalman");
  h.configure(std::string("{") + kTrackModel + ", publish: predicted}");
  EXPECT_FALSE(h.block().direct_feedthrough());
  h.activate();
  h.set_input("measurement", actuator(h, "measurement", {1.0}));
  ASSERT_TRUE(h.step().is_ok());
  const Eigen::MatrixXd K = track_gain();
  EXPECT_NEAR(h.output<ActuatorCommand>("state").value[0], K(0, 0) + 0.01 * K(1, 0), 1e-12 * K.norm());
  EXPECT_NEAR(h.output<ActuatorCommand>("state").value[1], K(1, 0), 1e-12 * K.norm());
}

TEST(LuenbergerBlock, DeadbeatObserverIsExactAfterTwoSteps) {
  // Error poles at z = 0 for a 2-state plant: (A - L C)^2 = 0, so from tick 2 on the predictor
  // estimate equals the simulated state (and the current one from tick 1), to rounding.
  for (const char* form : {"predictor", "current"}) {
    auto h = plugin_block("estimator.luenberger");
    h.configure(std::string("{a: [[1, 0.1], [0, 0.9]], b: [[0], [0.1]], c: [[1, 0]], time: discrete, form: ") + form +
                ", poles: [[0, 0], [0, 0]]}");
    h.activate();
    Eigen::Vector2d x(0.3, -0.2);
    const bool predictor = std::string(form) == "predictor";
    for (int k = 0; k < 20; ++k) {
      const double u = std::sin(0.7 * k);
      h.set_input("input", actuator(h, "input", {u}));
      h.set_input("measurement", actuator(h, "measurement", {x(0)}));
      ASSERT_TRUE(h.step().is_ok());
      ASSERT_EQ(h.allocations(), 0);
      const ChannelVector& e = h.output<ActuatorCommand>("state").value;
      if (k >= (predictor ? 2 : 1)) {
        EXPECT_NEAR(e[0], x(0), 1e-13) << form << " " << k;
        EXPECT_NEAR(e[1], x(1), 1e-12) << form << " " << k;
      }
      x = Eigen::Vector2d(x(0) + 0.1 * x(1), 0.9 * x(1) + 0.1 * u);
    }
  }
  EXPECT_NE(plugin_block("estimator.luenberger").configure_error("{a: [[1]], b: [[1]], c: [[1]]}").find("poles"),
            std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
