#pragma once

#include <chain/chain_model.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <memory>

namespace servoflow::chain {

// Rigid-body dynamics of the chain, τ = M(q) q̈ + C(q, q̇) q̇ + G(q) (N·m or N per joint), by KDL's
// recursive Newton–Euler (τ, C q̇ + G) and composite-rigid-body (M) algorithms on a private copy
// of the chain. Gravity is a vector in the base frame (m/s², e.g. (0, 0, -9.81) for z up; zero
// switches it off). The time derivative along a trajectory, given the jerk, is
//   dτ/dt = lim (τ(q + s q̇, q̇ + s q̈, q̈ + s q⃛) - τ(q, q̇, q̈)) / s
// (the chain rule: the directional derivative of RNE along (q̇, q̈, q⃛)), evaluated by the
// fourth-order central difference  [8(τ(h) - τ(-h)) - (τ(2h) - τ(-2h))] / (12 h)  with
// h = 1e-3 s / max(1, |q̇|∞). τ is affine in q̈ and quadratic in q̇, so the stencil is exact in
// those; its truncation error comes from q alone and is at most h⁴/30 · max|d⁵τ/ds⁵|, about
// (h |q̇|∞)⁴/30 ≈ 3e-14 of the torque's scale; rounding adds about 1.5 ε_RNE / h with ε_RNE a few
// ulps of |τ|, i.e. ~1e-12 relative. Four RNE passes per call.
// Construction allocates; every other member never allocates. Not thread-safe.
class ChainDynamics {
 public:
  ChainDynamics(const ChainModel& model, const Eigen::Vector3d& gravity);
  ~ChainDynamics();
  ChainDynamics(ChainDynamics&&) noexcept;
  ChainDynamics& operator=(ChainDynamics&&) noexcept;

  int dof() const { return dof_; }
  const Eigen::Vector3d& gravity_vector() const { return gravity_; }

  using ConstRef = const Eigen::Ref<const Eigen::VectorXd>&;

  // τ = M q̈ + C q̇ + G.
  void inverse_dynamics(ConstRef q, ConstRef qd, ConstRef qdd, Eigen::Ref<Eigen::VectorXd> tau);
  // C(q, q̇) q̇ + G(q) (the bias: τ at q̈ = 0).
  void bias(ConstRef q, ConstRef qd, Eigen::Ref<Eigen::VectorXd> b);
  // Joint-space inertia matrix M(q), symmetric positive definite.
  void mass_matrix(ConstRef q, Eigen::Ref<Eigen::MatrixXd> m);
  // C(q, q̇) q̇, the Coriolis and centripetal torques.
  void coriolis(ConstRef q, ConstRef qd, Eigen::Ref<Eigen::VectorXd> c);
  // G(q).
  void gravity(ConstRef q, Eigen::Ref<Eigen::VectorXd> g);
  // dτ/dt along a trajectory through (q, q̇, q̈) with jerk q⃛ (see above).
  void inverse_dynamics_rate(ConstRef q, ConstRef qd, ConstRef qdd, ConstRef qddd,
                             Eigen::Ref<Eigen::VectorXd> tau_dot);
  // q̈ = (M(q) + diag(armature))⁻¹ (τ - C q̇ - G), by Cholesky. armature: the reflected rotor
  // inertia Jm/r² per joint (>= 0; zero for the bare arm).
  void forward_dynamics(ConstRef q, ConstRef qd, ConstRef tau, ConstRef armature, Eigen::Ref<Eigen::VectorXd> qdd);
  // The matrix forward_dynamics() last factorised, M(q) + diag(armature), and its factor.
  const Eigen::MatrixXd& last_inertia() const { return inertia_; }
  const Eigen::LLT<Eigen::MatrixXd>& last_factor() const { return llt_; }

 private:
  struct Solvers;
  // τ at (q + s q̇, q̇ + s q̈, q̈ + s q⃛) into tau_s_.
  void along(double s, ConstRef q, ConstRef qd, ConstRef qdd, ConstRef qddd);

  std::unique_ptr<Solvers> solvers_;
  int dof_ = 0;
  Eigen::Vector3d gravity_;
  Eigen::VectorXd tau_s_, plus1_, minus1_, plus2_, rhs_;
  Eigen::MatrixXd inertia_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

}  // namespace servoflow::chain
