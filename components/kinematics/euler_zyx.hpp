#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

// Header-only on purpose: the platform dynamics (dynamics/cable_platform.hpp) needs the same
// rotation and rate matrices without linking the kinematics library.

namespace servoflow::kinematics {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Which way the world Z axis points. The ICaSbot paper writes gravity as g = [0, 0, -mg, 0, 0, 0]
// on the left of Eq. (1), which only balances with Z pointing down (its parabola, Eq. 20,
// descends from z = 0.85 m to 1.10 m below the anchors), so kDown is the default everywhere.
enum class ZAxis { kDown, kUp };

// +1 when Z points down: the sign of the gravitational acceleration along world Z.
inline double gravity_sign(ZAxis z_axis) { return z_axis == ZAxis::kDown ? 1.0 : -1.0; }

// R = Rz(phi) * Ry(theta) * Rx(psi) for a pose X = (x, y, z, psi, theta, phi).
inline Eigen::Matrix3d rotation_zyx(double psi, double theta, double phi) {
  const double cps = std::cos(psi), sps = std::sin(psi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  const double cph = std::cos(phi), sph = std::sin(phi);
  Eigen::Matrix3d r;
  r << cph * cth, cph * sth * sps - sph * cps, cph * sth * cps + sph * sps,  //
      sph * cth, sph * sth * sps + cph * cps, sph * sth * cps - cph * sps,   //
      -sth, cth * sps, cth * cps;
  return r;
}

// The paper's P: body-frame angular velocity omega_b = P(psi, theta) * d/dt(psi, theta, phi) for the
// rotation above (checked: R^T dR/dt = [P * Theta_dot]_x).
inline Eigen::Matrix3d euler_rate_matrix(double psi, double theta) {
  const double cps = std::cos(psi), sps = std::sin(psi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  Eigen::Matrix3d p;
  p << 1.0, 0.0, -sth,  //
      0.0, cps, sps * cth,   //
      0.0, -sps, cps * cth;
  return p;
}

// dP/dt along the Euler-angle rates (psi_dot, theta_dot); P does not depend on phi.
inline Eigen::Matrix3d euler_rate_matrix_dot(double psi, double theta, double psi_dot,
                                             double theta_dot) {
  const double cps = std::cos(psi), sps = std::sin(psi);
  const double cth = std::cos(theta), sth = std::sin(theta);
  Eigen::Matrix3d pd;
  pd << 0.0, 0.0, -cth * theta_dot,                                        //
      0.0, -sps * psi_dot, cps * cth * psi_dot - sps * sth * theta_dot,  //
      0.0, -cps * psi_dot, -sps * cth * psi_dot - cps * sth * theta_dot;
  return pd;
}

}  // namespace servoflow::kinematics
