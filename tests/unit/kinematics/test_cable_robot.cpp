#include <dynamics/cable_platform.hpp>
#include <kinematics/cable_robot.hpp>

#include "alloc_counter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace servoflow::kinematics;

namespace {

Vector6d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(-0.10, 0.10), z(0.70, 1.10), tilt(-0.20, 0.20), yaw(-0.30, 0.30);
  Vector6d x;
  x << xy(rng), xy(rng), z(rng), tilt(rng), tilt(rng), yaw(rng);
  return x;
}

Vector6d random_rate(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  Vector6d v;
  for (int k = 0; k < 6; ++k) v[k] = d(rng);
  return v;
}

CableRobot icasbot() { return CableRobot(make_icasbot_geometry(), icasbot_home_pose()); }

}  // namespace

TEST(CableRobot, HomeCableLengthMatchesInterpretation) {
  const CableRobot robot = icasbot();
  Eigen::VectorXd q(6);
  robot.cable_lengths(icasbot_home_pose(), q);
  // Closed form: sqrt(0.6^2 + 0.12^2 - 2*0.6*0.12*cos(40 deg) + 0.85^2).
  const double expected = std::sqrt(0.36 + 0.0144 - 0.144 * std::cos(40.0 * M_PI / 180.0) + 0.7225);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(q[i], expected, 1e-12);
    EXPECT_NEAR(q[i], 0.9933, 5e-5);
  }
  Eigen::VectorXd beta(6);
  robot.drum_angles(icasbot_home_pose(), beta);
  EXPECT_LT(beta.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CableRobot, ZUpIsTheMirrorOfZDown) {
  const CableRobot down = icasbot();
  const CableRobot up(make_icasbot_geometry(ZAxis::kUp), icasbot_home_pose(ZAxis::kUp));
  std::mt19937_64 rng(7);
  Eigen::VectorXd qd(6), qu(6);
  for (int n = 0; n < 20; ++n) {
    // Translations only: with the anchors in Z = 0, flipping z mirrors every cable exactly.
    Vector6d x = random_pose(rng);
    x.tail<3>().setZero();
    Vector6d xm = x;
    xm[2] = -x[2];
    down.cable_lengths(x, qd);
    up.cable_lengths(xm, qu);
    EXPECT_LT((qd - qu).cwiseAbs().maxCoeff(), 1e-14);
  }
  EXPECT_DOUBLE_EQ(icasbot_home_pose(ZAxis::kUp)[2], -0.85);
}

TEST(CableRobot, JacobianMatchesCentralDifference) {
  const CableRobot robot = icasbot();
  std::mt19937_64 rng(42);
  MatrixX6d s(6, 6), s_num(6, 6);
  Eigen::VectorXd qp(6), qm(6);
  double worst = 0.0;
  for (int n = 0; n < 50; ++n) {
    const Vector6d x = random_pose(rng);
    robot.jacobian(x, s);
    const double h = 1e-6;
    for (int k = 0; k < 6; ++k) {
      Vector6d xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      robot.cable_lengths(xp, qp);
      robot.cable_lengths(xm, qm);
      s_num.col(k) = (qp - qm) / (2 * h);
    }
    worst = std::max(worst, (s - s_num).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-7);
  std::printf("S_J vs central difference: max abs error %.3g\n", worst);
}

TEST(CableRobot, JacobianDotMatchesDerivativeAlongMotion) {
  const CableRobot robot = icasbot();
  std::mt19937_64 rng(43);
  MatrixX6d sd(6, 6), sp(6, 6), sm(6, 6);
  double worst = 0.0;
  for (int n = 0; n < 50; ++n) {
    const Vector6d x = random_pose(rng);
    const Vector6d v = random_rate(rng);
    robot.jacobian_dot(x, v, sd);
    const double h = 1e-6;
    robot.jacobian(x + h * v, sp);
    robot.jacobian(x - h * v, sm);
    worst = std::max(worst, (sd - (sp - sm) / (2 * h)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-7);
  std::printf("dS_J/dt vs central difference: max abs error %.3g\n", worst);
}

TEST(CableRobot, DrumRatesAndAccelerationsMatchFiniteDifferencesOfBeta) {
  const CableRobot robot = icasbot();
  std::mt19937_64 rng(44);
  Eigen::VectorXd b0(6), bp(6), bm(6), bd(6), bdd(6);
  double worst_rate = 0.0, worst_acc = 0.0;
  for (int n = 0; n < 20; ++n) {
    const Vector6d x0 = random_pose(rng);
    const Vector6d v = 0.3 * random_rate(rng);
    const Vector6d a = 0.3 * random_rate(rng);
    auto pose = [&](double t) -> Vector6d { return x0 + v * t + 0.5 * a * t * t; };
    const double h = 1e-3;
    robot.drum_angles(pose(0.0), b0);
    robot.drum_angles(pose(h), bp);
    robot.drum_angles(pose(-h), bm);
    robot.drum_rates(x0, v, bd);
    robot.drum_accelerations(x0, v, a, bdd);
    worst_rate = std::max(worst_rate, (bd - (bp - bm) / (2 * h)).cwiseAbs().maxCoeff());
    worst_acc = std::max(worst_acc, (bdd - (bp - 2 * b0 + bm) / (h * h)).cwiseAbs().maxCoeff());
  }
  // Truncation of the difference quotients is O(h^2) ~ 1e-6 of beta's third/fourth derivative.
  EXPECT_LT(worst_rate, 1e-5);
  EXPECT_LT(worst_acc, 1e-4);
  std::printf("beta_dot / beta_ddot vs finite differences: %.3g / %.3g\n", worst_rate, worst_acc);
}

TEST(CableRobot, DrumAngleSignWindsWhenPlatformRises) {
  const CableRobot robot = icasbot();
  Vector6d up = icasbot_home_pose();
  up[2] -= 0.01;  // Z down: a smaller z is higher
  Eigen::VectorXd beta(6);
  robot.drum_angles(up, beta);
  EXPECT_GT(beta.minCoeff(), 0.0);
}

TEST(CableForwardKinematics, RoundTripOverRandomPoses) {
  const CableRobot robot = icasbot();
  const CableForwardKinematics fk(robot);
  std::mt19937_64 rng(2024);
  Eigen::VectorXd q(6);
  double worst = 0.0;
  int max_iter = 0;
  for (int n = 0; n < 200; ++n) {
    const Vector6d x = random_pose(rng);
    robot.cable_lengths(x, q);
    const FkResult r = fk.solve(q, icasbot_home_pose());
    ASSERT_TRUE(r.converged) << to_string(r.status) << " residual " << r.residual;
    EXPECT_EQ(r.status, FkStatus::kConverged);
    EXPECT_LE(r.residual, 1e-12);
    worst = std::max(worst, (r.pose - x).cwiseAbs().maxCoeff());
    max_iter = std::max(max_iter, r.iterations);
  }
  EXPECT_LT(worst, 1e-9);
  std::printf("FK(IK(X)): max pose error %.3g over 200 poses, max %d iterations\n", worst, max_iter);
}

TEST(CableForwardKinematics, WorksWithMoreThanSixCables) {
  CableRobotGeometry g = make_icasbot_geometry();
  // Two extra cables on the mid-sides: an over-constrained 8-cable robot.
  g.anchors.emplace_back(0.6, 0.0, 0.0);
  g.platform_points.emplace_back(0.12, 0.0, 0.0);
  g.anchors.emplace_back(-0.6, 0.0, 0.0);
  g.platform_points.emplace_back(-0.12, 0.0, 0.0);
  const CableRobot robot(g, icasbot_home_pose());
  const CableForwardKinematics fk(robot);
  std::mt19937_64 rng(5);
  Eigen::VectorXd q(8);
  for (int n = 0; n < 20; ++n) {
    const Vector6d x = random_pose(rng);
    robot.cable_lengths(x, q);
    const FkResult r = fk.solve(q, icasbot_home_pose());
    ASSERT_TRUE(r.converged);
    EXPECT_LT((r.pose - x).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(CableForwardKinematics, ReportsFailureForImpossibleLengths) {
  const CableForwardKinematics fk(icasbot());
  // Anchors are up to 1.2 m apart, platform points at most 0.24 m: no pose has every cable 0.1 m.
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(6, 0.1);
  const FkResult r = fk.solve(q, icasbot_home_pose());
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.status, FkStatus::kConverged);
  EXPECT_GT(r.residual, 0.05);
  std::printf("impossible lengths: status %s after %d iterations, residual %.3g m\n", to_string(r.status),
              r.iterations, r.residual);

  Eigen::VectorXd wrong_size = Eigen::VectorXd::Constant(5, 1.0);
  EXPECT_EQ(fk.solve(wrong_size, icasbot_home_pose()).status, FkStatus::kInvalidInput);
  Eigen::VectorXd nan = Eigen::VectorXd::Constant(6, 1.0);
  nan[2] = std::nan("");
  EXPECT_EQ(fk.solve(nan, icasbot_home_pose()).status, FkStatus::kInvalidInput);
}

TEST(CableRobot, RejectsBadGeometry) {
  CableRobotGeometry g = make_icasbot_geometry();
  g.platform_points.pop_back();
  EXPECT_THROW(CableRobot(g, icasbot_home_pose()), std::invalid_argument);
  g = make_icasbot_geometry();
  g.drum_radius = 0.0;
  EXPECT_THROW(CableRobot(g, icasbot_home_pose()), std::invalid_argument);
  g = make_icasbot_geometry();
  g.anchors.resize(5);
  g.platform_points.resize(5);
  EXPECT_THROW(CableRobot(g, icasbot_home_pose()), std::invalid_argument);
}

// Covers the dynamics header's per-call functions too.
TEST(CableRobot, PerCallFunctionsDoNotAllocate) {
  const CableRobot robot = icasbot();
  const CableForwardKinematics fk(robot);
  const servoflow::dynamics::CablePlatform platform;
  Eigen::VectorXd q(6), beta(6), bd(6), bdd(6);
  MatrixX6d s(6, 6), sd(6, 6);
  Eigen::Matrix<double, 6, 6> s_fixed;
  Vector6d x = icasbot_home_pose();
  x[0] = 0.03;
  x[4] = 0.05;
  const Vector6d v = Vector6d::Constant(0.1);
  long count = 0;
  {
    servoflow_test::AllocationCounter counter;
    robot.cable_lengths(x, q);
    robot.jacobian(x, s);
    robot.jacobian(x, s_fixed);
    robot.jacobian_dot(x, v, sd);
    robot.drum_angles(x, beta);
    robot.drum_rates(x, v, bd);
    robot.drum_accelerations(x, v, v, bdd);
    robot.lengths_from_drum_angles(beta, q);
    const FkResult r = fk.solve(q, icasbot_home_pose());
    EXPECT_TRUE(r.converged);
    const auto t = platform.solve_tension(x, v, v, s_fixed);
    const Vector6d a = platform.forward_dynamics(x, v, t.tension, s_fixed);
    EXPECT_TRUE(a.allFinite());
    count = counter.count();
  }
  EXPECT_EQ(count, 0);
  // The counter itself must see an allocation, or the check above proves nothing.
  {
    servoflow_test::AllocationCounter counter;
    Eigen::VectorXd heap(100);
    heap.setConstant(1.0);
    volatile double sink = heap.sum();  // keeps the compiler from eliding the allocation
    (void)sink;
    EXPECT_GT(counter.count(), 0);
  }
}
