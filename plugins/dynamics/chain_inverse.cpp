// dynamics.chain_inverse: the load torque a serial chain from a URDF puts on its motors,
// τ = M q̈ + C q̇ + G by recursive Newton–Euler (components/chain/chain_dynamics.hpp), and its
// rate dτ/dt along the trajectory, which the hybrid law's L·dτ/dt term needs. The chain's
// generalisation of dynamics.two_link_inverse, with the same ports and modes.
//   inputs:  reference      (JointState[n], rad: q_d, q̇_d, q̈_d)     mode desired
//            reference_rate (JointState[n], rad/s: its derivative; acceleration = jerk q⃛_d)
//            measured       (JointState[n], rad: q, q̇, q̈)            mode measured
//   output:  load_torque    (JointState[n], N*m: effort = τ, velocity = dτ/dt in N·m/s,
//                            position and acceleration 0)
// n is the chain's joint count (the robot file's URDF, base_link to tip_link). dτ/dt is the
// directional derivative of RNE along (q̇, q̈, q⃛), a fourth-order central difference exact in
// q̇ and q̈ (docs/chain.md); in measured mode the jerk is still the reference's. With
// friction: true, τ also holds the robot file's joint friction (what plant.chain applies). Before its
// inputs have data it publishes zeros; a non-finite result faults the run. step() never
// allocates.

#include <optional>
#include <string>
#include <vector>

#include "../common/chain_robot.hpp"
#include "../common/inverse_dynamics_ports.hpp"
#include "chain/chain_dynamics.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

enum class Mode { kDesired, kMeasured };

class ChainInverseBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    declare_chain_robot(s, &robot_file_);
    s.add_enum("mode", &mode_, {{"desired", Mode::kDesired}, {"measured", Mode::kMeasured}},
               "evaluate on the desired trajectory or on the measured state");
    s.add("gravity", &gravity_, "gravity in the URDF's base frame", "m/s^2").size(3).finite();
    s.add("friction", &friction_, "add the robot file's joint friction f(q̇) to τ, f'(q̇) q̈ to dτ/dt");
  }

  void configure(ConfigureContext& ctx) override {
    const ChainRobot robot = load_chain_robot(robot_file_);
    n_ = robot.model.dof();
    dynamics_.emplace(robot.model, Eigen::Vector3d(gravity_[0], gravity_[1], gravity_[2]));
    friction_of_.clear();
    for (const chain::JointDrive& d : robot.drives) friction_of_.push_back(d.friction);
    for (auto* v : {&q_, &qd_, &qdd_, &qddd_, &tau_, &tau_dot_}) *v = Eigen::VectorXd::Zero(n_);
    ports_.declare(ctx, n_, mode_ == Mode::kMeasured);
  }

  Status step(const StepContext&) override {
    const JointState* motion = ports_.motion();
    if (!motion) return Status::ok();
    const JointState& x = *motion;
    JointState& out = ports_.load_torque.value();
    q_ = x.position.head(n_);
    qd_ = x.velocity.head(n_);
    qdd_ = x.acceleration.head(n_);
    qddd_ = ports_.jerk().acceleration.head(n_);
    dynamics_->inverse_dynamics(q_, qd_, qdd_, tau_);
    dynamics_->inverse_dynamics_rate(q_, qd_, qdd_, qddd_, tau_dot_);
    if (friction_)
      for (int j = 0; j < n_; ++j) {
        const chain::JointFriction& f = friction_of_[static_cast<std::size_t>(j)];
        tau_(j) += f.torque(qd_(j));
        tau_dot_(j) += f.slope(qd_(j)) * qdd_(j);
      }
    out.effort.head(n_) = tau_;
    out.velocity.head(n_) = tau_dot_;
    return tau_.allFinite() && tau_dot_.allFinite() ? Status::ok() : Status::fault("non-finite load torque");
  }

 private:
  std::string robot_file_;
  Mode mode_ = Mode::kDesired;
  std::vector<double> gravity_{0.0, 0.0, -9.81};
  bool friction_ = false;
  std::vector<chain::JointFriction> friction_of_;  // per joint, chain order
  int n_ = 0;
  std::optional<chain::ChainDynamics> dynamics_;
  Eigen::VectorXd q_, qd_, qdd_, qddd_, tau_, tau_dot_;
  InverseDynamicsPorts ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ChainInverseBlock, "dynamics.chain_inverse",
                         "serial chain from a URDF: load torque tau (RNE) and dtau/dt, on the desired or measured motion")
