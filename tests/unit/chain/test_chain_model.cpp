// URDF loading: joints, limits and inertias as the URDF says, the chain between two links, and
// the errors for bad input (each names the file, and the element's line where there is one).
#include <chain/chain_dynamics.hpp>
#include <chain/chain_model.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <stdexcept>
#include <string>


namespace {

using servoflow::chain::ChainDynamics;
using servoflow::chain::ChainModel;
using servoflow::chain::JointType;

const std::string kTwoLink = SERVOFLOW_SOURCE_DIR "/graphs/two_link/robot.urdf";

// The error message of the load, or "" if it loaded.
std::string load_error(const std::string& xml, const std::string& base = "base", const std::string& tip = "tip") {
  try {
    ChainModel::from_urdf_string(xml, "test.urdf", base, tip);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// base -(j1 revolute about z)- l1 -(j2)- tip, with the given extra text inside <robot>.
std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n" + body + "</robot>\n"; }

const std::string kSimple = robot(R"(
  <link name="base"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <axis xyz="0 0 2"/>
    <limit lower="-1" upper="2" effort="10" velocity="3"/>
  </joint>
  <link name="l1"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="tip"/>
    <origin xyz="1 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="tip"/>
  <joint name="side" type="fixed"><parent link="base"/><child link="other"/></joint>
  <link name="other"/>
)");

TEST(ChainModel, LoadsTheTwoLinkUrdf) {
  const ChainModel m = ChainModel::from_urdf_file(kTwoLink, "base", "tool");
  EXPECT_EQ(m.robot_name(), "two_link");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints()[0].name, "joint1");
  EXPECT_EQ(m.joints()[1].name, "joint2");
  EXPECT_EQ(m.joint_index("joint2"), 1);
  EXPECT_EQ(m.joint_index("tool_joint"), -1);  // fixed: folded into the segments
  for (const auto& j : m.joints()) {
    EXPECT_EQ(j.type, JointType::kRevolute);
    EXPECT_TRUE(j.has_position_limits);
    EXPECT_DOUBLE_EQ(j.lower, -M_PI);
    EXPECT_DOUBLE_EQ(j.upper, M_PI);
    EXPECT_DOUBLE_EQ(j.max_effort, 240.0);
    EXPECT_DOUBLE_EQ(j.max_velocity, 24.0);
    EXPECT_EQ(j.axis, Eigen::Vector3d(0.0, -1.0, 0.0));
  }
  EXPECT_DOUBLE_EQ(m.moving_mass(), 2.0);
  EXPECT_EQ(m.urdf_joints().size(), 3u);
}

TEST(ChainModel, JointTypesAxesAndLimits) {
  const ChainModel m = ChainModel::from_urdf_string(kSimple, "test.urdf", "base", "tip");
  ASSERT_EQ(m.dof(), 2);
  EXPECT_EQ(m.joints()[0].axis, Eigen::Vector3d::UnitZ());  // normalised from (0, 0, 2)
  EXPECT_DOUBLE_EQ(m.joints()[0].lower, -1.0);
  EXPECT_DOUBLE_EQ(m.joints()[0].upper, 2.0);
  EXPECT_EQ(m.joints()[1].type, JointType::kContinuous);
  EXPECT_FALSE(m.joints()[1].has_position_limits);
  EXPECT_EQ(m.joints()[1].parent_link, "l1");
  EXPECT_EQ(m.joints()[1].child_link, "tip");
}

// One joint about z carrying a body whose inertial frame is offset and rotated: M is the inertia
// about the axis, (R I Rᵀ)_zz + m (cx² + cy²), and with gravity along -x the holding torque is
// G = -m g p_y = -m g (cx sin q + cy cos q). Checked through KDL's CRBA and RNE, so the inertia
// reached KDL the way the URDF means it.
TEST(ChainModel, InertialFrameRotationAndOriginReachKdl) {
  const double m = 1.5, cx = 0.3, cy = -0.2, ia = 0.02, ib = 0.05, ic = 0.07;
  const double roll = 0.4, pitch = -0.3, yaw = 1.1;
  const std::string xml = robot(R"(
    <link name="base"/>
    <joint name="j" type="continuous"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/></joint>
    <link name="tip"><inertial>
      <origin xyz=")" + std::to_string(cx) + " " + std::to_string(cy) + R"( 0.1" rpy=")" + std::to_string(roll) + " " +
                                std::to_string(pitch) + " " + std::to_string(yaw) + R"("/>
      <mass value="1.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.07"/>
    </inertial></link>)");
  const ChainModel model = ChainModel::from_urdf_string(xml, "rot.urdf", "base", "tip");
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d i_link = r * Eigen::Vector3d(ia, ib, ic).asDiagonal() * r.transpose();
  const double expected = i_link(2, 2) + m * (cx * cx + cy * cy);
  ChainDynamics dyn(model, Eigen::Vector3d(-9.81, 0.0, 0.0));
  Eigen::MatrixXd mm(1, 1);
  Eigen::VectorXd g(1);
  for (double q : {0.0, 0.7, -2.0}) {
    const Eigen::VectorXd qv = Eigen::VectorXd::Constant(1, q);
    dyn.mass_matrix(qv, mm);
    EXPECT_NEAR(mm(0, 0), expected, 1e-14);
    dyn.gravity(qv, g);
    EXPECT_NEAR(g(0), -m * 9.81 * (cx * std::sin(q) + cy * std::cos(q)), 1e-12) << "q=" << q;
  }
}

TEST(ChainModel, ErrorsNameTheFileAndElement) {
  std::string e;
  try {
    ChainModel::from_urdf_file("/nonexistent/robot.urdf", "base", "tip");
  } catch (const std::invalid_argument& ex) {
    e = ex.what();
  }
  EXPECT_TRUE(has(e, "cannot read URDF file '/nonexistent/robot.urdf'")) << e;

  e = load_error("<robot name=\"r\">\n  <link name=\"base\">\n</robot>\n");
  EXPECT_TRUE(has(e, "test.urdf:")) << e;
  EXPECT_TRUE(has(e, "malformed XML")) << e;

  // urdfdom's own message: a joint whose child link does not exist.
  e = load_error(robot(R"(<link name="base"/><joint name="j" type="fixed"><parent link="base"/><child link="nowhere"/></joint>)"));
  EXPECT_TRUE(has(e, "test.urdf: not a valid URDF: ")) << e;
  EXPECT_TRUE(has(e, "nowhere")) << e;

  e = load_error(kSimple, "base", "hand");
  EXPECT_TRUE(has(e, "test.urdf: no link 'hand' (the tip link; links: base, l1, other, tip)")) << e;
  e = load_error(kSimple, "floor", "tip");
  EXPECT_TRUE(has(e, "no link 'floor' (the base link")) << e;
  e = load_error(kSimple, "other", "tip");
  EXPECT_TRUE(has(e, "link 'other' is not an ancestor of link 'tip'")) << e;
  EXPECT_TRUE(has(e, "tip <- l1 <- base")) << e;
  e = load_error(kSimple, "base", "other");
  EXPECT_TRUE(has(e, "no moving joint")) << e;
}

TEST(ChainModel, UnsupportedJointsAndBadInertiasAreRefused) {
  const std::string floating = robot(R"(<link name="base"/>
<joint name="free" type="floating"><parent link="base"/><child link="tip"/></joint>
<link name="tip"/>)");
  std::string e = load_error(floating);
  EXPECT_TRUE(has(e, "test.urdf:4:1: joint 'free': type floating cannot be part of a serial chain")) << e;

  const std::string mimic = robot(R"(<link name="base"/>
<joint name="a" type="continuous"><parent link="base"/><child link="mid"/></joint>
<link name="mid"/>
<joint name="b" type="continuous"><parent link="mid"/><child link="tip"/><mimic joint="a"/></joint>
<link name="tip"/>)");
  e = load_error(mimic);
  EXPECT_TRUE(has(e, "test.urdf:6:1: joint 'b': <mimic> joints are not supported")) << e;

  const std::string bad_inertia = robot(R"(<link name="base"/>
<joint name="j" type="continuous"><parent link="base"/><child link="tip"/></joint>
<link name="tip"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.5"/></inertial></link>)");
  e = load_error(bad_inertia);
  EXPECT_TRUE(has(e, "test.urdf:5:1: link 'tip': <inertia> is not a physical inertia")) << e;

  const std::string negative_mass = robot(R"(<link name="base"/>
<joint name="j" type="continuous"><parent link="base"/><child link="tip"/></joint>
<link name="tip"><inertial><mass value="-1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>)");
  e = load_error(negative_mass);
  EXPECT_TRUE(has(e, "link 'tip': <mass> must be finite and >= 0")) << e;
}

TEST(ChainModel, PrismaticJointMovesAlongItsAxis) {
  const std::string xml = robot(R"(<link name="base"/>
<joint name="slide" type="prismatic"><parent link="base"/><child link="tip"/><axis xyz="0 0 1"/>
  <limit lower="0" upper="0.5" effort="100" velocity="1"/></joint>
<link name="tip"><inertial><mass value="3"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>)");
  const ChainModel model = ChainModel::from_urdf_string(xml, "p.urdf", "base", "tip");
  ASSERT_EQ(model.dof(), 1);
  EXPECT_EQ(model.joints()[0].type, JointType::kPrismatic);
  ChainDynamics dyn(model, Eigen::Vector3d(0.0, 0.0, -9.81));
  Eigen::VectorXd tau(1);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.2), qd = Eigen::VectorXd::Constant(1, 0.3),
                        qdd = Eigen::VectorXd::Constant(1, 2.0);
  dyn.inverse_dynamics(q, qd, qdd, tau);
  EXPECT_NEAR(tau(0), 3.0 * (2.0 + 9.81), 1e-12);  // F = m (a + g)
}

}  // namespace
