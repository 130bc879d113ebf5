#pragma once

#include <chain/chain_kinematics.hpp>
#include <chain/chain_model.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <limits>

namespace servoflow::chain {

enum class IkStatus {
  kConverged,      // within both tolerances; q holds the solution
  kNotConverged,   // unreachable, blocked by a joint limit or out of iterations; q unchanged
  kJointStep,      // converged, but some joint moved more than max_joint_step from the seed
                   // (another IK branch, or a pass through a singularity); q unchanged
  kInvalidTarget,  // non-finite target or seed; q unchanged
};

const char* to_string(IkStatus status);

struct IkConfig {
  // Weights of the task error components (x, y, z, rotation about x, y, z of the base frame);
  // 0 leaves a component free, e.g. (1, 0, 1, 0, 0, 0) for an arm moving in the x-z plane.
  Vector6d weights = Vector6d::Ones();
  double position_tolerance = 1e-6;     // m, on the weighted-in position components
  double orientation_tolerance = 1e-6;  // rad, on the weighted-in rotation components
  int max_iterations = 100;
  double initial_damping = 1e-3;        // Levenberg–Marquardt λ at the first iteration
  double max_joint_step = std::numeric_limits<double>::infinity();  // rad or m, |q - seed|∞
};

struct IkResult {
  IkStatus status = IkStatus::kNotConverged;
  int iterations = 0;
  double position_error = 0.0;     // m, at the best iterate
  double orientation_error = 0.0;  // rad, at the best iterate
};

// Position inverse kinematics by damped least squares with Levenberg–Marquardt adaptation of
// the damping: each iteration solves (J_wᵀ J_w + λ I) Δq = J_wᵀ W e, where e is the tip's
// position error and the rotation vector of R_target Rᵀ(q), W = diag(weights), J_w = W J.
// A step is accepted when it lowers |W e|², which divides λ by 3; otherwise λ is multiplied by 5
// and the step retried. Every iterate is clamped into the URDF position limits, so a solution
// always respects them. Warm start: the caller passes the last solution as the seed (the
// solve() argument is in/out), which keeps the solver on one branch; the result is written only
// on kConverged, so a failure never moves the joints. The constructor allocates the workspace;
// solve() does not allocate. Not thread-safe: one instance per thread.
class ChainIk {
 public:
  ChainIk(const ChainModel& model, const IkConfig& config = IkConfig{});

  const IkConfig& config() const { return config_; }
  // target: (x, y, z, ψ, θ, φ), the TaskState pose layout, R = Rz(φ) Ry(θ) Rx(ψ).
  // q: in, the seed; out, the solution when the status is kConverged (else unchanged).
  IkResult solve(const Vector6d& target, Eigen::Ref<Eigen::VectorXd> q);
  // The best iterate of the last solve (also on failure), for diagnostics.
  const Eigen::VectorXd& last_iterate() const { return best_; }

  // Joint rates for a pose rate at q: the pose rate (ẋ, ẏ, ż, ψ̇, θ̇, φ̇), TaskState's twist
  // field, becomes the twist (v, ω = R P Θ̇) and (J_wᵀ J_w + λ I) q̇ = J_wᵀ W (v, ω) is solved
  // with the fixed λ = initial_damping² (damped least squares: bounded near singularities, so
  // q̇ is exact only to O(λ) there). Returns the weighted twist residual |W (J q̇ - twist)|.
  double joint_rates(const Eigen::Ref<const Eigen::VectorXd>& q, const Vector6d& pose_rate,
                     Eigen::Ref<Eigen::VectorXd> qd);
  // Joint accelerations along the reference: q̈ = d/dt joint_rates(q(t), Ẋ(t)), by the
  // fourth-order central difference of joint_rates(q + s q̇, Ẋ + s Ẍ) in s with h = 1e-3 s /
  // max(1, |q̇|∞) (q̇ is linear in Ẋ, so exact in Ẍ; otherwise as ChainKinematics::
  // pose_acceleration). q̇ is the joint_rates() of (q, pose_rate).
  void joint_accelerations(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                           const Vector6d& pose_rate, const Vector6d& pose_acceleration,
                           Eigen::Ref<Eigen::VectorXd> qdd);

 private:
  double error_at(const Eigen::VectorXd& q, const Eigen::Vector3d& p_target, const Eigen::Matrix3d& r_target,
                  Vector6d& e);
  void clamp(Eigen::VectorXd& q) const;
  bool within_tolerance(const Vector6d& e, IkResult& r) const;

  IkConfig config_;
  ChainKinematics kinematics_;
  Eigen::VectorXd lower_, upper_;  // ±inf where a joint has no position limit
  Eigen::VectorXd q_, best_, trial_, step_, gradient_, q_s_, qd_s_;
  Jacobian weighted_jacobian_;
  Eigen::MatrixXd normal_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace servoflow::chain
