// control/pwm_sweep.hpp: the calibration schedule (levels, order, step timing at tick times).
#include <control/pwm_sweep.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using servoflow::control::PwmSweep;
using servoflow::control::PwmSweepConfig;
using servoflow::control::pwm_levels;
using servoflow::control::SweepOrder;

TEST(PwmSweep, LevelsIncludeBothEnds) {
  const auto l = pwm_levels(0.08, 0.42, 0.01, "up");
  ASSERT_EQ(l.size(), 35u);
  EXPECT_DOUBLE_EQ(l.front(), 0.08);
  EXPECT_NEAR(l.back(), 0.42, 1e-15);
  EXPECT_EQ(pwm_levels(0.04, 0.32, 0.005, "down").size(), 57u);
  EXPECT_EQ(pwm_levels(0.2, 0.2, 0.1, "x").size(), 1u);
  EXPECT_THROW(pwm_levels(0.0, 0.3, 0.01, "up"), std::invalid_argument);
  EXPECT_THROW(pwm_levels(0.3, 0.2, 0.01, "up"), std::invalid_argument);
  EXPECT_THROW(pwm_levels(0.1, 1.2, 0.01, "up"), std::invalid_argument);
  EXPECT_THROW(pwm_levels(0.1, 0.2, 0.0, "up"), std::invalid_argument);
  try {
    pwm_levels(0.1, 0.2, -1.0, "down");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("down.increment"), std::string::npos) << e.what();
  }
}

TEST(PwmSweep, InterleavedAndGroupedOrders) {
  PwmSweepConfig c;
  c.up_levels = {0.1, 0.2, 0.3};
  c.down_levels = {0.05};
  c.step_duration = 1.0;
  c.rest_duration = 0.5;
  c.start_delay = 0.25;
  const PwmSweep inter(c);
  ASSERT_EQ(inter.step_count(), 4u);
  const double want_inter[] = {0.1, -0.05, 0.2, 0.3};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(inter.step(k).duty, want_inter[k]);
  EXPECT_EQ(inter.step(1).direction, -1);
  EXPECT_DOUBLE_EQ(inter.duration(), 0.25 + 4 * 1.5);
  c.order = SweepOrder::kUpThenDown;
  const PwmSweep grouped(c);
  const double want_grouped[] = {0.1, 0.2, 0.3, -0.05};
  for (std::size_t k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(grouped.step(k).duty, want_grouped[k]);
}

TEST(PwmSweep, EveryStepHoldsExactlyItsTicksAndRestsBetween) {
  // At a 10 ms tick (times k * 0.01 with rounding), each 1.5 s step holds 150 ticks, each rest 50,
  // and the duty is zero before the first step and after the last.
  PwmSweepConfig c;
  c.up_levels = pwm_levels(0.1, 0.3, 0.1, "up");
  c.down_levels = pwm_levels(0.1, 0.2, 0.05, "down");
  c.step_duration = 1.5;
  const PwmSweep s(c);
  const double dt = 0.01;
  std::vector<int> ticks(s.step_count(), 0);
  int rest_ticks = 0;
  double last = 0.0;
  int changes = 0;
  const long n = std::lround((s.duration() + 1.0) / dt);
  for (long k = 0; k < n; ++k) {
    const double t = k * dt;
    const double u = s.duty_at(t, 0.5 * dt);
    const long i = s.step_index_at(t, 0.5 * dt);
    if (i >= 0) {
      ++ticks[static_cast<std::size_t>(i)];
      EXPECT_EQ(u, s.step(static_cast<std::size_t>(i)).duty);
    } else {
      EXPECT_EQ(u, 0.0);
      ++rest_ticks;
    }
    if (u != last && last != 0.0) {
      EXPECT_EQ(u, 0.0) << "a step must be followed by a rest, t = " << t;
    }
    changes += u != last;
    last = u;
  }
  for (int t : ticks) EXPECT_EQ(t, 150);
  EXPECT_EQ(changes, 2 * static_cast<int>(s.step_count()));
  EXPECT_EQ(rest_ticks, static_cast<int>(n) - 150 * static_cast<int>(s.step_count()));
  EXPECT_EQ(s.duty_at(0.49, 0.005), 0.0);
  EXPECT_EQ(s.duty_at(0.5, 0.005), 0.1);
  EXPECT_EQ(s.duty_at(1.99, 0.005), 0.1);
  EXPECT_EQ(s.duty_at(2.0, 0.005), 0.0);
  EXPECT_EQ(s.duty_at(2.5, 0.005), -0.1);
  EXPECT_EQ(s.duty_at(std::nan(""), 0.0), 0.0);
}

TEST(PwmSweep, RejectsBadSchedules) {
  PwmSweepConfig c;
  EXPECT_THROW(PwmSweep{c}, std::invalid_argument);  // no levels
  c.up_levels = {0.1, 1.5};
  EXPECT_THROW(PwmSweep{c}, std::invalid_argument);
  c.up_levels = {0.1};
  c.step_duration = 0.0;
  EXPECT_THROW(PwmSweep{c}, std::invalid_argument);
  c.step_duration = 1.0;
  c.rest_duration = -0.1;
  EXPECT_THROW(PwmSweep{c}, std::invalid_argument);
}
