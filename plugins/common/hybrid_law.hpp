#pragma once
// What control.hybrid and control.hybrid_chain share: the law's variant and gain-unit choices,
// its ports and how one joint's controller input is read from them, so both blocks give the same
// voltages for the same motor. Included as "../common/hybrid_law.hpp".

#include <cmath>
#include <string>

#include "control/hybrid_controller.hpp"
#include "servoflow/sdk/block.hpp"
#include "servoflow/sdk/messages.hpp"
#include "servoflow/sdk/ports.hpp"

namespace servoflow {

inline void declare_hybrid_law(ParamSchema& s, control::GainUnits* k_units, control::HybridVariant* variant,
                               const char* k_units_description) {
  s.add_enum("k_units", k_units, {{"u", control::GainUnits::kInput}, {"volts", control::GainUnits::kVolts}},
             k_units_description);
  s.add_enum("variant", variant,
             {{"hybrid", control::HybridVariant::kHybrid},
              {"hybrid_measured", control::HybridVariant::kHybridMeasured},
              {"no_computed_torque", control::HybridVariant::kNoComputedTorque},
              {"no_feedforward", control::HybridVariant::kNoFeedforward},
              {"state_feedback_only", control::HybridVariant::kStateFeedbackOnly}},
             "terms of the law: the paper's ablation (Figs. 4-11)");
}

// Joint i's input: x and x_d from measured and reference, ẋ_d from reference_rate and τ, τ̇ from
// load_torque when those have data (else zero: the variants that do not use them).
inline control::HybridControllerInput hybrid_input(const JointState& reference, const JointState& measured,
                                                   const Input<JointState>& reference_rate,
                                                   const Input<JointState>& load_torque, int i) {
  control::HybridControllerInput in;
  in.x = Eigen::Vector3d(measured.position[i], measured.velocity[i], measured.acceleration[i]);
  in.x_d = Eigen::Vector3d(reference.position[i], reference.velocity[i], reference.acceleration[i]);
  if (reference_rate.has_data()) {
    const JointState& d = reference_rate.get();
    in.x_d_dot = Eigen::Vector3d(d.position[i], d.velocity[i], d.acceleration[i]);
  }
  if (load_torque.has_data()) {
    in.tau = load_torque.get().effort[i];
    in.tau_dot = load_torque.get().velocity[i];
  }
  return in;
}

// The law's ports: reference, reference_rate (needed with feedforward), measured, load_torque
// (needed with the cancellation) in, command out, n channels each.
struct HybridLawPorts {
  Input<JointState> reference;
  Input<JointState> reference_rate;
  Input<JointState> measured;
  Input<JointState> load_torque;
  Output<ActuatorCommand> command;

  void declare(ConfigureContext& ctx, int n, bool feedforward, bool cancellation) {
    ctx.input("reference", reference, n, "rad", "desired θ, θ̇, θ̈");
    ctx.input("reference_rate", reference_rate, n, "rad/s", "derivative of the reference; acceleration = θ⃛d")
        .optional(!feedforward);
    ctx.input("measured", measured, n, "rad", "measured or estimated θ, θ̇, θ̈");
    ctx.input("load_torque", load_torque, n, "N*m", "effort = τ, velocity = dτ/dt (N·m/s)").optional(!cancellation);
    ctx.output("command", command, n, "V", "motor voltage, saturated at ±voltage_limit");
  }

  // One tick: channel i's controller is controller_of(i). Zero commands before reference and
  // measured have data; a fault on a non-finite command.
  template <class ControllerOf> Status step(int n, const ControllerOf& controller_of) {
    ActuatorCommand& out = command.value();
    if (!reference.has_data() || !measured.has_data()) {
      out.value.setZero();
      return Status::ok();
    }
    const JointState& r = reference.get();
    const JointState& m = measured.get();
    bool finite = true;
    for (int i = 0; i < n; ++i) {
      control::HybridControllerOutput o;
      controller_of(i).step(hybrid_input(r, m, reference_rate, load_torque, i), o);
      out.value[i] = o.volts;
      finite = finite && std::isfinite(o.volts);
    }
    return finite ? Status::ok() : Status::fault("non-finite hybrid controller input");
  }
};

}  // namespace servoflow
