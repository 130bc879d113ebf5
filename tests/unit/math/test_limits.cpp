#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <math/dead_zone.hpp>
#include <math/gain.hpp>
#include <math/rate_limiter.hpp>
#include <math/saturation.hpp>

#include "../kinematics/alloc_counter.hpp"

namespace {

using namespace servoflow::math;

const double kInf = std::numeric_limits<double>::infinity();
const double kNan = std::numeric_limits<double>::quiet_NaN();

TEST(Saturation, ClampsPerChannelAndKeepsNan) {
  const Saturation sat(Eigen::Vector3d(-1.0, 0.0, -kInf), Eigen::Vector3d(1.0, 2.0, 5.0));
  ChannelVector in(3), out(3);
  in << -3.0, 1.5, -1e300;
  EXPECT_TRUE(sat.apply(in, out));
  EXPECT_EQ(out, Eigen::Vector3d(-1.0, 1.5, -1e300));
  in << 0.5, 1.0, 7.0;
  EXPECT_TRUE(sat.apply(in, in));  // in place
  EXPECT_EQ(in, Eigen::Vector3d(0.5, 1.0, 5.0));
  in << kNan, 2.0, 0.0;
  EXPECT_FALSE(sat.apply(in, out));  // the edge itself is not "limited"
  EXPECT_TRUE(std::isnan(out(0)));
  EXPECT_THROW(Saturation(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 1.0)),
               std::invalid_argument);
  EXPECT_THROW(Saturation(Eigen::Vector2d(0.0, 0.0), Eigen::Vector3d(1, 1, 1)),
               std::invalid_argument);
  EXPECT_THROW(Saturation(Eigen::VectorXd::Zero(17), Eigen::VectorXd::Ones(17)),
               std::invalid_argument);
}

TEST(DeadZone, ContinuousBandFunction) {
  EXPECT_EQ(dead_zone(0.3, -0.5, 0.5), 0.0);
  EXPECT_EQ(dead_zone(0.5, -0.5, 0.5), 0.0);
  EXPECT_DOUBLE_EQ(dead_zone(2.0, -0.5, 0.5), 1.5);
  EXPECT_DOUBLE_EQ(dead_zone(-2.0, -0.5, 0.25), -1.5);
  EXPECT_TRUE(std::isnan(dead_zone(kNan, -1.0, 1.0)));
  const DeadZone dz(Eigen::Vector2d(-1.0, 0.0), Eigen::Vector2d(1.0, 0.0));
  Eigen::Vector2d out;
  dz.apply(Eigen::Vector2d(0.9, -0.25), out);
  EXPECT_EQ(out, Eigen::Vector2d(0.0, -0.25));
  EXPECT_THROW(DeadZone(Eigen::Vector2d(0.0, kInf), Eigen::Vector2d(1.0, kInf)),
               std::invalid_argument);
}

TEST(RateLimiter, LimitsTheSlopeOfAStep) {
  // Rising 2 unit/s, falling 4 unit/s, dt 0.1: a step 0 → 1 takes 5 steps of 0.2; back to 0
  // takes 3 steps (0.4, 0.4, 0.2).
  RateLimiter rl(Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Constant(1, 4.0));
  Eigen::VectorXd y(1);
  rl.step(Eigen::VectorXd::Zero(1), 0.1, y);
  EXPECT_EQ(y(0), 0.0);
  const double up[] = {0.2, 0.4, 0.6, 0.8, 1.0, 1.0};
  for (double expected : up) {
    rl.step(Eigen::VectorXd::Ones(1), 0.1, y);
    EXPECT_NEAR(y(0), expected, 1e-15);
  }
  const double down[] = {0.6, 0.2, 0.0, 0.0};
  for (double expected : down) {
    rl.step(Eigen::VectorXd::Zero(1), 0.1, y);
    EXPECT_NEAR(y(0), expected, 1e-15);
  }
}

TEST(RateLimiter, FirstSampleNanAndBadDt) {
  RateLimiter rl(Eigen::Vector2d(1.0, kInf), Eigen::Vector2d(1.0, kInf));
  Eigen::Vector2d y;
  rl.step(Eigen::Vector2d(kNan, 0.1), 0.01, y);  // channel 0 not started by a NaN
  EXPECT_TRUE(std::isnan(y(0)));
  rl.step(Eigen::Vector2d(5.0, 0.3), 0.01, y);  // channel 0 starts at 5; channel 1 unlimited
  EXPECT_EQ(y, Eigen::Vector2d(5.0, 0.3));
  EXPECT_FALSE(rl.step(Eigen::Vector2d(6.0, 0.7), 0.0, y));
  EXPECT_EQ(y, Eigen::Vector2d(5.0, 0.3));  // held
  rl.step(Eigen::Vector2d(kNan, 0.7), 0.01, y);
  EXPECT_TRUE(std::isnan(y(0)));
  rl.step(Eigen::Vector2d(6.0, 0.7), 0.01, y);
  EXPECT_NEAR(y(0), 5.01, 1e-15);  // continued from 5, the NaN left no trace
  rl.reset(Eigen::Vector2d(0.0, 0.0));
  rl.step(Eigen::Vector2d(1.0, 1.0), 0.5, y);
  EXPECT_EQ(y, Eigen::Vector2d(0.5, 1.0));
  EXPECT_THROW(RateLimiter(Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 1.0)),
               std::invalid_argument);
}

TEST(MathBlocks, StepsDoNotAllocate) {
  const Saturation sat(ChannelVector::Constant(16, -1.0), ChannelVector::Constant(16, 1.0));
  const DeadZone dz(ChannelVector::Constant(16, -1.0), ChannelVector::Constant(16, 1.0));
  RateLimiter rl(ChannelVector::Constant(16, 1.0), ChannelVector::Constant(16, 1.0));
  const Gain diag = Gain::per_channel(ChannelVector::Constant(16, 2.0));
  const Gain full = Gain::matrix(Eigen::MatrixXd::Random(16, 16));
  ChannelVector in = ChannelVector::LinSpaced(16, -2.0, 2.0);
  ChannelVector out(16);
  Eigen::VectorXd dynamic_out(16);  // a heap vector sized beforehand: writing it must not allocate
  servoflow_test::AllocationCounter counter;
  for (int k = 0; k < 10; ++k) {
    sat.apply(in, out);
    dz.apply(in, out);
    rl.step(in, 1e-3, out);
    diag.apply(in, out);
    full.apply(in, out);
    full.apply(in, dynamic_out);
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
