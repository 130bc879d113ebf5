#pragma once

#include <chain/chain_dynamics.hpp>
#include <chain/chain_model.hpp>
#include <chain/robot_description.hpp>

#include <Eigen/Core>

#include <vector>

namespace servoflow::chain {

struct ChainPlantConfig {
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // m/s², base frame
  double step = 1e-5;        // s, default RK4 step
  bool joint_limits = true;  // stop the joints at the URDF position limits
};

// Joint (= load-side motor) positions and speeds, and armature currents; one entry per joint.
struct ChainPlantState {
  Eigen::VectorXd q, qd, i;  // rad (m), rad/s (m/s), A
};

// What follows from the state alone (no feedthrough from the voltage).
struct ChainPlantOutputs {
  Eigen::VectorXd qdd;  // joint acceleration
  Eigen::VectorXd tau;  // torque the gear delivers to the joint: M q̈ + C q̇ + G + friction
};

// A serial chain driven by one geared PM DC motor per joint (the two-link paper's plant,
// generalised), integrated together so there is no algebraic loop:
//   (M(q) + diag(Jm/r²)) q̈ = (Km/r) i - (Bm/r²) q̇ - C(q, q̇) q̇ - G(q) - f(q̇)
//   L di/dt = v - R i - (Kb/r) q̇
// with the joint friction f = viscous q̇ + coulomb tanh(q̇ / coulomb_velocity) of the robot file.
// Classical RK4 at a fixed step with the voltages held; after each step a joint beyond a URDF
// position limit is put back on it and its speed into the limit is removed (an inelastic stop;
// the motor current is not touched). Construction allocates (make_state()/make_outputs() too);
// step(), derivative(), outputs() and the rest never allocate. Not thread-safe.
class ChainPlant {
 public:
  using State = ChainPlantState;
  using Outputs = ChainPlantOutputs;
  using ConstRef = const Eigen::Ref<const Eigen::VectorXd>&;

  // drives: one per joint in chain order, as match_drives() returns them.
  ChainPlant(const ChainModel& model, const std::vector<JointDrive>& drives, const ChainPlantConfig& config);

  int dof() const { return dof_; }
  const ChainPlantConfig& config() const { return config_; }
  double step_size() const { return config_.step; }
  ChainDynamics& dynamics() { return dynamics_; }
  const Eigen::VectorXd& rotor_inertia() const { return rotor_inertia_; }  // Jm/r², kg·m²

  State make_state() const;
  Outputs make_outputs() const;

  void outputs(const State& s, Outputs& out);
  // ds/dt under voltages v (V); optionally also the outputs.
  void derivative(const State& s, ConstRef v, State& ds, Outputs* out = nullptr);
  // dτ/dt of the joint torque under v (the current's rate drives the torque's), and optionally
  // the jerk: (M + diag(Jm/r²)) q⃛ = (Km/r) di/dt - (Bm/r²) q̈ - f'(q̇) q̈ - h, τ̇ = M q⃛ + h +
  // f'(q̇) q̈, with h = d/dt(M q̈ + C q̇ + G) at q⃛ = 0.
  void load_torque_rate(const State& s, ConstRef v, Eigen::Ref<Eigen::VectorXd> tau_dot,
                        Eigen::VectorXd* jerk = nullptr);
  // One RK4 step of length h with v held, then the joint stops. Returns true if a joint was
  // stopped at a limit.
  bool step(State& s, ConstRef v, double h);
  bool step(State& s, ConstRef v) { return step(s, v, config_.step); }

  // The joint motion (q, q̇, q̈) with the currents that produce exactly q̈, and the arm held still
  // at q (currents balancing gravity and nothing else).
  void consistent_state(ConstRef q, ConstRef qd, ConstRef qdd, State& s);
  void rest_state(ConstRef q, State& s);

  // Joint friction torque f(q̇).
  void friction(ConstRef qd, Eigen::Ref<Eigen::VectorXd> f) const;

 private:
  void motor_torque(const State& s, Eigen::VectorXd& out) const;  // (Km/r) i - (Bm/r²) q̇ - f(q̇)
  static void axpy(const State& s, double h, const State& ds, State& out);
  bool apply_limits(State& s) const;

  ChainPlantConfig config_;
  int dof_ = 0;
  ChainDynamics dynamics_;
  std::vector<JointDrive> drives_;
  Eigen::VectorXd rotor_inertia_, rotor_damping_, torque_constant_, back_emf_, resistance_, inductance_;
  Eigen::VectorXd lower_, upper_;  // ±inf where a joint has no limit (or limits are off)
  // Workspace.
  State k1_, k2_, k3_, k4_, stage_, ds_;
  Outputs o_;
  Eigen::VectorXd torque_, zero_, h_, rhs_, jerk_, slope_;
};

}  // namespace servoflow::chain
