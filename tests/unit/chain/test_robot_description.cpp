// The robot file's drives checked against the chain: order, and every mismatch reported with
// the robot file, the URDF and the joint.
#include <chain/chain_model.hpp>
#include <chain/robot_description.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace {

using namespace servoflow::chain;

const std::string kTwoLink = SERVOFLOW_SOURCE_DIR "/graphs/two_link/robot.urdf";

JointDrive drive(const std::string& joint, int line) {
  JointDrive d;
  d.joint = joint;
  d.where = "robot.yaml:" + std::to_string(line) + ":3";
  return d;
}

std::string match_error(const ChainModel& m, const RobotDescription& r) {
  try {
    match_drives(m, r);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Drives : ::testing::Test {
  ChainModel model = ChainModel::from_urdf_file(kTwoLink, "base", "tool");
  RobotDescription robot{"robot.yaml", {drive("joint2", 10), drive("joint1", 20)}, 24.0};
};

TEST_F(Drives, OrderedLikeTheChain) {
  robot.drives[0].counts_per_rev = 1000;
  const auto d = match_drives(model, robot);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0].joint, "joint1");
  EXPECT_EQ(d[1].joint, "joint2");
  EXPECT_EQ(d[1].counts_per_rev, 1000);
}

TEST_F(Drives, UnknownJointFixedJointDuplicateAndMissingMotor) {
  robot.drives.push_back(drive("wrist", 30));
  std::string e = match_error(model, robot);
  EXPECT_TRUE(has(e, "robot.yaml:30:3: motor for joint 'wrist': ")) << e;
  EXPECT_TRUE(has(e, "robot.urdf has no joint of that name (the chain's joints: joint1, joint2)")) << e;

  robot.drives.back() = drive("tool_joint", 31);
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "robot.yaml:31:3: motor for joint 'tool_joint': the joint is in")) << e;
  EXPECT_TRUE(has(e, "but not in the chain from 'base' to 'tool' (or it is fixed)")) << e;

  robot.drives.back() = drive("joint1", 32);
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "robot.yaml:32:3: motor for joint 'joint1': the joint already has a motor (robot.yaml:20:3)")) << e;

  robot.drives.pop_back();
  robot.drives.pop_back();
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "robot.yaml: joint 'joint1' of the chain from 'base' to 'tool'")) << e;
  EXPECT_TRUE(has(e, "has no motor")) << e;
}

TEST_F(Drives, JointsOutsideTheChainAreNotInIt) {
  // Cut the chain at link1: joint2 exists in the URDF but is not in base -> link1.
  const ChainModel short_chain = ChainModel::from_urdf_file(kTwoLink, "base", "link1");
  const std::string e = match_error(short_chain, robot);
  EXPECT_TRUE(has(e, "motor for joint 'joint2': the joint is in")) << e;
  EXPECT_TRUE(has(e, "not in the chain from 'base' to 'link1'")) << e;
}

TEST_F(Drives, BadValuesNameTheJoint) {
  robot.drives[1].motor.L = 0.0;
  std::string e = match_error(model, robot);
  EXPECT_TRUE(has(e, "robot.yaml:20:3: motor for joint 'joint1': ThirdOrderMotorParams: L must be finite and > 0")) << e;
  robot.drives[1].motor.L = 1e-3;
  robot.drives[1].counts_per_rev = 0;
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "counts_per_rev must be > 0")) << e;
  robot.drives[1].counts_per_rev = 10;
  robot.drives[1].friction.coulomb = -1.0;
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "friction coulomb must be finite and >= 0")) << e;
  robot.drives[1].friction.coulomb = 1.0;
  robot.drives[1].friction.coulomb_velocity = 0.0;
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "friction coulomb_velocity must be finite and > 0")) << e;
  robot.drives[1].friction.coulomb_velocity = 0.01;
  robot.voltage_limit = -5.0;
  e = match_error(model, robot);
  EXPECT_TRUE(has(e, "robot.yaml: supply voltage_limit must be finite and > 0")) << e;
}

}  // namespace
