// ParabolaPath against Eq. (20) as printed, and its derivatives against central differences.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <trajectory/parabola_path.hpp>

namespace {

using servoflow::trajectory::ParabolaPath;
using servoflow::trajectory::ParabolaPathConfig;

// Eq. (20) typed in as printed.
double eq20_x(double t) { return (5.0 / 5.69 * t) * 0.01; }
double eq20_z(double t) { return (std::pow(5.0 / 5.69 * t, 2) + 85.0) * 0.01; }

TEST(ParabolaPath, MatchesEquation20AsPrinted) {
  const ParabolaPath p;
  for (double t = 0.0; t <= 5.69; t += 0.1) {
    const auto s = p.sample(t);
    EXPECT_NEAR(s.pose[0], eq20_x(t), 1e-15) << t;
    EXPECT_EQ(s.pose[1], 0.0);
    EXPECT_NEAR(s.pose[2], eq20_z(t), 1e-15) << t;
    EXPECT_EQ(s.pose.tail<3>().norm(), 0.0);
  }
  // The ends the paper's Fig. 14 shows: from (0, 0.85) to (0.05, 1.10) m.
  EXPECT_NEAR(p.sample(0.0).pose[2], 0.85, 1e-15);
  EXPECT_NEAR(p.sample(5.69).pose[0], 0.05, 1e-15);
  EXPECT_NEAR(p.sample(5.69).pose[2], 1.10, 1e-14);
}

TEST(ParabolaPath, DerivativesAgreeWithCentralDifferences) {
  const ParabolaPath p;
  const double h = 1e-6;
  for (double t = 0.05; t < 5.65; t += 0.37) {
    const auto s = p.sample(t), a = p.sample(t + h), b = p.sample(t - h);
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(s.twist[k], (a.pose[k] - b.pose[k]) / (2 * h), 1e-9) << t << " " << k;
      EXPECT_NEAR(s.acceleration[k], (a.twist[k] - b.twist[k]) / (2 * h), 1e-7) << t << " " << k;
    }
  }
  // Closed forms: x' = 0.05/5.69 m/s, z'' = 2 (5/5.69)^2 0.01 m/s^2, z'(T) = 0.5/5.69 m/s.
  EXPECT_NEAR(p.sample(1.0).twist[0], 0.05 / 5.69, 1e-16);
  EXPECT_NEAR(p.sample(1.0).acceleration[2], 2.0 * std::pow(5.0 / 5.69, 2) * 0.01, 1e-16);
  EXPECT_NEAR(p.sample(5.69 - 1e-12).twist[2], 0.5 / 5.69, 1e-12);
}

TEST(ParabolaPath, HeldOutsideTheMoveAndZUpMirrors) {
  const ParabolaPath p;
  const auto before = p.sample(-1.0), after = p.sample(7.0), nan = p.sample(std::nan(""));
  EXPECT_NEAR(before.pose[2], 0.85, 1e-15);
  EXPECT_EQ(before.twist.norm() + before.acceleration.norm(), 0.0);
  EXPECT_NEAR(after.pose[0], 0.05, 1e-15);
  EXPECT_NEAR(after.pose[2], 1.10, 1e-14);
  EXPECT_EQ(after.twist.norm() + after.acceleration.norm(), 0.0);
  EXPECT_EQ(nan.pose, before.pose);
  EXPECT_DOUBLE_EQ(p.end_time(), 5.69);

  ParabolaPathConfig c;
  c.z_up = true;
  c.start_time = 0.5;
  const ParabolaPath up(c);
  const auto s = up.sample(2.5), d = p.sample(2.0);
  EXPECT_DOUBLE_EQ(s.pose[0], d.pose[0]);
  EXPECT_DOUBLE_EQ(s.pose[2], -d.pose[2]);
  EXPECT_DOUBLE_EQ(s.twist[2], -d.twist[2]);
  EXPECT_DOUBLE_EQ(s.acceleration[2], -d.acceleration[2]);
}

TEST(ParabolaPath, RejectsBadConfig) {
  ParabolaPathConfig c;
  c.duration = 0.0;
  EXPECT_THROW(ParabolaPath{c}, std::invalid_argument);
  c = {};
  c.scale = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ParabolaPath{c}, std::invalid_argument);
  c = {};
  c.scale = -0.01;
  EXPECT_THROW(ParabolaPath{c}, std::invalid_argument);
}

}  // namespace
