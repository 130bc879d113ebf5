#pragma once
// The ports of the joint-space inverse-dynamics blocks (dynamics.two_link_inverse,
// dynamics.chain_inverse), declared and read the same way: reference (mode desired) or measured
// (mode measured) gives q, q̇, q̈; reference_rate's acceleration is the jerk; load_torque carries
// τ in effort and dτ/dt in velocity. Included as "../common/inverse_dynamics_ports.hpp".

#include "servoflow/sdk/block.hpp"
#include "servoflow/sdk/messages.hpp"
#include "servoflow/sdk/ports.hpp"

namespace servoflow {

struct InverseDynamicsPorts {
  Input<JointState> reference;
  Input<JointState> reference_rate;
  Input<JointState> measured;
  Output<JointState> load_torque;
  bool measured_mode = false;

  void declare(ConfigureContext& ctx, int n, bool measured_mode_on) {
    measured_mode = measured_mode_on;
    ctx.input("reference", reference, n, "rad", "desired q, q̇, q̈ (mode desired)").optional(measured_mode);
    ctx.input("reference_rate", reference_rate, n, "rad/s", "derivative of the reference; its acceleration is the jerk");
    ctx.input("measured", measured, n, "rad", "measured q, q̇, q̈ (mode measured)").optional(!measured_mode);
    ctx.output("load_torque", load_torque, n, "N*m", "effort = τ (N·m), velocity = dτ/dt (N·m/s)");
  }

  // The motion to evaluate on, or nullptr (with τ and dτ/dt published as 0) before the inputs
  // have data. The jerk is reference_rate's acceleration.
  const JointState* motion() {
    const Input<JointState>& source = measured_mode ? measured : reference;
    if (source.has_data() && reference_rate.has_data()) return &source.get();
    load_torque.value().effort.setZero();
    load_torque.value().velocity.setZero();
    return nullptr;
  }
  const JointState& jerk() const { return reference_rate.get(); }
};

}  // namespace servoflow
