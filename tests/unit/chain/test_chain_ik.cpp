// Inverse kinematics round trips: random joint configurations inside the limits, their tip pose
// by forward kinematics, solved back from a seed; success rates printed and bounded below.
// Also: failures leave the joints where they were, limits hold, jumps are refused.
#include <chain/chain_ik.hpp>
#include <chain/chain_kinematics.hpp>
#include <chain/chain_model.hpp>
#include <kinematics/euler_zyx.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>

namespace {

using namespace servoflow;
using Eigen::VectorXd;

const std::string kTwoLink = SERVOFLOW_SOURCE_DIR "/graphs/two_link/robot.urdf";
const std::string kArm6 = SERVOFLOW_SOURCE_DIR "/graphs/arm6/robot.urdf";

chain::IkConfig planar_config() {
  chain::IkConfig c;
  c.weights << 1, 0, 1, 0, 0, 0;  // the two-link arm reaches x and z; its pitch follows
  return c;
}

struct RoundTrips {
  int solved = 0;
  int trials = 0;
  double worst_position = 0.0;     // m, recomputed by forward kinematics
  double worst_orientation = 0.0;  // rad
  int failed_at_limit = 0;         // failures whose best iterate has a joint on a position limit
  double rate() const { return static_cast<double>(solved) / trials; }
};

// Targets from random q in [-range, range]; the seed is q_true + noise, or the fixed
// configuration `cold` if noise < 0.
RoundTrips round_trips(const chain::ChainModel& model, const chain::IkConfig& config, int trials, double range,
                       double seed_noise, unsigned seed, const VectorXd& cold = VectorXd()) {
  chain::ChainKinematics kin(model);
  chain::ChainIk ik(model, config);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RoundTrips r;
  r.trials = trials;
  const int n = model.dof();
  for (int t = 0; t < trials; ++t) {
    VectorXd q_true(n), q(n);
    for (int i = 0; i < n; ++i) q_true(i) = range * u(rng);
    const chain::Vector6d target = kin.forward(q_true).pose;
    for (int i = 0; i < n; ++i) q(i) = seed_noise < 0 ? cold(i) : q_true(i) + seed_noise * u(rng);
    if (ik.solve(target, q).status != chain::IkStatus::kConverged) {
      for (int i = 0; i < n; ++i) {
        const chain::ChainJoint& j = model.joints()[static_cast<std::size_t>(i)];
        const double x = ik.last_iterate()(i);
        if (j.has_position_limits && (x <= j.lower + 1e-9 || x >= j.upper - 1e-9)) {
          ++r.failed_at_limit;
          break;
        }
      }
      continue;
    }
    ++r.solved;
    const chain::TipState& tip = kin.forward(q);
    for (int k = 0; k < 3; ++k)
      if (config.weights(k) > 0) r.worst_position = std::max(r.worst_position, std::abs(tip.position(k) - target(k)));
    if (config.weights.tail<3>().minCoeff() > 0) {
      const Eigen::Matrix3d rt = kinematics::rotation_zyx(target(3), target(4), target(5));
      r.worst_orientation = std::max(r.worst_orientation, Eigen::AngleAxisd(rt * tip.rotation.transpose()).angle());
    }
  }
  return r;
}

void report(const char* what, const RoundTrips& r) {
  std::printf("IK %s: %d/%d solved (%.1f %%; %d of the failures stopped on a joint limit), worst position error "
              "%.2g m, orientation %.2g rad\n",
              what, r.solved, r.trials, 100.0 * r.rate(), r.failed_at_limit, r.worst_position, r.worst_orientation);
}

TEST(ChainIk, TwoLinkRoundTrips) {
  const chain::ChainModel model = chain::ChainModel::from_urdf_file(kTwoLink, "base", "tool");
  const RoundTrips near = round_trips(model, planar_config(), 1000, 3.0, 0.3, 1);
  report("two-link, seed within 0.3 rad", near);
  EXPECT_GE(near.rate(), 0.99);
  EXPECT_LT(near.worst_position, 2e-6);
  // From one fixed seed for every target (either elbow branch counts; not the stretched arm: at
  // q2 = 0 the gradient Jᵀe has no radial component and q2 never leaves 0). A local solver that
  // respects the ±π limits cannot go round them: every failure must end on a limit, and with
  // the same arm on continuous joints every target is reached.
  const Eigen::Vector2d cold_seed(0.3, 0.8);
  const RoundTrips cold = round_trips(model, planar_config(), 1000, 3.0, -1.0, 2, cold_seed);
  report("two-link, seed (0.3, 0.8) for every target", cold);
  EXPECT_GE(cold.rate(), 0.7);
  EXPECT_EQ(cold.failed_at_limit, cold.trials - cold.solved);
  std::ifstream in(kTwoLink);
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t at = urdf.find("\"revolute\""); at != std::string::npos; at = urdf.find("\"revolute\""))
    urdf.replace(at, 10, "\"continuous\"");
  const chain::ChainModel unlimited = chain::ChainModel::from_urdf_string(urdf, "continuous.urdf", "base", "tool");
  const RoundTrips free = round_trips(unlimited, planar_config(), 1000, 3.0, -1.0, 2, cold_seed);
  report("two-link on continuous joints, seed (0.3, 0.8)", free);
  EXPECT_GE(free.rate(), 0.99);
}

TEST(ChainIk, SixJointRoundTrips) {
  const chain::ChainModel model = chain::ChainModel::from_urdf_file(kArm6, "base_link", "tool0");
  chain::IkConfig c;
  c.max_iterations = 200;
  const RoundTrips near = round_trips(model, c, 500, M_PI, 0.2, 3);
  report("UR5e, seed within 0.2 rad", near);
  EXPECT_GE(near.rate(), 0.98);
  EXPECT_LT(near.worst_position, 2e-6);
  EXPECT_LT(near.worst_orientation, 2e-6);
  const RoundTrips far = round_trips(model, c, 500, M_PI, 1.0, 4);
  report("UR5e, seed within 1 rad", far);
  EXPECT_GE(far.rate(), 0.7);
}

TEST(ChainIk, UnreachableTargetLeavesTheJointsAlone) {
  const chain::ChainModel model = chain::ChainModel::from_urdf_file(kTwoLink, "base", "tool");
  chain::ChainIk ik(model, planar_config());
  VectorXd q(2);
  q << 0.3, 0.4;
  const VectorXd before = q;
  chain::Vector6d target = chain::Vector6d::Zero();
  target(0) = 2.5;  // the arm reaches 2 m
  const chain::IkResult r = ik.solve(target, q);
  EXPECT_EQ(r.status, chain::IkStatus::kNotConverged);
  EXPECT_EQ(q, before);
  EXPECT_NEAR(r.position_error, 0.5, 1e-3);  // the best it can do: stretched towards x
  EXPECT_NEAR(ik.last_iterate()(1), 0.0, 1e-2);

  target(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ik.solve(target, q).status, chain::IkStatus::kInvalidTarget);
  EXPECT_EQ(q, before);
}

TEST(ChainIk, JointLimitsHoldAndJumpsAreRefused) {
  // The two-link arm with joint 2 limited to [0, 1]: a target that needs q2 < 0 from a seed on
  // that side cannot be reached inside the limits without the other branch.
  const std::string urdf = R"(<robot name="r">
  <link name="base"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 -1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <link name="l1"/>
  <joint name="b" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint>
  <link name="l2"/>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tip"/><origin xyz="1 0 0"/></joint>
  <link name="tip"/>
</robot>)";
  const chain::ChainModel model = chain::ChainModel::from_urdf_string(urdf, "limited.urdf", "base", "tip");
  chain::ChainKinematics kin(model);
  VectorXd q_true(2);
  q_true << 0.5, -0.6;  // q2 outside [0, 1]
  const chain::Vector6d target = kin.forward(q_true).pose;
  chain::ChainIk ik(model, planar_config());
  VectorXd q(2);
  q << 0.4, 0.2;
  const chain::IkResult r = ik.solve(target, q);
  // The mirror solution (q2 = +0.6) is inside the limits and reaches the same point.
  ASSERT_EQ(r.status, chain::IkStatus::kConverged);
  EXPECT_GE(q(1), 0.0);
  EXPECT_LE(q(1), 1.0);
  EXPECT_NEAR(q(1), 0.6, 1e-5);
  for (int k = 0; k < 3; k += 2) EXPECT_NEAR(kin.forward(q).position(k), target(k), 1e-6);

  // The same solve with a step bound below the move it needs is refused, joints unchanged.
  chain::IkConfig c = planar_config();
  c.max_joint_step = 0.1;
  chain::ChainIk bounded(model, c);
  q << 0.4, 0.2;
  EXPECT_EQ(bounded.solve(target, q).status, chain::IkStatus::kJointStep);
  EXPECT_EQ(q, (VectorXd(2) << 0.4, 0.2).finished());
}

TEST(ChainIk, WarmStartFollowsASmoothPathInFewIterations) {
  const chain::ChainModel model = chain::ChainModel::from_urdf_file(kArm6, "base_link", "tool0");
  chain::ChainKinematics kin(model);
  chain::IkConfig c;
  c.max_joint_step = 0.05;  // 1 kHz along a path of ~1 rad/s never needs more
  chain::ChainIk ik(model, c);
  VectorXd q_path(6), q(6);
  q_path << 0.1, -1.2, 1.4, -1.6, -1.5, 0.2;
  q = q_path;
  int worst_iterations = 0;
  for (int k = 1; k <= 1000; ++k) {
    const double t = k * 1e-3;
    VectorXd qt = q_path;
    qt(0) += 0.5 * std::sin(2.0 * t);
    qt(1) += 0.3 * std::sin(3.0 * t);
    qt(4) += 0.4 * std::cos(1.5 * t) - 0.4;
    const chain::IkResult r = ik.solve(kin.forward(qt).pose, q);
    ASSERT_EQ(r.status, chain::IkStatus::kConverged) << "k=" << k;
    worst_iterations = std::max(worst_iterations, r.iterations);
    ASSERT_LT((q - qt).cwiseAbs().maxCoeff(), 1e-4) << "k=" << k;
  }
  std::printf("IK warm-started along a 1 kHz path: at most %d iterations per sample\n", worst_iterations);
  EXPECT_LE(worst_iterations, 5);
}

// Joint rates from the pose rate forward kinematics gives: back to q̇ away from singularities.
TEST(ChainIk, JointRatesInvertThePoseRate) {
  const chain::ChainModel arm6 = chain::ChainModel::from_urdf_file(kArm6, "base_link", "tool0");
  const chain::ChainModel two = chain::ChainModel::from_urdf_file(kTwoLink, "base", "tool");
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const auto& [model, config] : {std::pair{&arm6, chain::IkConfig{}}, std::pair{&two, planar_config()}}) {
    chain::ChainKinematics kin(*model);
    chain::IkConfig c = config;
    c.initial_damping = 1e-6;
    chain::ChainIk ik(*model, c);
    const int n = model->dof();
    int checked = 0;
    for (int t = 0; t < 200; ++t) {
      VectorXd q(n), qd(n), back(n);
      for (int i = 0; i < n; ++i) {
        q(i) = 2.5 * u(rng);
        qd(i) = u(rng);
      }
      const chain::TipState tip = kin.forward(q, qd);
      const Eigen::JacobiSVD<chain::Jacobian> svd(c.weights.asDiagonal() * kin.jacobian(q));
      if (tip.euler_singular || svd.singularValues()(n - 1) < 0.05) continue;  // near a singularity
      const double residual = ik.joint_rates(q, tip.pose_rate, back);
      EXPECT_LT(residual, 1e-9);
      EXPECT_LT((back - qd).cwiseAbs().maxCoeff(), 1e-8) << "dof " << n << " trial " << t;
      ++checked;
    }
    EXPECT_GT(checked, 100);
  }
}

}  // namespace
