// CableEstimator against the six-cable plant's truth: drum angles are the floored encoder angles,
// the pose is the forward kinematics of those (so within the pose change one count per cable
// makes), the twist follows the drum speeds through the Jacobian (compared with the plant's own
// twist), tensions are the load cells through scale and offset.
#include <estimation/cable_estimator.hpp>
#include <plants/cable_robot_plant.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace servoflow;
using kinematics::Vector6d;

namespace {

estimation::CableEstimatorConfig config(double filter_hz = 0.0) {
  estimation::CableEstimatorConfig c;
  c.encoder.encoder.counts_per_rev = 2400;
  c.encoder.velocity_filter_hz = filter_hz;
  c.initial_pose = kinematics::icasbot_home_pose();
  return c;
}

kinematics::CableRobot robot() {
  return kinematics::CableRobot(kinematics::make_icasbot_geometry(), kinematics::icasbot_home_pose());
}

}  // namespace

TEST(CableEstimator, AtHomeTheEstimateIsHome) {
  estimation::CableEstimator est(robot(), config());
  std::array<std::int64_t, 6> counts{};
  const Vector6d cells = Vector6d::Constant(1.962);
  const auto& e = est.update(counts, cells, 0.01);
  EXPECT_TRUE(e.fk_converged);
  EXPECT_LT((e.pose - kinematics::icasbot_home_pose()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(e.drum_speed.norm(), 0.0);
  EXPECT_EQ(e.tension, cells);
}

TEST(CableEstimator, TracksThePlantWithinEncoderResolution) {
  plants::CableRobotPlant plant;
  estimation::CableEstimator est(robot(), config());
  Vector6d u;
  u << -0.16, -0.15, -0.17, -0.155, -0.165, -0.15;  // paying out: the platform descends and drifts
  const double dt = 0.01, count = 2.0 * M_PI / 2400.0;
  double worst_pose = 0.0, worst_twist = 0.0, peak_twist = 0.0;
  Vector6d sum_est = Vector6d::Zero(), sum_true = Vector6d::Zero();
  // One count in one interval is a drum-speed error of count / dt, a cable-speed error of
  // r count / dt, and at most |S_J^-1|_inf r count / dt in the twist.
  kinematics::Matrix6d sj;
  robot().jacobian(kinematics::icasbot_home_pose(), sj);
  const double quantum = sj.inverse().cwiseAbs().rowwise().sum().maxCoeff() * 0.015 * count / dt;
  for (int k = 0; k < 150; ++k) {
    if (k > 0) plant.step(u, dt);
    const auto& s = plant.state();
    const auto& e = est.update(plant.sensors().encoder_counts, plant.sensors().load_cell_tension, dt);
    ASSERT_TRUE(e.fk_converged) << k;
    for (int i = 0; i < 6; ++i) {
      const double d = s.drum_angle[i] - e.drum_angle[i];
      EXPECT_GE(d, -1e-12);
      EXPECT_LT(d, count + 1e-12);
    }
    // The pose from the floored angles: a cable is at most r * count = 39 um off, the pose a few
    // times that (cond(S_J) ~ 18 at home).
    worst_pose = std::max(worst_pose, (e.pose.head<3>() - s.pose.head<3>()).cwiseAbs().maxCoeff());
    // Twist, once the drums run at a steady speed (the difference is then the speed itself):
    // each sample within the quantisation bound, and the mean over many samples, where the count
    // flicker averages out, close to the truth's mean.
    if (k > 60) {
      peak_twist = std::max(peak_twist, s.pose_rate.head<3>().norm());
      worst_twist = std::max(worst_twist, (e.pose_rate.head<3>() - s.pose_rate.head<3>()).cwiseAbs().maxCoeff());
      sum_est += e.pose_rate;
      sum_true += s.pose_rate;
    }
  }
  EXPECT_LT(worst_pose, 5e-4);
  EXPECT_GT(peak_twist, 0.05);
  EXPECT_LT(worst_twist, quantum);
  EXPECT_LT(((sum_est - sum_true) / 89.0).head<3>().cwiseAbs().maxCoeff(), 0.01 * quantum);
  std::printf("cable estimator: worst pose error %.3g m, worst twist error %.3g m/s of %.3g m/s (one-count bound %.3g), "
              "mean twist error %.3g m/s\n", worst_pose, worst_twist, peak_twist, quantum,
              ((sum_est - sum_true) / 89.0).head<3>().cwiseAbs().maxCoeff());
  EXPECT_GT(plant.state().pose[2], 0.87);  // it did move
}

TEST(CableEstimator, LoadCellsAreScaledAndOffset) {
  auto c = config();
  c.load_cell_scale = 9.81e-3;  // readings in grams
  c.load_cell_offset = 0.1;
  estimation::CableEstimator est(robot(), c);
  std::array<std::int64_t, 6> counts{};
  Vector6d grams;
  grams << 200, 210, 190, 205, 195, 200;
  const auto& e = est.update(counts, grams, 0.01);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(e.tension[i], 9.81e-3 * grams[i] + 0.1, 1e-15);
}

TEST(CableEstimator, RejectsBadConfig) {
  auto c = config();
  c.encoder.encoder.counts_per_rev = 0;
  EXPECT_THROW(estimation::CableEstimator(robot(), c), std::invalid_argument);
  c = config();
  c.initial_pose[0] = std::nan("");
  EXPECT_THROW(estimation::CableEstimator(robot(), c), std::invalid_argument);
}
