#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <trajectory/quintic_profile.hpp>

namespace {

using servoflow::trajectory::QuinticProfile;
using servoflow::trajectory::QuinticProfileConfig;

TEST(QuinticProfile, BoundaryConditionsHold) {
  const QuinticProfile p(QuinticProfileConfig{0.2, 1.4, 0.8, 0.5});
  const auto a = p.sample(0.5);
  const auto b = p.sample(1.3);
  EXPECT_DOUBLE_EQ(a.position, 0.2);
  EXPECT_EQ(a.velocity, 0.0);
  EXPECT_EQ(a.acceleration, 0.0);
  EXPECT_DOUBLE_EQ(b.position, 1.4);
  EXPECT_EQ(b.velocity, 0.0);
  EXPECT_EQ(b.acceleration, 0.0);
  // Just inside the ends the motion is continuous (no jump in position, velocity, acceleration).
  const auto a1 = p.sample(0.5 + 1e-6);
  const auto b1 = p.sample(1.3 - 1e-6);
  EXPECT_NEAR(a1.position, 0.2, 1e-12);
  EXPECT_NEAR(a1.velocity, 0.0, 1e-9);
  EXPECT_NEAR(a1.acceleration, 0.0, 1e-3);
  EXPECT_NEAR(b1.position, 1.4, 1e-12);
  EXPECT_NEAR(b1.velocity, 0.0, 1e-9);
  EXPECT_NEAR(b1.acceleration, 0.0, 1e-3);
}

TEST(QuinticProfile, MidpointAndPeaksMatchClosedForm) {
  const double q0 = -0.3, q1 = 0.9, T = 2.0;
  const QuinticProfile p(QuinticProfileConfig{q0, q1, T, 0.0});
  const double d = q1 - q0;
  EXPECT_NEAR(p.sample(T / 2).position, 0.5 * (q0 + q1), 1e-15);
  // Peak velocity 15/8·Δ/T at the midpoint.
  EXPECT_NEAR(p.sample(T / 2).velocity, 15.0 / 8.0 * d / T, 1e-14);
  // Peak acceleration 10/√3·Δ/T² at s = 1/2 − √3/6.
  const double s_peak = 0.5 - std::sqrt(3.0) / 6.0;
  EXPECT_NEAR(p.sample(s_peak * T).acceleration, 10.0 / std::sqrt(3.0) * d / (T * T), 1e-13);
  EXPECT_NEAR(p.sample((1 - s_peak) * T).acceleration, -10.0 / std::sqrt(3.0) * d / (T * T),
              1e-13);
}

TEST(QuinticProfile, DerivativesAgreeWithCentralDifferences) {
  const QuinticProfile p(QuinticProfileConfig{1.0, -0.5, 0.6, 0.1});
  const double h = 1e-5;
  for (double t = 0.11; t < 0.69; t += 0.031) {
    const auto s = p.sample(t);
    EXPECT_NEAR(s.velocity, (p.sample(t + h).position - p.sample(t - h).position) / (2 * h), 1e-8);
    EXPECT_NEAR(s.acceleration, (p.sample(t + h).velocity - p.sample(t - h).velocity) / (2 * h),
                1e-6);
  }
}

// Jerk: central difference of the acceleration, and the closed-form end values 60 Δ/T³
// (start and end) and −30 Δ/T³ (midpoint) of d³/ds³ (10 s³ − 15 s⁴ + 6 s⁵) = 60 − 360 s + 360 s².
TEST(QuinticProfile, JerkAgreesWithCentralDifferenceAndClosedForm) {
  const QuinticProfile p(QuinticProfileConfig{1.0, -0.5, 0.6, 0.1});
  const double h = 1e-5;
  for (double t = 0.11; t < 0.69; t += 0.031) {
    const double j_fd = (p.sample(t + h).acceleration - p.sample(t - h).acceleration) / (2 * h);
    EXPECT_NEAR(p.sample(t).jerk, j_fd, 1e-5 * (1.0 + std::abs(j_fd))) << "t=" << t;
  }
  const double d = -1.5, T = 0.6;
  EXPECT_NEAR(p.sample(0.1 + 1e-12).jerk, 60.0 * d / (T * T * T), 1e-6);
  EXPECT_NEAR(p.sample(0.1 + T / 2).jerk, -30.0 * d / (T * T * T), 1e-9);
  EXPECT_EQ(p.sample(0.0).jerk, 0.0);
  EXPECT_EQ(p.sample(1.0).jerk, 0.0);
}

TEST(QuinticProfile, HeldOutsideTheMoveAndSafeOnNan) {
  const QuinticProfile p(QuinticProfileConfig{0.0, 1.0, 1.0, 1.0});
  EXPECT_EQ(p.sample(0.0).position, 0.0);
  EXPECT_EQ(p.sample(5.0).position, 1.0);
  EXPECT_EQ(p.sample(5.0).velocity, 0.0);
  EXPECT_EQ(p.sample(std::numeric_limits<double>::quiet_NaN()).position, 0.0);
  EXPECT_DOUBLE_EQ(p.end_time(), 2.0);
}

TEST(QuinticProfile, RejectsBadConfig) {
  EXPECT_THROW(QuinticProfile(QuinticProfileConfig{0.0, 1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(QuinticProfile(QuinticProfileConfig{0.0, std::nan(""), 1.0, 0.0}),
               std::invalid_argument);
}

}  // namespace
