#pragma once

#include <chain/chain_model.hpp>

#include <Eigen/Core>

#include <memory>

namespace servoflow::chain {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// The tip of the chain in the base frame.
struct TipState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();     // m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // tip axes in base coordinates
  // (x, y, z, ψ, θ, φ) with rotation = Rz(φ) Ry(θ) Rx(ψ), the layout of the project's TaskState;
  // angles in (-π, π], θ in [-π/2, π/2].
  Vector6d pose = Vector6d::Zero();
  // Linear velocity of the tip's origin and angular velocity, both in base coordinates (= J q̇).
  Vector6d twist = Vector6d::Zero();
  // d/dt of pose: (ẋ, ẏ, ż, ψ̇, θ̇, φ̇), TaskState's twist field. The Euler rates are undefined at
  // cos θ = 0 (gimbal lock): there they are left at zero and euler_singular is set.
  Vector6d pose_rate = Vector6d::Zero();
  bool euler_singular = false;
};

// Rotation = Rz(φ) Ry(θ) Rx(ψ) → (ψ, θ, φ); at gimbal lock ψ = 0 and φ takes the whole rotation.
Eigen::Vector3d euler_zyx_of(const Eigen::Matrix3d& r);

// Forward kinematics and the geometric Jacobian of a chain (KDL's recursive solvers on a private
// copy of the chain). Construction allocates the workspace; forward() and jacobian() then never
// allocate. Not thread-safe: one instance per thread.
class ChainKinematics {
 public:
  explicit ChainKinematics(const ChainModel& model);
  ~ChainKinematics();
  ChainKinematics(ChainKinematics&&) noexcept;
  ChainKinematics& operator=(ChainKinematics&&) noexcept;

  int dof() const { return dof_; }

  // Tip pose at q (twist and pose_rate zero).
  const TipState& forward(const Eigen::Ref<const Eigen::VectorXd>& q);
  // Tip pose and velocity at (q, q̇); also updates jacobian().
  const TipState& forward(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);
  // Geometric Jacobian at q: rows (v; ω) of the tip's origin in base coordinates, one column
  // per joint (for a prismatic joint, its axis in the v rows).
  const Jacobian& jacobian(const Eigen::Ref<const Eigen::VectorXd>& q);
  const Jacobian& last_jacobian() const { return jacobian_; }
  // d/dt of pose_rate along the motion (q, q̇, q̈): (ẍ, ÿ, z̈, ψ̈, θ̈, φ̈), TaskState's acceleration
  // field, by the fourth-order central difference of pose_rate(q + s q̇, q̇ + s q̈) in s with
  // h = 1e-3 s / max(1, |q̇|∞) (exact in q̈, which enters linearly; truncation ~(h|q̇|∞)⁴/30,
  // rounding ~1e-13 relative). Returns false, out zero, near gimbal lock. Overwrites the state
  // forward() last returned.
  bool pose_acceleration(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                         const Eigen::Ref<const Eigen::VectorXd>& qdd, Vector6d& out);

 private:
  struct Solvers;
  std::unique_ptr<Solvers> solvers_;
  int dof_ = 0;
  TipState tip_;
  Jacobian jacobian_;
  Eigen::VectorXd q_s_, qd_s_;  // pose_acceleration()'s stencil points
};

}  // namespace servoflow::chain
