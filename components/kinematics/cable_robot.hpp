#pragma once

#include <kinematics/euler_zyx.hpp>

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace servoflow::kinematics {

using MatrixX6d = Eigen::Matrix<double, Eigen::Dynamic, 6>;

// Geometry of a cable-suspended platform with m >= 6 cables.
// anchors[i]: world-frame exit point A_i of cable i (m); platform_points[i]: body-frame
// attachment b_i (m); drum_radius r (m) converts cable length to drum angle, q = q0 - r*beta
// (beta > 0 winds the cable in, i.e. moves the platform up towards the anchors).
struct CableRobotGeometry {
  std::vector<Eigen::Vector3d> anchors;
  std::vector<Eigen::Vector3d> platform_points;
  double drum_radius = 0.015;
  ZAxis z_axis = ZAxis::kDown;

  std::size_t cable_count() const { return anchors.size(); }
};

// ASSUMED ICaSbot-like geometry (the paper does not publish one; see docs/papers.md):
// anchors in the plane Z = 0, in pairs at 90, 210, 330 deg +- 10 deg on a 0.60 m radius; platform
// points in pairs at c +- 50 deg on a 0.12 m radius; anchor c + s*10 deg is joined to platform
// point c + s*50 deg (s = +-1). Cable order: c = 90, 210, 330, and s = -1 before s = +1.
// With z_axis = kDown the platform hangs at +z; with kUp, at -z. Allocates (vectors).
CableRobotGeometry make_icasbot_geometry(ZAxis z_axis = ZAxis::kDown);

// Home pose of the assumed ICaSbot: 0.85 m below the anchor plane, level: (0, 0, +-0.85, 0, 0, 0).
Vector6d icasbot_home_pose(ZAxis z_axis = ZAxis::kDown);

// Inverse kinematics, Jacobian and drum kinematics of a cable robot (Eqs. 1, 4, 5 of the ICaSbot
// paper). Pose X = (x, y, z, psi, theta, phi) in m and rad, R = Rz(phi) Ry(theta) Rx(psi);
// X_dot is the time derivative of that vector (Euler-angle rates, not omega).
//   q_i(X)   = |A_i - p - R b_i|                       cable lengths (m)
//   S_J(X)   = dq/dX, m x 6                            (columns x, y, z, psi, theta, phi)
//   beta     = (q0 - q) / r,  beta_dot = -S_J X_dot / r,
//   beta_ddot = -(dS_J/dt X_dot + S_J X_ddot) / r       (rad, rad/s, rad/s^2)
// Outputs go to caller-provided vectors/matrices sized m (or m x 6); the per-call functions do not
// allocate and do not throw (a size mismatch is a programming error caught by an assert).
// The constructor copies the geometry and throws std::invalid_argument on a bad one.
class CableRobot {
 public:
  // q0 = cable lengths at reference_pose, i.e. beta = 0 there.
  CableRobot(CableRobotGeometry geometry, const Vector6d& reference_pose);
  // q0 given explicitly (m entries, m).
  CableRobot(CableRobotGeometry geometry, const Eigen::VectorXd& reference_lengths);

  const CableRobotGeometry& geometry() const { return geometry_; }
  std::size_t cable_count() const { return geometry_.anchors.size(); }
  double drum_radius() const { return geometry_.drum_radius; }
  const Eigen::VectorXd& reference_lengths() const { return q0_; }

  void cable_lengths(const Vector6d& x, Eigen::Ref<Eigen::VectorXd> q) const;
  void jacobian(const Vector6d& x, Eigen::Ref<MatrixX6d> s_j) const;
  // Analytic d/dt S_J along x_dot (differentiates the unit cable vectors and P; see the .cpp).
  void jacobian_dot(const Vector6d& x, const Vector6d& x_dot, Eigen::Ref<MatrixX6d> s_j_dot) const;

  void drum_angles(const Vector6d& x, Eigen::Ref<Eigen::VectorXd> beta) const;
  void drum_rates(const Vector6d& x, const Vector6d& x_dot, Eigen::Ref<Eigen::VectorXd> beta_dot) const;
  void drum_accelerations(const Vector6d& x, const Vector6d& x_dot, const Vector6d& x_ddot,
                          Eigen::Ref<Eigen::VectorXd> beta_ddot) const;
  // q = q0 - r beta.
  void lengths_from_drum_angles(const Eigen::Ref<const Eigen::VectorXd>& beta,
                                Eigen::Ref<Eigen::VectorXd> q) const;

  // One cable: returns q_i and writes row i of S_J. Used by the solvers so that no m x 6 matrix is
  // needed; r and p must be rotation_zyx and euler_rate_matrix of x.
  double cable_row(std::size_t i, const Vector6d& x, const Eigen::Matrix3d& r,
                   const Eigen::Matrix3d& p, Vector6d& row) const;

 private:
  void validate() const;
  void cable_row_dot(std::size_t i, const Vector6d& x, const Vector6d& x_dot, const Eigen::Matrix3d& r,
                     const Eigen::Matrix3d& p, const Eigen::Matrix3d& p_dot, Vector6d& row,
                     Vector6d& row_dot) const;

  CableRobotGeometry geometry_;
  Eigen::VectorXd q0_;
};

enum class FkStatus {
  kConverged,      // max |q(X) - q_measured| <= residual_tolerance
  kMaxIterations,  // ran out of iterations while still improving
  kStalled,        // no step reduces the residual any more: local minimum / impossible lengths
  kInvalidInput,   // wrong size, non-finite or non-positive lengths, non-finite guess
};

const char* to_string(FkStatus status);

struct FkOptions {
  int max_iterations = 100;
  double residual_tolerance = 1e-12;  // m, on max_i |q_i(X) - q_i|
  double step_tolerance = 1e-15;      // relative step size below which the solver has stalled
  double initial_damping = 1e-3;      // Levenberg-Marquardt lambda (scales diag(J^T J))
  double max_damping = 1e10;
};

struct FkResult {
  FkStatus status = FkStatus::kInvalidInput;
  bool converged = false;
  int iterations = 0;     // LM iterations (accepted and rejected steps)
  double residual = 0.0;  // max_i |q_i(X) - q_i| at the returned pose (m)
  Vector6d pose = Vector6d::Zero();  // best pose found (the initial guess on kInvalidInput)
};

// Forward kinematics: the pose whose cable lengths match m measured lengths, by
// Levenberg-Marquardt from an initial guess (the previous pose when tracking). Works for any
// m >= 6; the normal equations are accumulated cable by cable, so solve() needs no workspace,
// does not allocate and does not throw. Failure is reported in FkResult, never hidden: an
// impossible length set ends in kStalled with the residual it could not remove.
class CableForwardKinematics {
 public:
  explicit CableForwardKinematics(CableRobot robot, FkOptions options = {});

  FkResult solve(const Eigen::Ref<const Eigen::VectorXd>& lengths, const Vector6d& initial_guess) const;

  const CableRobot& robot() const { return robot_; }
  const FkOptions& options() const { return options_; }

 private:
  // Returns the squared-residual cost; fills H = J^T J, g = J^T r and the max residual when asked.
  double evaluate(const Eigen::Ref<const Eigen::VectorXd>& lengths, const Vector6d& x, Matrix6d* h,
                  Vector6d* g, double* max_residual) const;

  CableRobot robot_;
  FkOptions options_;
};

}  // namespace servoflow::kinematics
