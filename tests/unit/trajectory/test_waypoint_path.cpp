// WaypointPath: passes through its waypoints, continuous to the acceleration, derivatives agree
// with central differences, a two-point stop path is the 10-15-6 quintic (second method:
// QuinticProfile), and kSmooth does not stop at a monotone interior waypoint.
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include <trajectory/quintic_profile.hpp>
#include <trajectory/waypoint_path.hpp>

namespace {

using namespace servoflow::trajectory;

TaskVector6 pose(double x, double y, double z, double psi = 0, double theta = 0, double phi = 0) {
  TaskVector6 p;
  p << x, y, z, psi, theta, phi;
  return p;
}

WaypointPathConfig three_points(WaypointBlend blend) {
  WaypointPathConfig c;
  c.times = {0.5, 2.0, 4.0};
  c.points = {pose(0, 0, 0.85), pose(0.03, -0.02, 0.95, 0.01), pose(0.05, 0.01, 1.05, -0.02, 0.0, 0.03)};
  c.blend = blend;
  return c;
}

TEST(WaypointPath, TwoPointsAreTheQuinticProfile) {
  WaypointPathConfig c;
  c.times = {0.2, 1.7};
  c.points = {pose(0.1, -0.2, 0.85, 0.0, 0.02, 0.0), pose(-0.05, 0.1, 1.0, 0.01, 0.0, -0.03)};
  const WaypointPath path(c);
  for (int k = 0; k < 6; ++k) {
    const QuinticProfile q(QuinticProfileConfig{c.points[0][k], c.points[1][k], 1.5, 0.2});
    for (double t = 0.0; t < 2.0; t += 0.0731) {
      const auto s = path.sample(t);
      const auto r = q.sample(t);
      EXPECT_NEAR(s.pose[k], r.position, 1e-14);
      EXPECT_NEAR(s.twist[k], r.velocity, 1e-13);
      EXPECT_NEAR(s.acceleration[k], r.acceleration, 1e-12);
    }
  }
}

TEST(WaypointPath, PassesThroughWaypointsContinuously) {
  for (auto blend : {WaypointBlend::kStop, WaypointBlend::kSmooth}) {
    const auto c = three_points(blend);
    const WaypointPath path(c);
    for (std::size_t i = 0; i < c.times.size(); ++i) {
      const double t = c.times[i], e = 1e-9;
      const auto l = path.sample(t - e), m = path.sample(t), r = path.sample(t + e);
      EXPECT_LT((m.pose - c.points[i]).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_LT((l.pose - r.pose).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((l.twist - r.twist).cwiseAbs().maxCoeff(), 1e-7);
      EXPECT_LT((l.acceleration - r.acceleration).cwiseAbs().maxCoeff(), 1e-6);
      if (blend == WaypointBlend::kStop) {
        EXPECT_LT(m.twist.norm(), 1e-12);
      }
    }
    EXPECT_EQ(path.sample(0.0).pose, c.points.front());
    EXPECT_EQ(path.sample(9.0).pose, c.points.back());
    EXPECT_EQ(path.sample(9.0).twist.norm(), 0.0);
    EXPECT_EQ(path.sample(std::nan("")).pose, c.points.front());
  }
}

TEST(WaypointPath, DerivativesAgreeWithCentralDifferences) {
  const WaypointPath path(three_points(WaypointBlend::kSmooth));
  const double h = 1e-6;
  for (double t = 0.55; t < 3.95; t += 0.173) {
    const auto s = path.sample(t), a = path.sample(t + h), b = path.sample(t - h);
    EXPECT_LT((s.twist - (a.pose - b.pose) / (2 * h)).cwiseAbs().maxCoeff(), 1e-8) << t;
    EXPECT_LT((s.acceleration - (a.twist - b.twist) / (2 * h)).cwiseAbs().maxCoeff(), 1e-6) << t;
  }
}

TEST(WaypointPath, SmoothBlendKeepsMovingThroughAMonotoneWaypoint) {
  const auto c = three_points(WaypointBlend::kSmooth);
  const WaypointPath path(c);
  const auto m = path.sample(2.0);
  // x and z rise through the middle waypoint: velocity = mean of the chords.
  EXPECT_NEAR(m.twist[0], 0.5 * (0.03 / 1.5 + 0.02 / 2.0), 1e-12);
  EXPECT_NEAR(m.twist[2], 0.5 * (0.10 / 1.5 + 0.10 / 2.0), 1e-12);
  // y turns there (down then up): it stops, so it does not overshoot -0.02.
  EXPECT_NEAR(m.twist[1], 0.0, 1e-15);
  for (double t = 0.5; t <= 4.0; t += 0.01) EXPECT_GE(path.sample(t).pose[1], -0.02 - 1e-12);
}

TEST(WaypointPath, RejectsBadConfig) {
  WaypointPathConfig c;
  c.times = {0.0};
  c.points = {pose(0, 0, 0)};
  EXPECT_THROW(WaypointPath{c}, std::invalid_argument);
  c.times = {0.0, 1.0};
  EXPECT_THROW(WaypointPath{c}, std::invalid_argument);
  c.points = {pose(0, 0, 0), pose(0, 0, 1)};
  c.times = {1.0, 1.0};
  EXPECT_THROW(WaypointPath{c}, std::invalid_argument);
  c.times = {0.0, 1.0};
  c.points[1][3] = std::nan("");
  EXPECT_THROW(WaypointPath{c}, std::invalid_argument);
}

}  // namespace
