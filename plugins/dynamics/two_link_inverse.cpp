// dynamics.two_link_inverse: the load torque the two-link arm puts on its motors, τ = M q̈ + C q̇ + G
// (Eq. 18/22 of the two-link paper), and its rate dτ/dt, which the hybrid controller's L·dτ/dt
// term needs (Eq. 21).
//   inputs:  reference      (JointState[2], rad: q_d, q̇_d, q̈_d)     mode desired
//            reference_rate (JointState[2], rad/s: its derivative; acceleration = jerk q⃛_d)
//            measured       (JointState[2], rad: q, q̇, q̈)            mode measured
//   output:  load_torque    (JointState[2], N*m: effort = τ, velocity = dτ/dt in N·m/s,
//                            position and acceleration 0)
// mode desired evaluates the arm on the desired trajectory (the paper's off-line computed
// torque, Eq. 22); mode measured on the measured q, q̇, q̈ (the paper's "modified" law). No sensor
// gives the jerk, so dτ/dt always takes q⃛ from the reference; in measured mode that is the
// desired jerk, exact only while the arm tracks.
// Before its inputs have data it publishes zeros; a non-finite result faults the run.

#include <cmath>
#include <optional>
#include <string>

#include "../common/inverse_dynamics_ports.hpp"
#include "../common/two_link_arm_params.hpp"
#include "dynamics/two_link_arm.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

enum class Mode { kDesired, kMeasured };

class InverseDynamicsBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    arm_params_.declare(s);
    s.add_enum("mode", &mode_, {{"desired", Mode::kDesired}, {"measured", Mode::kMeasured}},
               "evaluate on the desired trajectory or on the measured state");
  }

  void configure(ConfigureContext& ctx) override {
    arm_.emplace(arm_params_.model);
    ports_.declare(ctx, kJoints, mode_ == Mode::kMeasured);
  }

  Status step(const StepContext&) override {
    const JointState* motion = ports_.motion();
    if (!motion) return Status::ok();
    const JointState& x = *motion;
    JointState& out = ports_.load_torque.value();
    const Eigen::Vector2d q = x.position.head<2>();
    const Eigen::Vector2d qd = x.velocity.head<2>();
    const Eigen::Vector2d qdd = x.acceleration.head<2>();
    const Eigen::Vector2d qddd = ports_.jerk().acceleration.head<2>();
    out.effort.head<2>() = arm_->inverse_dynamics(q, qd, qdd);
    out.velocity.head<2>() = arm_->inverse_dynamics_derivative(q, qd, qdd, qddd);
    return out.effort.allFinite() && out.velocity.allFinite() ? Status::ok()
                                                             : Status::fault("non-finite load torque");
  }

 private:
  static constexpr int kJoints = 2;
  TwoLinkArmParams arm_params_;
  Mode mode_ = Mode::kDesired;
  std::optional<dynamics::TwoLinkArm> arm_;
  InverseDynamicsPorts ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::InverseDynamicsBlock, "dynamics.two_link_inverse",
                         "two-link arm load torque tau = M qdd + C qd + G and dtau/dt, on the desired or measured motion")
