// The dynamics family: dynamics.two_link_inverse against the point-mass arm's closed-form M and G,
// dynamics.cable_inverse against the static force and moment balance of the platform computed
// from the cable directions by hand.

#include <cmath>

#include "block_test.hpp"
#include "kinematics/cable_robot.hpp"

namespace servoflow::test {
namespace {

constexpr const char* kArm = "{arm: {l1: 0.9, l2: 0.7, m1: 2.0, m2: 1.5, g: 9.81}";

TEST(TwoLinkInverse, GravityAtRestAndInertiaTimesJerk) {
  const double l1 = 0.9, l2 = 0.7, m1 = 2.0, m2 = 1.5, g = 9.81, q1 = 0.4, q2 = -0.9;
  auto h = plugin_block("dynamics.two_link_inverse");
  h.configure(std::string(kArm) + "}");
  JointState r = h.message<JointState>("reference");
  fill(r.position, {q1, q2});
  h.set_input("reference", r);
  JointState rate = h.message<JointState>("reference_rate");
  fill(rate.acceleration, {3.0, -2.0});  // the jerk
  h.set_input("reference_rate", rate);
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  EXPECT_EQ(h.allocations(), 0);
  const JointState& tau = h.output<JointState>("load_torque");
  // Point masses at the link ends, q1 from the horizontal: G = dV/dq.
  const double g2 = m2 * g * l2 * std::cos(q1 + q2);
  EXPECT_NEAR(tau.effort[0], (m1 + m2) * g * l1 * std::cos(q1) + g2, 1e-12);
  EXPECT_NEAR(tau.effort[1], g2, 1e-12);
  // At rest dτ/dt = M(q) q⃛.
  const double m11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2 * m2 * l1 * l2 * std::cos(q2);
  const double m12 = m2 * l2 * l2 + m2 * l1 * l2 * std::cos(q2), m22 = m2 * l2 * l2;
  EXPECT_NEAR(tau.velocity[0], m11 * 3.0 + m12 * -2.0, 1e-12);
  EXPECT_NEAR(tau.velocity[1], m12 * 3.0 + m22 * -2.0, 1e-12);
}

TEST(TwoLinkInverse, MeasuredModeReadsTheMeasuredState) {
  auto h = plugin_block("dynamics.two_link_inverse");
  h.configure(std::string(kArm) + ", mode: measured}");
  EXPECT_FALSE(h.input_spec("reference").required);
  EXPECT_TRUE(h.input_spec("measured").required);
  JointState m = h.message<JointState>("measured");
  fill(m.position, {M_PI / 2, 0.0});  // straight up: no gravity torque
  h.set_input("measured", m);
  h.set_input("reference_rate", h.message<JointState>("reference_rate"));
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  EXPECT_NEAR(h.output<JointState>("load_torque").effort[0], 0.0, 1e-12);
  EXPECT_NE(h.configure_error("{arm: {l1: 0}}").find("key 'arm.l1': expected number > 0 (m), found 0"), std::string::npos);
}

TEST(CableInverse, StaticTensionsBalanceTheWeight) {
  const kinematics::CableRobotGeometry geo = kinematics::make_icasbot_geometry();
  kinematics::Vector6d x = kinematics::icasbot_home_pose();
  x.head<3>() += Eigen::Vector3d(0.01, -0.02, 0.03);
  x.tail<3>().setZero();  // no rotation: platform points are at p + b_i
  auto h = plugin_block("dynamics.cable_inverse");
  h.configure("{platform: {mass: 1.2, gravity: 9.81}}");
  TaskState r = h.message<TaskState>("reference");
  r.pose = x;
  h.set_input("reference", r);
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  EXPECT_EQ(h.allocations(), 0);
  const JointState& t = h.output<JointState>("tension");
  Eigen::Vector3d force(0, 0, 1.2 * 9.81), moment = Eigen::Vector3d::Zero();  // Z points down
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(t.effort[i], 0.0) << "cable " << i << " slack at a feasible pose";
    const Eigen::Vector3d b = geo.platform_points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d u = (geo.anchors[static_cast<std::size_t>(i)] - (x.head<3>() + b)).normalized();
    force += t.effort[i] * u;
    moment += b.cross(t.effort[i] * u);
  }
  EXPECT_LT(force.norm(), 1e-9);
  EXPECT_LT(moment.norm(), 1e-9);
  // Without drum inertia or damping the motor torque is r T.
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(h.output<JointState>("motor_torque").effort[i], geo.drum_radius * t.effort[i], 1e-12);
  EXPECT_NE(h.configure_error("{kp: [1, 2]}").find("key 'kp': expected 6 numbers, found 2"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
