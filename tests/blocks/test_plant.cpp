// The plant family: plant.dc_motor's steady state against the motor's closed form, plant.two_link
// holding its rest pose with the gravity torque of the closed-form arm, plant.cable_robot's rest
// tensions against the platform's force and moment balance, plant.drum_load's steady speed against
// the inverse of the paper's Table 3 (its construction), and every plant's one-tick delay.

#include <cmath>

#include "block_test.hpp"
#include "kinematics/cable_robot.hpp"
#include "pwm_map/pwm_tables.hpp"

namespace servoflow::test {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TEST(DcMotorPlant, SteadySpeedIsKmVOverRBPlusKmKb) {
  const double R = 1.0, L = 1e-3, Km = 0.05, Kb = 0.05, Jm = 1e-5, Bm = 1e-5, r = 0.1, V = 10.0;
  auto h = plugin_block("plant.dc_motor");
  h.configure("{motor: {R: 1.0, L: 1e-3, Km: 0.05, Kb: 0.05, Jm: 1e-5, Bm: 1e-5, gear_ratio: 0.1}, counts_per_rev: 4096}");
  EXPECT_FALSE(h.block().direct_feedthrough());
  h.activate();
  ActuatorCommand v = h.message<ActuatorCommand>("voltage");
  v.value[0] = V;
  h.set_input("voltage", v);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.output<JointState>("truth").position[0], 0.0);  // tick 0 publishes the initial state
  for (int k = 1; k <= 300; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  (void)Jm;
  const double w = Km * V / (R * Bm + Km * Kb);  // motor side, rad/s
  const double i = (V - Kb * w) / R;
  const JointState& s = h.output<JointState>("truth");
  EXPECT_NEAR(s.velocity[0], r * w, 1e-9 * r * w);
  EXPECT_NEAR(s.effort[0], Km * i / r, 1e-9);
  EXPECT_NEAR(s.acceleration[0], 0.0, 1e-6);
  (void)L;
  const SensorFrame& f = h.output<SensorFrame>("sensors");
  EXPECT_EQ(f.encoder_counts[0], static_cast<std::int32_t>(std::floor(s.position[0] * 4096 / kTwoPi)));
}

TEST(TwoLinkPlant, RestHoldsThePoseAgainstGravity) {
  const double q1 = 0.3, q2 = -0.5, g = 9.81;  // default arm: l = 1 m, m = 1 kg, point masses
  auto h = plugin_block("plant.two_link");
  h.configure("{initial_position: [0.3, -0.5]}", 1e-3);
  EXPECT_FALSE(h.block().direct_feedthrough());
  h.activate();
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  const JointState& s = h.output<JointState>("truth");
  EXPECT_NEAR(s.position[0], q1, 1e-9);
  EXPECT_NEAR(s.position[1], q2, 1e-9);
  EXPECT_NEAR(s.velocity.head<2>().norm(), 0.0, 1e-9);
  const JointState& tau = h.output<JointState>("load_torque");
  EXPECT_NEAR(tau.effort[0], 2 * g * std::cos(q1) + g * std::cos(q1 + q2), 1e-6);
  EXPECT_NEAR(tau.effort[1], g * std::cos(q1 + q2), 1e-6);
  EXPECT_NE(h.configure_error("{initial_velocity: [1, 0]}").find("need initial: state"), std::string::npos);
  EXPECT_NE(h.configure_error("{initial: moving}").find("valid: rest, state"), std::string::npos);
}

TEST(CableRobotPlant, RestTensionsBalanceTheWeight) {
  const kinematics::CableRobotGeometry geo = kinematics::make_icasbot_geometry();
  const kinematics::Vector6d home = kinematics::icasbot_home_pose();
  ASSERT_EQ(home.tail<3>().norm(), 0.0);
  auto h = plugin_block("plant.cable_robot");
  h.configure("{platform: {mass: 1.0269, gravity: 9.81}}", 1e-3);
  EXPECT_EQ(h.output_spec("sensors").aux_size, 6);
  h.activate();
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  const JointState& d = h.output<JointState>("drum_state");
  Eigen::Vector3d force(0, 0, 1.0269 * 9.81), moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d b = geo.platform_points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d u = (geo.anchors[static_cast<std::size_t>(i)] - (home.head<3>() + b)).normalized();
    force += d.effort[i] * u;
    moment += b.cross(d.effort[i] * u);
    EXPECT_EQ(h.output<SensorFrame>("sensors").encoder_counts[i], 0) << "drums held at rest";
    EXPECT_DOUBLE_EQ(h.output<SensorFrame>("sensors").load_cells[i], d.effort[i]);  // no noise
  }
  EXPECT_LT(force.norm(), 1e-6);
  EXPECT_LT(moment.norm(), 1e-6);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(h.output<TaskState>("pose").pose[j], home[j], 1e-9);
}

// n (rpm) with table(n, tau) = duty (%), by bisection on the increasing part of the curve.
double table3_speed(const pwm_map::PwmPolynomial& p, double tau, double duty_percent) {
  double lo = 0.0, hi = 50.0;  // the fitted range
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (p(mid, tau) < duty_percent ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(DrumLoadPlant, SteadySpeedIsTable3sInverseAndRestHoldsTheMass) {
  const double m = 0.2, r = 0.015, g = 9.81;
  auto h = plugin_block("plant.drum_load");
  h.configure("{channels: 2, mass: 0.2, drum_radius: 0.015, gravity: 9.81}", 1e-3);
  h.activate();
  ASSERT_TRUE(h.step().is_ok());
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(h.output<JointState>("drum_state").effort[i], m * g, 1e-12);
  ActuatorCommand u = h.message<ActuatorCommand>("pwm");
  fill(u.value, {0.20, 0.15});
  h.set_input("pwm", u);
  for (int k = 0; k < 4000; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  const JointState& s = h.output<JointState>("drum_state");
  const double tau = r * m * g;
  for (int i = 0; i < 2; ++i) {
    const double want = table3_speed(pwm_map::kIcasbotTable3[static_cast<std::size_t>(i)].up, tau, 100 * u.value[i]);
    EXPECT_NEAR(s.velocity[i] * 60 / kTwoPi, want, 1e-3) << "motor " << i;
    EXPECT_NEAR(s.effort[i], m * g, 1e-9);  // lifting at constant speed: tension = weight
  }
}

}  // namespace
}  // namespace servoflow::test
