// The guards against hand-computed cases: exact step counts for the saturation window, the stall
// clock restarted by motion and disarmed by a small command, the following error's duration.

#include <gtest/gtest.h>

#include <safety/following_error_guard.hpp>
#include <safety/saturation_guard.hpp>
#include <safety/stall_guard.hpp>

#include <cmath>
#include <limits>

namespace {

using namespace servoflow::safety;

TEST(SaturationGuard, TripsWhenTheWindowIsFullEnough) {
  // Window 10 steps, 90 %: 9 saturated steps out of the last 10 trip it, and not before 10 steps.
  SaturationGuard g(1, 0.98, 10, 0.9);
  const double sat = -1.0, free = 0.5;
  for (int k = 0; k < 9; ++k) EXPECT_EQ(g.update(&sat, 1), -1) << k;  // only 9 steps seen
  EXPECT_EQ(g.update(&free, 1), 0);  // the window is full: 9 of 10
  EXPECT_EQ(g.saturated_steps(0), 9);
  SaturationGuard h(1, 0.98, 10, 0.9);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(h.update(&sat, 1), -1) << k;
  EXPECT_EQ(h.update(&free, 1), -1);
  EXPECT_EQ(h.update(&free, 1), -1);  // 8 of 10
  EXPECT_EQ(h.update(&sat, 1), -1);   // the oldest (saturated) leaves: still 8
  EXPECT_EQ(h.saturated_steps(0), 8);
}

TEST(SaturationGuard, ALimitCycleAtFullScaleTripsAndAQuietOneDoesNot) {
  // +-1 for 9 steps, 1 step through zero: 90 % saturated, trips after one window.
  SaturationGuard cycle(1, 0.98, 100, 0.9);
  int tripped_at = -1;
  for (int k = 0; k < 300 && tripped_at < 0; ++k) {
    const double u = (k % 10 == 9) ? 0.0 : ((k / 10) % 2 ? -1.0 : 1.0);
    if (cycle.update(&u, 1) == 0) tripped_at = k;
  }
  EXPECT_EQ(tripped_at, 99);
  // Saturated 80 % of the time: never.
  SaturationGuard quiet(1, 0.98, 100, 0.9);
  for (int k = 0; k < 1000; ++k) {
    const double u = (k % 10 >= 8) ? 0.3 : -1.0;
    ASSERT_EQ(quiet.update(&u, 1), -1) << k;
  }
}

TEST(SaturationGuard, ChannelsAreIndependentAndNanIsNotSaturation) {
  SaturationGuard g(2, 0.9, 4, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double v[2] = {nan, -0.95};
  for (int k = 0; k < 3; ++k) EXPECT_EQ(g.update(v, 2), -1);
  EXPECT_EQ(g.update(v, 2), 1);
  EXPECT_EQ(g.saturated_steps(0), 0);
  EXPECT_DOUBLE_EQ(g.last(1), -0.95);
  EXPECT_THROW(SaturationGuard(1, 0.9, 0, 0.5), std::invalid_argument);
  EXPECT_THROW(SaturationGuard(1, 0.9, 5, 1.5), std::invalid_argument);
}

TEST(StallGuard, ACommandedShaftThatDoesNotMoveTripsAfterTheTime) {
  StallGuard g(1, 0.2, 0.01, 0.5);
  const double u = 0.6, q = 1.0;
  int tripped = -1;
  double t_trip = 0;
  for (int k = 0; k <= 1000 && tripped < 0; ++k) {
    const double t = k * 1e-3;
    tripped = g.update(t, &u, &q, 1);
    t_trip = t;
  }
  EXPECT_EQ(tripped, 0);
  EXPECT_NEAR(t_trip, 0.5, 1.5e-3);  // armed at t = 0, tripped at the first step >= 0.5 s later
  EXPECT_GE(g.commanded_for(0, t_trip), 0.5);
  EXPECT_EQ(g.moved(0), 0.0);
  EXPECT_DOUBLE_EQ(g.last_command(0), 0.6);
}

TEST(StallGuard, MotionRestartsTheClockAndASmallCommandDisarmsIt) {
  StallGuard g(1, 0.2, 0.01, 0.5);
  // Moving 0.011 per 0.4 s: every window sees enough motion, never trips.
  for (int k = 0; k <= 5000; ++k) {
    const double t = k * 1e-3, u = -0.5, q = 0.011 * std::floor(t / 0.4);
    ASSERT_EQ(g.update(t, &u, &q, 1), -1) << t;
  }
  // Commanded 0.4 s, below min_command for a step, commanded 0.4 s again: no trip.
  StallGuard h(1, 0.2, 0.01, 0.5);
  for (int k = 0; k <= 800; ++k) {
    const double t = k * 1e-3, u = k == 400 ? 0.1 : 0.5, q = 0.0;
    ASSERT_EQ(h.update(t, &u, &q, 1), -1) << t;
  }
}

TEST(FollowingErrorGuard, TripsOnlyAfterTheErrorLastedLongerThanFor) {
  FollowingErrorGuard g(2, 0.1, 0.0505);
  const double m[2] = {0.0, 0.0};
  int tripped = -1;
  int k = 0;
  for (; k < 200 && tripped < 0; ++k) {
    const double t = k * 1e-3;
    const double r[2] = {0.05, t >= 0.02 ? -0.3 : 0.0};  // channel 1 off by 0.3 from t = 0.02 s
    tripped = g.update(t, r, m, 2);
  }
  EXPECT_EQ(tripped, 1);
  EXPECT_EQ(k - 1, 71);  // over since 0.020 s; 0.071 - 0.020 > 0.0505 first at 71 ms
  EXPECT_NEAR(g.error(1), -0.3, 1e-15);
  EXPECT_NEAR(g.peak(1), -0.3, 1e-15);
  EXPECT_NEAR(g.over_for(1, 0.071), 0.051, 1e-12);
  // A break in the excess restarts it.
  FollowingErrorGuard h(1, 0.1, 0.05);
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 1e-3, r = (i % 40 == 0) ? 0.0 : 0.5, q = 0.0;
    ASSERT_EQ(h.update(t, &r, &q, 1), -1) << t;
  }
}

}  // namespace
