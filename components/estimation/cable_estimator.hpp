#pragma once

#include <estimation/encoder.hpp>
#include <kinematics/cable_robot.hpp>

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <cstdint>

namespace servoflow::estimation {

using kinematics::Matrix6d;
using kinematics::Vector6d;

// Settings of the six-cable state estimator. robot: geometry and q0 (drum angle 0 = the reference
// pose, as in the plant); encoder: per drum (2400 counts/rev on ICaSbot) with its speed filter;
// initial_pose: the first guess of forward kinematics (then the previous estimate);
// load_cell_scale / load_cell_offset: tension = scale * reading + offset (N).
struct CableEstimatorConfig {
  EncoderEstimatorConfig encoder{};
  Vector6d initial_pose = Vector6d::Zero();
  kinematics::FkOptions fk{};
  double load_cell_scale = 1.0;
  double load_cell_offset = 0.0;
};

struct CableEstimate {
  Vector6d drum_angle = Vector6d::Zero();  // beta (rad), the quantised encoder angle
  Vector6d drum_speed = Vector6d::Zero();  // beta_dot (rad/s), filtered finite difference
  Vector6d drum_accel = Vector6d::Zero();  // beta_ddot (rad/s^2), if the encoder config estimates it
  Vector6d tension = Vector6d::Zero();     // N, from the load cells
  Vector6d pose = Vector6d::Zero();        // X by forward kinematics of q = q0 - r beta
  Vector6d pose_rate = Vector6d::Zero();   // X_dot = -S_J^-1 r beta_dot
  Vector6d pose_accel = Vector6d::Zero();  // X_ddot = S_J^-1 (-r beta_ddot - dS_J/dt X_dot)
  bool fk_converged = false;
  double fk_residual = 0.0;  // m
  int fk_iterations = 0;
  bool fault = false;        // an encoder sample was rejected or FK did not converge
};

// State estimate of a six-cable robot from what its board reports: encoder counts per drum and one
// load-cell reading per cable. The drums go through estimation::EncoderEstimator (counts -> angle,
// finite-difference speed, optional low-pass and acceleration); the platform pose is the forward
// kinematics (kinematics::CableForwardKinematics, Levenberg-Marquardt from the previous estimate)
// of the cable lengths those angles give, and its rates follow from the cable Jacobian, Eq. (5):
// S_J X_dot = -r beta_dot. The same class serves a simulated sensor topic and a hardware board.
// Exactly 6 cables. The constructor allocates and throws std::invalid_argument on a bad config;
// update() does not allocate and does not throw (a failed FK is reported, the best pose kept).
class CableEstimator {
 public:
  CableEstimator(kinematics::CableRobot robot, const CableEstimatorConfig& config);

  void reset();
  // counts: encoder counts since the reference pose; load_cells: raw readings; dt: since the last call.
  const CableEstimate& update(const std::array<std::int64_t, 6>& counts, const Vector6d& load_cells,
                              double dt) noexcept;

  const CableEstimate& estimate() const noexcept { return est_; }
  const kinematics::CableRobot& robot() const noexcept { return fk_.robot(); }
  const CableEstimatorConfig& config() const noexcept { return config_; }

 private:
  CableEstimatorConfig config_;
  kinematics::CableForwardKinematics fk_;
  std::array<EncoderEstimator, 6> encoders_;
  CableEstimate est_;
  Eigen::Matrix<double, 6, 1> lengths_;
  Matrix6d s_j_, s_j_dot_;
  Eigen::PartialPivLU<Matrix6d> lu_;
};

}  // namespace servoflow::estimation
