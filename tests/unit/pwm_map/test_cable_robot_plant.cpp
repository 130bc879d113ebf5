// Tests of plants/cable_robot_plant.hpp (header-only): here because they drive the plant with the
// PWM map and need the kinematics library.
#include <plants/cable_robot_plant.hpp>
#include <pwm_map/pwm_map.hpp>

#include "../kinematics/alloc_counter.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace servoflow;
using kinematics::Vector6d;

namespace {

// Feedforward from the steady-state table for a constant desired drum speed, using the load torque
// r T the plant currently shows (the truth, so the test isolates plant/map consistency).
Vector6d duties_for(const pwm_map::PwmMap& map, const plants::CableRobotPlant& plant, const Vector6d& speed) {
  Vector6d u;
  for (int i = 0; i < 6; ++i)
    u[i] = map.evaluate(static_cast<std::size_t>(i), speed[i], plant.state().load_torque[i],
                        pwm_map::PwmRegime::kSteadyState)
               .signed_fraction;
  return u;
}

}  // namespace

TEST(CableRobotPlant, HomePwmHoldsThePlatformAtHome) {
  plants::CableRobotPlant plant;
  const pwm_map::PwmMap map;
  const Vector6d home = kinematics::icasbot_home_pose();
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(plant.state().tension[i], 1.962, 5e-4);
  const Vector6d u = duties_for(map, plant, Vector6d::Zero());
  for (int k = 0; k < 100; ++k) plant.step(u, 0.01);
  const auto& s = plant.state();
  EXPECT_LT((s.pose - home).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(s.drum_speed.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(s.stuck_mask, 0x3Fu);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(s.tension[i], 1.962, 5e-4);
    EXPECT_NEAR(s.load_torque[i], 0.0294, 5e-5);
  }
  EXPECT_FALSE(s.slack);
  EXPECT_FALSE(s.fk_failed);
  std::printf("home hold: duty motor 1 = %.4f, pose error %.3g m after 1 s\n", u[0],
              (s.pose - home).cwiseAbs().maxCoeff());
}

TEST(CableRobotPlant, DrumsSettleAtTheDesiredSpeedWithTableFeedforward) {
  const pwm_map::PwmMap map;
  for (double w : {2.0, -2.0}) {  // rad/s: +2 winds (platform rises), -2 pays out
    plants::CableRobotPlant plant;
    const Vector6d speed = Vector6d::Constant(w);
    Vector6d u = Vector6d::Zero(), load = Vector6d::Zero();
    for (int k = 0; k < 150; ++k) {
      load = plant.state().load_torque;
      u = duties_for(map, plant, speed);
      plant.step(u, 0.01);
    }
    const auto& s = plant.state();
    const double err = (s.drum_speed - speed).cwiseAbs().maxCoeff();
    // Not exact: the tension drifts as the platform moves (T1 1.96 -> 2.01 N over 6 cm) and the
    // first-order drum (0.1-0.2 s at 19 rpm) lags the feedforward that follows it. The lag alone:
    double lag = 0.0;
    for (int i = 0; i < 6; ++i)
      lag = std::max(lag, std::abs(plant.drum_motor(i).steady_state_speed(u[i], load[i]) - w));
    EXPECT_LT(lag, 1e-12);  // the map's duty is exactly the one whose steady state is w at that load
    EXPECT_LT(err, 5e-3) << "w = " << w;
    EXPECT_EQ(s.stuck_mask, 0u);
    EXPECT_FALSE(s.slack);
    EXPECT_FALSE(s.fk_failed);
    EXPECT_EQ(s.pose[2] < 0.85, w > 0.0);
    // Consistency of the published state with the kinematics: beta_dot = -S_J X_dot / r.
    Eigen::VectorXd bd(6);
    plant.robot().drum_rates(s.pose, s.pose_rate, bd);
    EXPECT_LT((bd - s.drum_speed).cwiseAbs().maxCoeff(), 1e-9);
    std::printf("constant drum speed %+.1f rad/s: max speed error %.3g rad/s after 1.5 s, z = %.4f m, T1 = %.4f N, "
                "tilt %.2g rad (motors differ during start-up)\n",
                w, err, s.pose[2], s.tension[0], s.pose.tail<3>().cwiseAbs().maxCoeff());
  }
}

TEST(CableRobotPlant, IdenticalMotorsMoveThePlatformStraightUp) {
  plants::CableRobotPlantParams p;
  for (auto& m : p.motors) m = motor::icasbot_drum_motor_params(0);
  plants::CableRobotPlant plant(p);
  for (int k = 0; k < 50; ++k) plant.step(Vector6d::Constant(0.2), 0.01);
  const auto& s = plant.state();
  EXPECT_LT(s.pose[2], 0.85 - 0.01);
  EXPECT_LT(s.pose.head<2>().cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(s.pose.tail<3>().cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((s.tension.array() - s.tension[0]).abs().maxCoeff(), 1e-9);
}

TEST(CableRobotPlant, TensionsAreTheInverseDynamicsOfTheActualMotion) {
  // While accelerating, the plant's tensions must satisfy Eq. (1) with its own X_ddot.
  plants::CableRobotPlant plant;
  Vector6d u;
  u << 0.30, 0.25, 0.35, 0.28, 0.32, 0.27;  // unequal duties: the platform also tilts and slides
  plant.step(u, 0.05);
  const auto& s = plant.state();
  EXPECT_EQ(s.stuck_mask, 0u);
  EXPECT_GT(s.drum_accel.cwiseAbs().minCoeff(), 0.1);
  kinematics::Matrix6d sj;
  plant.robot().jacobian(s.pose, sj);
  const dynamics::CablePlatform platform;
  const auto inv = platform.solve_tension(s.pose, s.pose_rate, s.pose_accel, sj);
  EXPECT_LT((inv.tension - s.tension).cwiseAbs().maxCoeff(), 1e-9);
  // And the drums carry r T: J beta_ddot = tau_m - r T.
  for (int i = 0; i < 6; ++i) {
    const auto& m = plant.drum_motor(i);
    const double tau_m = m.drive_torque(u[i], s.drum_speed[i], m.state().direction);
    EXPECT_NEAR(m.params().inertia * s.drum_accel[i], tau_m - s.load_torque[i], 1e-12);
  }
}

TEST(CableRobotPlant, SensorsAreQuantisedAndDeterministicWithASeed) {
  plants::CableRobotPlantParams p;
  p.load_cell_noise_std = 0.05;
  p.seed = 1234;
  plants::CableRobotPlant a(p), b(p);
  p.seed = 4321;
  plants::CableRobotPlant c(p);
  const Vector6d u = Vector6d::Constant(0.2);
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  bool c_differs = false;
  for (int k = 0; k < 200; ++k) {
    a.step(u, 0.01);
    b.step(u, 0.01);
    c.step(u, 0.01);
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(a.sensors().load_cell_tension[i], b.sensors().load_cell_tension[i]);
      ASSERT_EQ(a.sensors().encoder_counts[i], b.sensors().encoder_counts[i]);
      c_differs |= a.sensors().load_cell_tension[i] != c.sensors().load_cell_tension[i];
      const double e = a.sensors().load_cell_tension[i] - a.state().tension[i];
      sum += e;
      sum2 += e * e;
      ++n;
      EXPECT_EQ(a.sensors().encoder_counts[i],
                static_cast<std::int64_t>(std::floor(a.state().drum_angle[i] * 2400.0 / (2.0 * M_PI))));
    }
  }
  EXPECT_TRUE(c_differs);
  const double mean = sum / n, std = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(std, 0.05, 0.005);
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_GT(a.sensors().encoder_counts[0], 0);
  // reset() re-seeds: the same run again gives the same first reading.
  plants::CableRobotPlant d(a.params());
  d.step(u, 0.01);
  a.reset(kinematics::icasbot_home_pose());
  a.step(u, 0.01);
  EXPECT_EQ(a.sensors().load_cell_tension[0], d.sensors().load_cell_tension[0]);
  std::printf("load-cell noise: measured std %.4f N (set 0.05), mean %.4f N\n", std, mean);
}

TEST(CableRobotPlant, StepDoesNotAllocate) {
  plants::CableRobotPlant plant;
  const Vector6d u = Vector6d::Constant(0.2);
  plant.step(u, 0.01);
  long count = 0;
  {
    servoflow_test::AllocationCounter counter;
    for (int k = 0; k < 10; ++k) plant.step(u, 0.01);
    count = counter.count();
  }
  EXPECT_EQ(count, 0);
  {
    servoflow_test::AllocationCounter counter;
    Eigen::VectorXd heap(64);
    heap.setConstant(2.0);
    volatile double sink = heap.sum();
    (void)sink;
    EXPECT_GT(counter.count(), 0);
  }
}

TEST(CableRobotPlant, RejectsBadParameters) {
  plants::CableRobotPlantParams p;
  p.substep = 0.0;
  EXPECT_THROW(plants::CableRobotPlant{p}, std::invalid_argument);
  p = {};
  p.platform.z_axis = kinematics::ZAxis::kUp;
  EXPECT_THROW(plants::CableRobotPlant{p}, std::invalid_argument);
}
