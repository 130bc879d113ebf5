#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <motor/drive_limits.hpp>

namespace {

using servoflow::motor::DriveLimits;
using servoflow::motor::DriveLimitsConfig;

DriveLimitsConfig range(double lo, double hi) {
  DriveLimitsConfig c;
  c.min = lo;
  c.max = hi;
  return c;
}

TEST(DriveLimits, ClampsToTheRange) {
  DriveLimits d(range(-24.0, 24.0));  // the two-link paper's voltage limit
  auto out = d.apply(30.0, 1e-3);
  EXPECT_EQ(out.applied, 24.0);
  EXPECT_TRUE(out.clamped);
  out = d.apply(-100.0, 1e-3);
  EXPECT_EQ(out.applied, -24.0);
  EXPECT_TRUE(out.clamped);
  out = d.apply(12.5, 1e-3);
  EXPECT_EQ(out.applied, 12.5);
  EXPECT_FALSE(out.clamped);
  EXPECT_FALSE(out.fault);
  // A unipolar PWM duty range.
  DriveLimits pwm(range(0.0, 1.0));
  EXPECT_EQ(pwm.apply(-0.2, 0.0).applied, 0.0);
  EXPECT_EQ(pwm.apply(1.7, 0.0).applied, 1.0);
}

TEST(DriveLimits, DeadBandZeroesSmallCommands) {
  auto c = range(-1.0, 1.0);
  c.dead_band = 0.05;
  DriveLimits d(c);
  EXPECT_EQ(d.apply(0.049, 0.0).applied, 0.0);
  EXPECT_TRUE(d.apply(-0.049, 0.0).dead_band);
  EXPECT_EQ(d.apply(0.05, 0.0).applied, 0.05);  // the band edge passes
  EXPECT_EQ(d.apply(-0.3, 0.0).applied, -0.3);
  EXPECT_FALSE(d.apply(-0.3, 0.0).dead_band);
}

TEST(DriveLimits, SlewLimitRampsAtTheGivenRate) {
  auto c = range(-24.0, 24.0);
  c.slew_rate = 1000.0;  // V/s
  DriveLimits d(c);
  const double dt = 1e-3;
  for (int k = 1; k <= 24; ++k) {
    const auto out = d.apply(24.0, dt);
    ASSERT_NEAR(out.applied, 1.0 * k, 1e-12) << k;
    ASSERT_EQ(out.slew_limited, k < 24);
  }
  EXPECT_FALSE(d.apply(24.0, dt).slew_limited);
  // A longer dt allows a proportionally larger step.
  EXPECT_NEAR(d.apply(0.0, 5e-3).applied, 19.0, 1e-12);
  d.reset();
  EXPECT_EQ(d.last_applied(), 0.0);
  EXPECT_NEAR(d.apply(-24.0, dt).applied, -1.0, 1e-12);
}

TEST(DriveLimits, NonFiniteCommandFaultsToSafeZeroImmediately) {
  auto c = range(-24.0, 24.0);
  c.slew_rate = 100.0;
  DriveLimits d(c);
  for (int k = 0; k < 300; ++k) d.apply(20.0, 1e-3);
  ASSERT_NEAR(d.last_applied(), 20.0, 1e-9);
  for (double bad : {std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const auto out = d.apply(bad, 1e-3);
    EXPECT_TRUE(out.fault);
    EXPECT_EQ(out.applied, 0.0);  // not slewed down: stopping is immediate
    EXPECT_EQ(d.last_applied(), 0.0);
  }
  // A bad dt only matters when the slew limit needs it.
  EXPECT_TRUE(d.apply(1.0, 0.0).fault);
  EXPECT_TRUE(d.apply(1.0, std::nan("")).fault);
  DriveLimits no_slew(range(-1.0, 1.0));
  EXPECT_FALSE(no_slew.apply(0.5, std::nan("")).fault);
}

TEST(DriveLimits, RejectsBadConfig) {
  EXPECT_THROW(DriveLimits(DriveLimitsConfig{}), std::invalid_argument);  // range not set
  EXPECT_THROW(DriveLimits(range(1.0, -1.0)), std::invalid_argument);
  EXPECT_THROW(DriveLimits(range(0.1, 1.0)), std::invalid_argument);     // 0 unreachable
  EXPECT_THROW(DriveLimits(range(-std::numeric_limits<double>::infinity(), 1.0)),
               std::invalid_argument);
  auto c = range(-1.0, 1.0);
  c.dead_band = -0.1;
  EXPECT_THROW(DriveLimits{c}, std::invalid_argument);
  c = range(-1.0, 1.0);
  c.slew_rate = -5.0;
  EXPECT_THROW(DriveLimits{c}, std::invalid_argument);
}

}  // namespace
