#pragma once

#include <kinematics/euler_zyx.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <stdexcept>

// Header-only and independent of the kinematics library: S_J is an input, so this file needs only
// Eigen and kinematics/euler_zyx.hpp (header-only). Get S_J from kinematics::CableRobot::jacobian.

namespace servoflow::dynamics {

using kinematics::Matrix6d;
using kinematics::Vector6d;
using kinematics::ZAxis;

// Rigid platform of a six-cable robot, Eq. (1) of the ICaSbot paper:
//   D(X) X_ddot + C(X, X_dot) + g(X) = -S_J^T T.
// mass in kg, inertia: body-frame inertia about the centre of mass (kg m^2), gravity in m/s^2.
// Defaults are the assumed ICaSbot platform of docs/papers.md (1.0269 kg, diag(0.0037, 0.0037, 0.0074)).
// min_tension (N): tensions below it are reported; max_condition_number: above it S_J is reported
// ill-conditioned (the home pose of the assumed geometry has cond(S_J) = 18.4).
struct CablePlatformParams {
  double mass = 1.0269;
  Eigen::Matrix3d inertia = Eigen::Vector3d(0.0037, 0.0037, 0.0074).asDiagonal();
  double gravity = 9.81;
  ZAxis z_axis = ZAxis::kDown;
  double min_tension = 0.0;
  double max_condition_number = 1e3;
};

enum class TensionStatus {
  kOk,
  kIllConditioned,   // cond(S_J) > max_condition_number: tensions finite but unreliable
  kBelowMinTension,  // every T_i > 0 but some T_i < min_tension
  kSlack,            // some T_i <= 0: a cable would have to push; the motion is not feasible
  kSingular,         // S_J (numerically) singular: tensions are the SVD least-squares answer
};

inline const char* to_string(TensionStatus s) {
  switch (s) {
    case TensionStatus::kOk: return "ok";
    case TensionStatus::kIllConditioned: return "ill_conditioned";
    case TensionStatus::kBelowMinTension: return "below_min_tension";
    case TensionStatus::kSlack: return "slack";
    case TensionStatus::kSingular: return "singular";
  }
  return "unknown";
}

struct TensionResult {
  Vector6d tension = Vector6d::Zero();  // N, positive = cable pulls the platform toward its anchor
  TensionStatus status = TensionStatus::kOk;  // the worst of the flags below
  bool slack = false;                   // any T_i <= 0
  bool below_min_tension = false;       // any T_i < min_tension
  bool ill_conditioned = false;
  bool singular = false;
  unsigned slack_mask = 0;              // bit i: T_i <= 0
  double condition_number = 0.0;        // sigma_max / sigma_min of S_J
  double min_tension = 0.0;             // min_i T_i (N)
};

// Eq. (3): nu = X_ddot_d + K_D (X_dot_d - X_dot) + K_P (X_d - X), gains per DOF (1/s, 1/s^2).
inline Vector6d computed_acceleration(const Vector6d& x_d, const Vector6d& x_dot_d, const Vector6d& x_ddot_d,
                                      const Vector6d& x, const Vector6d& x_dot, const Vector6d& k_p,
                                      const Vector6d& k_d) {
  return x_ddot_d + k_d.cwiseProduct(x_dot_d - x_dot) + k_p.cwiseProduct(x_d - x);
}

// Eq. (6): drum motor torque tau = r T + J beta_ddot + c beta_dot, per drum (N m). Note that the PWM
// tables (pwm_map) were fitted against the static load r m g with the speed dependence inside the
// polynomial, so feed them r T (J = c = 0 here) unless J and c are known separately.
inline double motor_torque(double tension, double beta_dot, double beta_ddot, double drum_radius,
                           double drum_inertia, double viscous_damping) {
  return drum_radius * tension + drum_inertia * beta_ddot + viscous_damping * beta_dot;
}
inline Vector6d motor_torque(const Vector6d& tension, const Vector6d& beta_dot, const Vector6d& beta_ddot,
                             double drum_radius, double drum_inertia, double viscous_damping) {
  return drum_radius * tension + drum_inertia * beta_ddot + viscous_damping * beta_dot;
}

// Inverse and forward dynamics of the platform. Pose X = (x, y, z, psi, theta, phi) (m, rad),
// X_dot its derivative (Euler-angle rates), S_J = dq/dX (6 x 6). Gravity enters as the paper's
// g = [0, 0, -m g, 0, 0, 0] when Z points down (+m g when Z points up). The rotational rows are
// the Euler-angle projection P^T of the body-frame Euler equations, with omega_b = P Theta_dot:
//   D = diag(m I3, P^T I P),  C = [0; P^T (I P_dot Theta_dot + omega_b x I omega_b)].
// Tension solve (the corrected Eq. 2): T = -S_J^-T (D nu + C + g). Slack (T_i <= 0), tensions below
// min_tension, ill-conditioning and singularity are reported in TensionResult, never hidden.
// Constructor throws std::invalid_argument on bad parameters; the per-call functions do not
// allocate (fixed 6 x 6 Eigen types) and do not throw.
class CablePlatform {
 public:
  explicit CablePlatform(const CablePlatformParams& params = {}) : params_(params) {
    if (!(params_.mass > 0.0) || !std::isfinite(params_.mass))
      throw std::invalid_argument("CablePlatform: mass must be positive (kg)");
    if (!params_.inertia.allFinite() || (params_.inertia - params_.inertia.transpose()).norm() > 1e-12 ||
        !(params_.inertia.ldlt().vectorD().array() > 0.0).all())
      throw std::invalid_argument("CablePlatform: inertia must be symmetric positive definite (kg m^2)");
    if (!(params_.gravity >= 0.0)) throw std::invalid_argument("CablePlatform: gravity must be >= 0 (m/s^2)");
    if (!(params_.min_tension >= 0.0)) throw std::invalid_argument("CablePlatform: min_tension must be >= 0 (N)");
    if (!(params_.max_condition_number > 1.0))
      throw std::invalid_argument("CablePlatform: max_condition_number must be > 1");
  }

  const CablePlatformParams& params() const { return params_; }

  Matrix6d mass_matrix(const Vector6d& x) const {
    const Eigen::Matrix3d p = kinematics::euler_rate_matrix(x[3], x[4]);
    Matrix6d d = Matrix6d::Zero();
    d.topLeftCorner<3, 3>() = params_.mass * Eigen::Matrix3d::Identity();
    d.bottomRightCorner<3, 3>() = p.transpose() * params_.inertia * p;
    return d;
  }

  // The velocity-product vector C(X, X_dot) (the paper's "C(X, X_dot) X_dot" as one vector).
  Vector6d coriolis(const Vector6d& x, const Vector6d& x_dot) const {
    const Eigen::Matrix3d p = kinematics::euler_rate_matrix(x[3], x[4]);
    const Eigen::Matrix3d p_dot = kinematics::euler_rate_matrix_dot(x[3], x[4], x_dot[3], x_dot[4]);
    const Eigen::Vector3d w = p * x_dot.tail<3>();
    Vector6d c = Vector6d::Zero();
    c.tail<3>() = p.transpose() * (params_.inertia * (p_dot * x_dot.tail<3>()) + w.cross(params_.inertia * w));
    return c;
  }

  Vector6d gravity_vector() const {
    Vector6d g = Vector6d::Zero();
    g[2] = -kinematics::gravity_sign(params_.z_axis) * params_.mass * params_.gravity;
    return g;
  }

  TensionResult solve_tension(const Vector6d& x, const Vector6d& x_dot, const Vector6d& nu,
                              const Matrix6d& s_j) const {
    const Vector6d rhs = mass_matrix(x) * nu + coriolis(x, x_dot) + gravity_vector();
    return tension_from_generalized_force(-rhs, s_j);
  }

  // Solves S_J^T T = q for T (q: generalised cable force, the right side of Eq. 1) and classifies it.
  TensionResult tension_from_generalized_force(const Vector6d& q, const Matrix6d& s_j) const {
    TensionResult out;
    const Eigen::JacobiSVD<Matrix6d> svd(s_j.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    const auto& sv = svd.singularValues();
    const double smax = sv[0], smin = sv[5];
    out.singular = !(smax > 0.0) || !(smin > smax * 1e-12);
    out.condition_number = out.singular ? std::numeric_limits<double>::infinity() : smax / smin;
    out.tension = svd.solve(q);
    classify(out);
    return out;
  }

  // Forward dynamics for a plant: X_ddot = D^-1 (-S_J^T T - C - g).
  Vector6d forward_dynamics(const Vector6d& x, const Vector6d& x_dot, const Vector6d& tension,
                            const Matrix6d& s_j) const {
    const Vector6d f = -s_j.transpose() * tension - coriolis(x, x_dot) - gravity_vector();
    Vector6d a;
    a.head<3>() = f.head<3>() / params_.mass;
    const Eigen::Matrix3d p = kinematics::euler_rate_matrix(x[3], x[4]);
    a.tail<3>() = (p.transpose() * params_.inertia * p).partialPivLu().solve(f.tail<3>());
    return a;
  }

 private:
  void classify(TensionResult& out) const {
    out.min_tension = out.tension.minCoeff();
    for (int i = 0; i < 6; ++i)
      if (!(out.tension[i] > 0.0)) out.slack_mask |= 1u << i;
    out.slack = out.slack_mask != 0;
    out.below_min_tension = out.min_tension < params_.min_tension;
    out.ill_conditioned = out.condition_number > params_.max_condition_number;
    if (out.singular || !out.tension.allFinite()) out.status = TensionStatus::kSingular;
    else if (out.slack) out.status = TensionStatus::kSlack;
    else if (out.below_min_tension) out.status = TensionStatus::kBelowMinTension;
    else if (out.ill_conditioned) out.status = TensionStatus::kIllConditioned;
    else out.status = TensionStatus::kOk;
  }

  CablePlatformParams params_;
};

}  // namespace servoflow::dynamics
