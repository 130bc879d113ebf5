// kinematics.cable_ik against the cable lengths computed by hand from the geometry (a translated
// platform: |A_i - p - b_i|), and its drum rates against a central difference of the angles.

#include "block_test.hpp"
#include "kinematics/cable_robot.hpp"

namespace servoflow::test {
namespace {

Eigen::VectorXd lengths(const kinematics::CableRobotGeometry& g, const Eigen::Vector3d& p) {
  Eigen::VectorXd q(6);
  for (std::size_t i = 0; i < 6; ++i) q[static_cast<Eigen::Index>(i)] = (g.anchors[i] - p - g.platform_points[i]).norm();
  return q;
}

TEST(CableIk, DrumAnglesAreTheCableLengthChangeOverTheRadius) {
  const kinematics::CableRobotGeometry g = kinematics::make_icasbot_geometry();
  const kinematics::Vector6d home = kinematics::icasbot_home_pose();
  ASSERT_EQ(home.tail<3>().norm(), 0.0) << "the test assumes a home pose without rotation";
  const Eigen::Vector3d p0 = home.head<3>(), p = p0 + Eigen::Vector3d(0.02, 0.01, 0.05), v(0.1, -0.05, 0.2);
  auto h = plugin_block("kinematics.cable_ik");
  h.configure("{}");
  auto at = [&](const Eigen::Vector3d& pos) {
    TaskState r = h.message<TaskState>("reference");
    r.pose.head<3>() = pos;
    r.twist.head<3>() = v;
    h.set_input("reference", r);
    EXPECT_TRUE(h.step().is_ok());
    EXPECT_EQ(h.allocations(), 0);
    return h.output<JointState>("drum_reference");
  };
  const JointState d = at(p);
  const Eigen::VectorXd beta = (lengths(g, p0) - lengths(g, p)) / g.drum_radius;  // > 0 winds in
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(d.position[i], beta[i], 1e-12) << i;
  // β̇ against (β(p + v e) - β(p - v e)) / 2e.
  const double e = 1e-6;
  const Eigen::VectorXd rate = (lengths(g, p - v * e) - lengths(g, p + v * e)) / (2 * e * g.drum_radius);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(d.velocity[i], rate[i], 1e-7) << i;
  EXPECT_EQ(at(p0).position.head<6>().norm(), 0.0);  // the reference pose is drum angle 0
}

TEST(CableIk, RestBeforeDataAndTheGeometryChecks) {
  auto h = plugin_block("kinematics.cable_ik");
  h.configure("{}");
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.output<JointState>("drum_reference").position.head<6>().norm(), 0.0);
  EXPECT_NE(h.configure_error("{geometry: {anchors: [[0, 0]]}}").find("key 'geometry.anchors': expected rows of 3 numbers"),
            std::string::npos);
  EXPECT_NE(h.configure_error("{geometry: {z_axis: sideways}}").find("valid: down, up"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
