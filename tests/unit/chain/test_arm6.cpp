// graphs/arm6: the UR5e's URDF against its DH closed form, and its robot file against the
// sizing rules it states.
#include <chain/chain_dynamics.hpp>
#include <chain/chain_kinematics.hpp>
#include <chain/chain_model.hpp>
#include <chain/robot_description.hpp>
#include <motor/third_order_motor.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <random>

#include "robot_file.hpp"

namespace {

using namespace servoflow;
using Vector6 = Eigen::Matrix<double, 6, 1>;

const std::string kRobotFile = SERVOFLOW_SOURCE_DIR "/graphs/arm6/robot.yaml";

// UR5e, Universal Robots' published DH table (standard convention).
constexpr double kA[6] = {0.0, -0.425, -0.3922, 0.0, 0.0, 0.0};
constexpr double kD[6] = {0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996};
constexpr double kAlpha[6] = {M_PI / 2, 0.0, 0.0, M_PI / 2, -M_PI / 2, 0.0};

// T = Π Rz(θi) Tz(di) Tx(ai) Rx(αi).
Eigen::Isometry3d dh_forward(const Vector6& q) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    t = t * Eigen::AngleAxisd(q(i), Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(kA[i], 0.0, kD[i]) *
        Eigen::AngleAxisd(kAlpha[i], Eigen::Vector3d::UnitX());
  }
  return t;
}

struct Arm6 : ::testing::Test {
  servoflow_test::RobotFile file = servoflow_test::read_robot_file(kRobotFile);
  chain::ChainModel model = servoflow_test::load_chain(file);
};

TEST_F(Arm6, LoadsSixRevoluteJointsWithTheirLimits) {
  ASSERT_EQ(model.dof(), 6);
  const char* names[6] = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                          "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  const double effort[6] = {150, 150, 150, 28, 28, 28};
  for (int i = 0; i < 6; ++i) {
    const chain::ChainJoint& j = model.joints()[static_cast<std::size_t>(i)];
    EXPECT_EQ(j.name, names[i]);
    EXPECT_DOUBLE_EQ(j.max_effort, effort[i]);
    EXPECT_DOUBLE_EQ(j.max_velocity, M_PI);
    EXPECT_DOUBLE_EQ(j.upper, 2.0 * M_PI);
  }
  EXPECT_NEAR(model.moving_mass(), 3.761 + 8.058 + 2.846 + 1.37 + 1.3 + 0.365, 1e-12);
}

TEST_F(Arm6, ForwardKinematicsIsTheDhClosedForm) {
  chain::ChainKinematics kin(model);
  // The zero pose in closed form: the flange at (a2 + a3, -(d4 + d6), d1 - d5).
  const chain::TipState& home = kin.forward(Vector6::Zero());
  EXPECT_NEAR(home.position.x(), -0.425 - 0.3922, 1e-12);
  EXPECT_NEAR(home.position.y(), -(0.1333 + 0.0996), 1e-12);
  EXPECT_NEAR(home.position.z(), 0.1625 - 0.0997, 1e-12);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-M_PI, M_PI);
  for (int n = 0; n < 6; ++n) {
    Vector6 q;
    for (int i = 0; i < 6; ++i) q(i) = u(rng);
    if (n == 1) q << 0.0, -M_PI / 2, 0.0, -M_PI / 2, 0.0, 0.0;  // UR's upright pose
    const Eigen::Isometry3d t = dh_forward(q);
    const chain::TipState& tip = kin.forward(q);
    EXPECT_LT((tip.position - t.translation()).norm(), 1e-12) << "n=" << n;
    EXPECT_LT((tip.rotation - t.linear()).cwiseAbs().maxCoeff(), 1e-12) << "n=" << n;
  }
}

// Each link's centre of mass sits where UR's table puts it in that link's DH frame: with gravity
// g along +x the shoulder pan joint holds G = -Σ (p_i × m_i g x̂)_z = Σ m_i g (p_i)_y, p_i from
// the DH closed form.
TEST_F(Arm6, CentresOfMassAreUrsInTheDhFrames) {
  const double mass[6] = {3.761, 8.058, 2.846, 1.37, 1.3, 0.365};
  const Eigen::Vector3d com[6] = {{0, -0.02561, 0.00193}, {0.2125, 0, 0.11336}, {0.15, 0, 0.0265},
                                  {0, -0.0018, 0.01634},  {0, 0.0018, 0.01634},  {0, 0, -0.001159}};
  chain::ChainDynamics dyn(model, Eigen::Vector3d(9.81, 0.0, 0.0));
  Eigen::VectorXd g(6);
  const Vector6 q = (Vector6() << 0.3, -1.1, 0.8, -0.5, 1.2, 0.4).finished();
  dyn.gravity(q, g);
  double expected = 0.0;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    t = t * Eigen::AngleAxisd(q(i), Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(kA[i], 0.0, kD[i]) *
        Eigen::AngleAxisd(kAlpha[i], Eigen::Vector3d::UnitX());
    const Eigen::Vector3d p = t * com[i];
    expected += mass[i] * 9.81 * p.y();
  }
  EXPECT_NEAR(g(0), expected, 1e-10);
}

// The robot file's drives obey its own rules: stall torque at 48 V = the URDF's effort, no-load
// speed at 48 V = twice the URDF's velocity, L/R = 0.5 ms, R Jm/(Km Kb) = 5 ms, Bm = Jm/0.5 s.
TEST_F(Arm6, DrivesAreSizedFromThePublishedTorquesAndSpeeds) {
  const std::vector<chain::JointDrive> drives = chain::match_drives(model, file.description);
  ASSERT_EQ(drives.size(), 6u);
  const double v = file.description.voltage_limit;
  EXPECT_EQ(v, 48.0);
  for (std::size_t i = 0; i < 6; ++i) {
    const motor::ThirdOrderMotorParams& m = drives[i].motor;
    const chain::ChainJoint& j = model.joints()[i];
    EXPECT_NEAR(m.r, 1.0 / 101.0, 1e-8);
    EXPECT_NEAR((m.Km / m.r) * v / m.R, j.max_effort, 1e-4 * j.max_effort) << j.name;
    EXPECT_NEAR(m.r * v / m.Kb, 2.0 * j.max_velocity, 1e-4 * j.max_velocity) << j.name;
    EXPECT_NEAR(m.L / m.R, 0.5e-3, 1e-8) << j.name;
    EXPECT_NEAR(m.R * m.Jm / (m.Km * m.Kb), 5e-3, 1e-7) << j.name;
    EXPECT_NEAR(m.Bm, m.Jm / 0.5, 1e-3 * m.Bm) << j.name;
    EXPECT_NEAR(drives[i].friction.coulomb, 0.02 * j.max_effort, 1e-9) << j.name;
    EXPECT_NEAR(drives[i].friction.viscous * j.max_velocity, 0.02 * j.max_effort, 1e-4) << j.name;
    EXPECT_NO_THROW(motor::ThirdOrderMotor{m});
  }
}

}  // namespace
