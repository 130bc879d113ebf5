#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <trajectory/task_sample.hpp>

namespace servoflow::trajectory {

enum class WaypointBlend {
  kStop,    // rest (zero velocity and acceleration) at every waypoint
  kSmooth,  // pass through interior waypoints without stopping (see WaypointPath)
};

struct WaypointPathConfig {
  std::vector<double> times;         // s, strictly increasing; the path is held outside [front, back]
  std::vector<TaskVector6> points;   // pose at each time (m, rad)
  WaypointBlend blend = WaypointBlend::kStop;
};

// Task-space path through waypoints, one quintic Hermite segment per interval and DOF: position,
// velocity and acceleration are continuous everywhere (also where the path starts and ends, from and
// to rest). Each segment matches position, velocity and acceleration at both ends:
//   p(s) = c0 + c1 s + ... + c5 s^5 over the segment's duration.
// kStop rests at every waypoint (each segment is the usual 10-15-6 quintic). kSmooth gives interior
// waypoint i the velocity of the two neighbouring chords averaged, (chord_{i-1} + chord_i)/2, when both
// chords have the same sign in that DOF and 0 otherwise (so a DOF never overshoots a waypoint where it
// turns), acceleration 0 at every waypoint; start and end are at rest.
// The constructor allocates, and throws std::invalid_argument on fewer than 2 waypoints, mismatched
// sizes, non-increasing or non-finite times, non-finite points. sample() does not allocate or throw;
// a NaN time returns the first waypoint.
class WaypointPath {
 public:
  explicit WaypointPath(WaypointPathConfig config) : c_(std::move(config)) {
    const std::size_t n = c_.times.size();
    if (n < 2) throw std::invalid_argument("WaypointPath: need at least 2 waypoints, got " + std::to_string(n));
    if (c_.points.size() != n)
      throw std::invalid_argument("WaypointPath: " + std::to_string(n) + " times but " +
                                  std::to_string(c_.points.size()) + " points");
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(c_.times[i])) throw std::invalid_argument("WaypointPath: time " + std::to_string(i) + " is not finite");
      if (!c_.points[i].allFinite()) throw std::invalid_argument("WaypointPath: point " + std::to_string(i) + " is not finite");
      if (i > 0 && !(c_.times[i] > c_.times[i - 1]))
        throw std::invalid_argument("WaypointPath: times must be strictly increasing (time " + std::to_string(i) + ")");
    }
    std::vector<TaskVector6> v(n, TaskVector6::Zero());
    if (c_.blend == WaypointBlend::kSmooth) {
      for (std::size_t i = 1; i + 1 < n; ++i) {
        const TaskVector6 before = (c_.points[i] - c_.points[i - 1]) / (c_.times[i] - c_.times[i - 1]);
        const TaskVector6 after = (c_.points[i + 1] - c_.points[i]) / (c_.times[i + 1] - c_.times[i]);
        for (int k = 0; k < 6; ++k) v[i][k] = before[k] * after[k] > 0.0 ? 0.5 * (before[k] + after[k]) : 0.0;
      }
    }
    segments_.resize(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const double T = c_.times[i + 1] - c_.times[i];
      Segment& s = segments_[i];
      for (int k = 0; k < 6; ++k) {
        // Quintic Hermite with a0 = a1 = 0: h = p1 - p0.
        const double p0 = c_.points[i][k], h = c_.points[i + 1][k] - p0, v0 = v[i][k], v1 = v[i + 1][k];
        s.c[0][k] = p0;
        s.c[1][k] = v0;
        s.c[2][k] = 0.0;
        s.c[3][k] = (20.0 * h - (8.0 * v1 + 12.0 * v0) * T) / (2.0 * T * T * T);
        s.c[4][k] = (-30.0 * h + (14.0 * v1 + 16.0 * v0) * T) / (2.0 * T * T * T * T);
        s.c[5][k] = (12.0 * h - 6.0 * (v1 + v0) * T) / (2.0 * T * T * T * T * T);
      }
    }
  }

  TaskSample sample(double t) const noexcept {
    TaskSample out;
    if (!(t > c_.times.front())) {  // also NaN
      out.pose = c_.points.front();
      return out;
    }
    if (t >= c_.times.back()) {
      out.pose = c_.points.back();
      return out;
    }
    const auto it = std::upper_bound(c_.times.begin(), c_.times.end(), t);
    const std::size_t i = static_cast<std::size_t>(it - c_.times.begin()) - 1;
    const Segment& s = segments_[i];
    const double x = t - c_.times[i];
    out.pose = s.c[0] + x * (s.c[1] + x * (s.c[2] + x * (s.c[3] + x * (s.c[4] + x * s.c[5]))));
    out.twist = s.c[1] + x * (2.0 * s.c[2] + x * (3.0 * s.c[3] + x * (4.0 * s.c[4] + x * 5.0 * s.c[5])));
    out.acceleration = 2.0 * s.c[2] + x * (6.0 * s.c[3] + x * (12.0 * s.c[4] + x * 20.0 * s.c[5]));
    return out;
  }

  double start_time() const noexcept { return c_.times.front(); }
  double end_time() const noexcept { return c_.times.back(); }
  const WaypointPathConfig& config() const noexcept { return c_; }

 private:
  struct Segment {
    TaskVector6 c[6];
  };
  WaypointPathConfig c_;
  std::vector<Segment> segments_;
};

}  // namespace servoflow::trajectory
