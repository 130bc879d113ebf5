// The trajectory family against the closed forms of each profile: the cosine rise, the quintic
// move, the ICaSbot parabola of Eq. (20), and waypoints passed through at their times.

#include <cmath>

#include "block_test.hpp"

namespace servoflow::test {
namespace {

TEST(Cosine, RiseAndItsDerivativesInBothOutputs) {
  const double a = 0.4, T = 2.0, t0 = 0.5, off = 0.1, w = M_PI / T;
  auto h = plugin_block("trajectory.cosine");
  h.configure("{channels: 2, amplitudes: [0.4, -0.2], duration: 2.0, start_time: 0.5, offset: 0.1}");
  for (double t : {0.0, 0.7, 1.5, 2.3, 3.0}) {
    ASSERT_TRUE(h.step(t, 1e-3).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    const JointState& r = h.output<JointState>("reference");
    const JointState& d = h.output<JointState>("reference_rate");
    const double s = std::clamp(t - t0, 0.0, T);
    const bool moving = t > t0 && t < t0 + T;
    EXPECT_NEAR(r.position[0], off + a - a * std::cos(w * s), 1e-12) << t;
    EXPECT_NEAR(r.position[1], off - 0.2 + 0.2 * std::cos(w * s), 1e-12) << t;
    EXPECT_NEAR(r.velocity[0], moving ? a * w * std::sin(w * s) : 0.0, 1e-12) << t;
    EXPECT_NEAR(r.acceleration[0], moving ? a * w * w * std::cos(w * s) : 0.0, 1e-12) << t;
    EXPECT_EQ(d.position[0], r.velocity[0]);
    EXPECT_EQ(d.velocity[0], r.acceleration[0]);
    EXPECT_NEAR(d.acceleration[0], moving ? -a * w * w * w * std::sin(w * s) : 0.0, 1e-12) << t;
  }
  EXPECT_EQ(h.output_spec("reference_rate").unit, "rad/s");
  EXPECT_NE(h.configure_error("{channels: 3, amplitudes: [1]}").find("expected 3 (channels) numbers or none, found 1"),
            std::string::npos);
}

TEST(Quintic, EndsAtRestAndPassesTheMidpointAtItsPeakSpeed) {
  auto h = plugin_block("trajectory.quintic");
  h.configure("{start: [0.0, 1.0], end: [2.0, -1.0], duration: 4.0, start_time: 1.0}");
  auto at = [&](double t) {
    EXPECT_TRUE(h.step(t, 1e-3).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    return h.output<JointState>("reference");
  };
  JointState r = at(1.0);
  EXPECT_NEAR(r.position[0], 0.0, 1e-12);
  EXPECT_NEAR(r.velocity[0], 0.0, 1e-12);
  r = at(3.0);  // s = 1/2: 10 s^3 - 15 s^4 + 6 s^5 = 1/2, speed 30 s^2 (1 - s)^2 / T = 1.875 / T
  EXPECT_NEAR(r.position[0], 1.0, 1e-12);
  EXPECT_NEAR(r.position[1], 0.0, 1e-12);
  EXPECT_NEAR(r.velocity[0], 1.875 * 2.0 / 4.0, 1e-12);
  EXPECT_NEAR(r.acceleration[0], 0.0, 1e-12);
  r = at(6.0);
  EXPECT_NEAR(r.position[1], -1.0, 1e-12);
  EXPECT_NEAR(r.acceleration[1], 0.0, 1e-12);
  EXPECT_NE(h.configure_error("{start: [0, 1], end: [1]}").find("start and end need the same number of joints"),
            std::string::npos);
}

TEST(Parabola, Eq20WithThePapersNumbers) {
  auto h = plugin_block("trajectory.parabola");
  h.configure("{}");
  for (double t : {0.0, 1.0, 2.845, 5.69}) {
    ASSERT_TRUE(h.step(t, 1e-3).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    const TaskState& s = h.output<TaskState>("reference");
    const double u = 5.0 * t / 5.69, ud = 5.0 / 5.69;  // cm, cm/s
    EXPECT_NEAR(s.pose[0], 0.01 * u, 1e-12) << t;
    EXPECT_NEAR(s.pose[2], 0.01 * (u * u + 85.0), 1e-12) << t;
    EXPECT_NEAR(s.pose[1], 0.0, 0.0);
    if (t > 0 && t < 5.69) {
      EXPECT_NEAR(s.twist[2], 0.01 * 2 * u * ud, 1e-12) << t;
      EXPECT_NEAR(s.acceleration[2], 0.01 * 2 * ud * ud, 1e-12) << t;
    }
  }
  auto up = plugin_block("trajectory.parabola");
  up.configure("{z_axis: up}");
  ASSERT_TRUE(up.step(0.0, 1e-3).is_ok());
  EXPECT_NEAR(up.output<TaskState>("reference").pose[2], -0.85, 1e-12);
}

TEST(Waypoints, PassesEachWaypointAtItsTimeAtRest) {
  auto h = plugin_block("trajectory.waypoints");
  h.configure("{times: [0, 1, 3], points: [[0, 0, 0.85, 0, 0, 0], [0.05, 0, 0.9, 0.1, 0, 0], [0, 0.02, 0.95, 0, 0, 0]]}");
  const double points[3][6] = {{0, 0, 0.85, 0, 0, 0}, {0.05, 0, 0.9, 0.1, 0, 0}, {0, 0.02, 0.95, 0, 0, 0}};
  const double times[3] = {0, 1, 3};
  for (int k = 0; k < 3; ++k) {
    ASSERT_TRUE(h.step(times[k], 1e-3).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    const TaskState& s = h.output<TaskState>("reference");
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(s.pose[j], points[k][j], 1e-12) << k << "," << j;
      EXPECT_NEAR(s.twist[j], 0.0, 1e-12) << k << "," << j;  // blend stop
    }
  }
  EXPECT_NE(h.configure_error("{points: [[0, 0, 1]]}").find("key 'points': expected rows of 6 numbers, found 3 in row 0"),
            std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
