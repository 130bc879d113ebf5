#pragma once

#include <kinematics/cable_robot.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

// Header-only: turns the lists a robot file holds into a CableRobotGeometry, with messages that say
// which entry is wrong. Used by every block that needs the cable geometry (IK, inverse dynamics,
// plant, estimator), so they all read the same robot file the same way.

namespace servoflow::kinematics {

// "down" | "up" (docs/papers.md: the paper's gravity vector means Z points down).
inline ZAxis parse_z_axis(const std::string& text) {
  if (text == "down") return ZAxis::kDown;
  if (text == "up") return ZAxis::kUp;
  throw std::invalid_argument("z_axis: expected 'down' or 'up', got '" + text + "'");
}

// A pose from a 6-number list (x, y, z, psi, theta, phi); `what` names it in errors.
inline Vector6d pose_from_list(const std::vector<double>& v, const std::string& what) {
  if (v.size() != 6)
    throw std::invalid_argument(what + ": expected 6 numbers (x, y, z, psi, theta, phi in m and rad), got " +
                                std::to_string(v.size()));
  Vector6d x;
  for (int i = 0; i < 6; ++i) {
    x[i] = v[static_cast<std::size_t>(i)];
    if (!std::isfinite(x[i])) throw std::invalid_argument(what + ": non-finite entry " + std::to_string(i));
  }
  return x;
}

// anchors[i] = A_i (world frame, m), platform_points[i] = b_i (body frame, m), one [x, y, z] per
// cable; drum radius r (m). Allocates; throws std::invalid_argument naming the bad entry (the
// CableRobot constructor then checks what depends on more than one entry).
inline CableRobotGeometry build_cable_geometry(const std::vector<std::vector<double>>& anchors,
                                               const std::vector<std::vector<double>>& platform_points,
                                               double drum_radius, ZAxis z_axis) {
  if (anchors.size() != platform_points.size())
    throw std::invalid_argument("geometry: " + std::to_string(anchors.size()) + " anchors but " +
                                std::to_string(platform_points.size()) + " platform_points (one per cable)");
  if (anchors.size() < 6)
    throw std::invalid_argument("geometry: need at least 6 cables, got " + std::to_string(anchors.size()));
  if (!(drum_radius > 0.0) || !std::isfinite(drum_radius))
    throw std::invalid_argument("geometry: drum_radius must be > 0 (m), got " + std::to_string(drum_radius));
  auto point = [](const std::vector<double>& v, const std::string& what) {
    if (v.size() != 3)
      throw std::invalid_argument(what + ": expected [x, y, z] in m, got " + std::to_string(v.size()) + " numbers");
    for (double c : v)
      if (!std::isfinite(c)) throw std::invalid_argument(what + ": non-finite coordinate");
    return Eigen::Vector3d(v[0], v[1], v[2]);
  };
  CableRobotGeometry g;
  g.drum_radius = drum_radius;
  g.z_axis = z_axis;
  for (std::size_t i = 0; i < anchors.size(); ++i) {
    g.anchors.push_back(point(anchors[i], "geometry.anchors[" + std::to_string(i) + "]"));
    g.platform_points.push_back(point(platform_points[i], "geometry.platform_points[" + std::to_string(i) + "]"));
  }
  return g;
}

}  // namespace servoflow::kinematics
