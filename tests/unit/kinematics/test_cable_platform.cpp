// Tests of dynamics/cable_platform.hpp (header-only). They live here because they need the
// kinematics library for S_J; the dynamics family itself does not link it.
#include <dynamics/cable_platform.hpp>
#include <kinematics/cable_robot.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace servoflow;
using kinematics::Matrix6d;
using kinematics::Vector6d;

namespace {

struct Rig {
  kinematics::CableRobot robot{kinematics::make_icasbot_geometry(), kinematics::icasbot_home_pose()};
  dynamics::CablePlatform platform{};
  Matrix6d jacobian(const Vector6d& x) const {
    Matrix6d s;
    robot.jacobian(x, s);
    return s;
  }
};

Vector6d random_pose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> xy(-0.10, 0.10), z(0.70, 1.10), ang(-0.25, 0.25);
  Vector6d x;
  x << xy(rng), xy(rng), z(rng), ang(rng), ang(rng), ang(rng);
  return x;
}

// Independent second method: Newton-Euler in the world frame from the cable forces themselves
// (no S_J, no D, no C), converted to Euler-angle accelerations at the end.
Vector6d newton_euler(const Rig& rig, const Vector6d& x, const Vector6d& x_dot, const Vector6d& t,
                      kinematics::ZAxis z_axis) {
  const auto& g = rig.robot.geometry();
  const auto& pp = rig.platform.params();
  const Eigen::Matrix3d r = kinematics::rotation_zyx(x[3], x[4], x[5]);
  const Eigen::Matrix3d p = kinematics::euler_rate_matrix(x[3], x[4]);
  const Eigen::Matrix3d p_dot = kinematics::euler_rate_matrix_dot(x[3], x[4], x_dot[3], x_dot[4]);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d rb = r * g.platform_points[i];
    const Eigen::Vector3d l = g.anchors[i] - x.head<3>() - rb;
    const Eigen::Vector3d f = t[i] * l.normalized();
    force += f;
    moment += rb.cross(f);
  }
  Vector6d a;
  a.head<3>() = force / pp.mass + Eigen::Vector3d(0, 0, kinematics::gravity_sign(z_axis) * pp.gravity);
  const Eigen::Matrix3d i_w = r * pp.inertia * r.transpose();
  const Eigen::Vector3d w_w = r * p * x_dot.tail<3>();
  const Eigen::Vector3d w_dot_w = i_w.inverse() * (moment - w_w.cross(i_w * w_w));
  a.tail<3>() = p.inverse() * (r.transpose() * w_dot_w - p_dot * x_dot.tail<3>());
  return a;
}

}  // namespace

TEST(CablePlatform, HomeTensionsCarryOneSixthOfTheWeight) {
  const Rig rig;
  const Vector6d home = kinematics::icasbot_home_pose();
  const auto res = rig.platform.solve_tension(home, Vector6d::Zero(), Vector6d::Zero(), rig.jacobian(home));
  EXPECT_EQ(res.status, dynamics::TensionStatus::kOk);
  // Closed form: each cable carries m g / 6 vertically, T = m g q / (6 z).
  Eigen::VectorXd q(6);
  rig.robot.cable_lengths(home, q);
  const double expected = 1.0269 * 9.81 * q[0] / (6 * 0.85);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(res.tension[i], expected, 1e-9);
    EXPECT_NEAR(res.tension[i], 1.962, 5e-4);
    EXPECT_NEAR(0.015 * res.tension[i], 0.0294, 5e-5);
  }
  std::printf("home: T = %.6f N, r T = %.6f N m, cond(S_J) = %.3f\n", res.tension[0], 0.015 * res.tension[0],
              res.condition_number);
}

TEST(CablePlatform, ZUpGivesTheSameHomeTensions) {
  const kinematics::CableRobot robot(kinematics::make_icasbot_geometry(kinematics::ZAxis::kUp),
                                     kinematics::icasbot_home_pose(kinematics::ZAxis::kUp));
  dynamics::CablePlatformParams pp;
  pp.z_axis = kinematics::ZAxis::kUp;
  const dynamics::CablePlatform platform(pp);
  const Vector6d home = kinematics::icasbot_home_pose(kinematics::ZAxis::kUp);
  Matrix6d s;
  robot.jacobian(home, s);
  EXPECT_DOUBLE_EQ(platform.gravity_vector()[2], 1.0269 * 9.81);
  const auto res = platform.solve_tension(home, Vector6d::Zero(), Vector6d::Zero(), s);
  EXPECT_EQ(res.status, dynamics::TensionStatus::kOk);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(res.tension[i], 1.962, 5e-4);
}

TEST(CablePlatform, ForwardDynamicsAgreesWithNewtonEulerAndReproducesNu) {
  const Rig rig;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_ne = 0.0, worst_nu = 0.0;
  for (int n = 0; n < 100; ++n) {
    const Vector6d x = random_pose(rng);
    Vector6d x_dot, nu;
    for (int k = 0; k < 6; ++k) {
      x_dot[k] = 0.5 * u(rng);
      nu[k] = 2.0 * u(rng);
    }
    const Matrix6d s = rig.jacobian(x);
    const auto res = rig.platform.solve_tension(x, x_dot, nu, s);
    ASSERT_FALSE(res.singular);
    const Vector6d a = rig.platform.forward_dynamics(x, x_dot, res.tension, s);
    worst_nu = std::max(worst_nu, (a - nu).cwiseAbs().maxCoeff());
    const Vector6d a_ne = newton_euler(rig, x, x_dot, res.tension, kinematics::ZAxis::kDown);
    worst_ne = std::max(worst_ne, (a - a_ne).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_nu, 1e-9);
  EXPECT_LT(worst_ne, 1e-9);
  std::printf("forward dynamics: |a - nu| %.3g, |a - Newton-Euler| %.3g\n", worst_nu, worst_ne);
}

TEST(CablePlatform, TensionsStayPositiveAlongTheParabolaOfEq20) {
  const Rig rig;
  const double k = 5.0 / 5.69;
  double t_min = 1e9, t_max = -1e9;
  for (int n = 0; n <= 569; ++n) {
    const double t = 0.01 * n;
    Vector6d x = Vector6d::Zero(), x_dot = Vector6d::Zero(), x_ddot = Vector6d::Zero();
    x[0] = 0.01 * k * t;
    x[2] = 0.01 * (k * k * t * t + 85.0);
    x_dot[0] = 0.01 * k;
    x_dot[2] = 0.02 * k * k * t;
    x_ddot[2] = 0.02 * k * k;
    // On the desired path nu = X_ddot_d (Eq. 3 with zero error).
    const Vector6d nu = dynamics::computed_acceleration(x, x_dot, x_ddot, x, x_dot, Vector6d::Constant(100),
                                                        Vector6d::Constant(20));
    EXPECT_EQ(nu, x_ddot);
    const auto res = rig.platform.solve_tension(x, x_dot, nu, rig.jacobian(x));
    ASSERT_EQ(res.status, dynamics::TensionStatus::kOk) << "t = " << t;
    t_min = std::min(t_min, res.min_tension);
    t_max = std::max(t_max, res.tension.maxCoeff());
  }
  EXPECT_GT(t_min, 1.0);
  std::printf("parabola Eq. (20): tensions in [%.4f, %.4f] N\n", t_min, t_max);
}

TEST(CablePlatform, ReportsSlackIllConditioningAndSingularity) {
  const Rig rig;
  const Vector6d home = kinematics::icasbot_home_pose();
  const Matrix6d s = rig.jacobian(home);
  // Accelerating down (Z down: +z) faster than free fall needs cables that push.
  Vector6d nu = Vector6d::Zero();
  nu[2] = 2.0 * 9.81;
  auto res = rig.platform.solve_tension(home, Vector6d::Zero(), nu, s);
  EXPECT_TRUE(res.slack);
  EXPECT_EQ(res.status, dynamics::TensionStatus::kSlack);
  EXPECT_EQ(res.slack_mask, 0x3Fu);

  dynamics::CablePlatformParams pp;
  pp.min_tension = 2.5;
  res = dynamics::CablePlatform(pp).solve_tension(home, Vector6d::Zero(), Vector6d::Zero(), s);
  EXPECT_FALSE(res.slack);
  EXPECT_TRUE(res.below_min_tension);
  EXPECT_EQ(res.status, dynamics::TensionStatus::kBelowMinTension);

  pp = {};
  const double home_cond = rig.platform.solve_tension(home, Vector6d::Zero(), Vector6d::Zero(), s).condition_number;
  pp.max_condition_number = 0.5 * home_cond;
  res = dynamics::CablePlatform(pp).solve_tension(home, Vector6d::Zero(), Vector6d::Zero(), s);
  EXPECT_TRUE(res.ill_conditioned);
  EXPECT_EQ(res.status, dynamics::TensionStatus::kIllConditioned);

  // All cables attached at the centre: no moment arm, S_J loses its rotational rank.
  auto g = kinematics::make_icasbot_geometry();
  for (auto& b : g.platform_points) b.setZero();
  const kinematics::CableRobot point_robot(g, home);
  Matrix6d s_point;
  point_robot.jacobian(home, s_point);
  res = rig.platform.solve_tension(home, Vector6d::Zero(), Vector6d::Zero(), s_point);
  EXPECT_TRUE(res.singular);
  EXPECT_EQ(res.status, dynamics::TensionStatus::kSingular);
}

TEST(CablePlatform, MotorTorqueEq6) {
  // tau = r T + J beta_ddot + c beta_dot, at home with the paper's r T = 0.0294 N m.
  const double tau = dynamics::motor_torque(1.962, 2.0, 10.0, 0.015, 3e-3, 1e-3);
  EXPECT_NEAR(tau, 0.02943 + 0.03 + 0.002, 1e-12);
}

TEST(CablePlatform, RejectsBadParameters) {
  dynamics::CablePlatformParams pp;
  pp.mass = 0.0;
  EXPECT_THROW(dynamics::CablePlatform{pp}, std::invalid_argument);
  pp = {};
  pp.inertia(0, 0) = -1.0;
  EXPECT_THROW(dynamics::CablePlatform{pp}, std::invalid_argument);
}
