#pragma once

#include <motor/third_order_motor.hpp>

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::control {

// Which terms of the hybrid computed-torque law are active (the paper's ablation, Figs. 4-11).
enum class HybridVariant {
  kHybrid,            // feedback + feedforward + cancellation of d from the desired trajectory
  kHybridMeasured,    // same law; the caller passes τ, τ̇ computed from measured q, q̇, q̈
  kNoComputedTorque,  // feedback + feedforward, d not cancelled
  kNoFeedforward,     // feedback + cancellation, no (sI - A) x_d path
  kStateFeedbackOnly  // feedback on the tracking error only
};

// What the gain vector k multiplies. kInput: k acts on u (rad/s³ per unit of state), as in the
// paper's pole table (k = [100, 16, 0] gives eig(A - b kᵀ) = -0.0199, -54.99 ± 44.61j).
// kVolts: k acts on volts (V/rad, V/(rad/s), V/(rad/s²)), the reading that reproduces the
// paper's ablation results; it equals kInput with k scaled by the motor's u-per-volt gain.
enum class GainUnits { kInput, kVolts };

struct HybridControllerConfig {
  motor::ThirdOrderMotorParams motor;  // Table I by default
  Eigen::Vector3d k = Eigen::Vector3d(100.0, 16.0, 0.0);
  GainUnits k_units = GainUnits::kInput;
  HybridVariant variant = HybridVariant::kHybrid;
  double voltage_limit = 24.0;  // V, > 0; +infinity disables saturation
};

struct HybridControllerInput {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();        // measured (θ, θ̇, θ̈), load side
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero();      // desired (θd, θ̇d, θ̈d)
  Eigen::Vector3d x_d_dot = Eigen::Vector3d::Zero();  // (θ̇d, θ̈d, θ⃛d); only θ⃛d is used
  double tau = 0.0;      // load torque for the cancellation, N·m
  double tau_dot = 0.0;  // its time derivative, N·m/s
};

struct HybridControllerOutput {
  double volts = 0.0;              // saturated command, V
  double volts_unsaturated = 0.0;  // sum of the three terms below, V
  bool saturated = false;          // |volts_unsaturated| > voltage_limit
  double feedback = 0.0;           // kᵀ (x_d - x) expressed in volts
  double feedforward = 0.0;        // (θ⃛d - a3ᵀ x_d) / ugain, V (0 when disabled)
  double cancellation = 0.0;       // -d3(τ, τ̇) / ugain = r(Rτ + Lτ̇)/Km, V (0 when disabled)
};

// Hybrid computed-torque controller in state space for one joint's third-order motor
// (Eqs. 2, 8, 16, 22 of Fateh & Izadbakhsh). With b = e3 and a3ᵀ the third row of A,
// Eq. (16) b u_d = ẋ_d - (A - b kᵀ) x_d - d can only be met in its third row (the first two
// hold identically for a consistent trajectory, θ̇d and θ̈d being x_d's own derivatives), so
//   u_d = θ⃛d - (a3 - k)ᵀ x_d - d3,   and Eq. (2)  u = -kᵀ x + u_d  becomes
//   u   = kᵀ (x_d - x)  +  [θ⃛d - a3ᵀ x_d]  +  [-d3(τ, τ̇)]
//         feedback          feedforward        computed-torque cancellation
// with d3 = -r²(Rτ + Lτ̇)/(Jm L) (Eq. 21), and the motor voltage is v = u / ugain,
// ugain = r Km/(Jm L). Substituting into ẋ = A x + b u + d gives ė = (A - b kᵀ) e exactly when
// τ, τ̇ are the true load torque and its derivative, so x(0) = x_d(0) gives zero error.
// The variants compute, in volts (k_v = k if k_units is kVolts, k/ugain if kInput):
//   kHybrid, kHybridMeasured: v = k_vᵀ(x_d - x) + (θ⃛d - a3ᵀ x_d)/ugain + r(Rτ + Lτ̇)/Km
//       (identical here; they differ in the τ, τ̇ the caller passes: Eq. 22 on the desired
//        trajectory, or the dynamics evaluated at the measured q, q̇, q̈)
//   kNoComputedTorque:  v = k_vᵀ(x_d - x) + (θ⃛d - a3ᵀ x_d)/ugain          (τ, τ̇ ignored)
//   kNoFeedforward:     v = k_vᵀ(x_d - x) + r(Rτ + Lτ̇)/Km                  (ẋ_d ignored)
//   kStateFeedbackOnly: v = k_vᵀ(x_d - x)
// and then volts = clamp(v, ±voltage_limit). The controller is continuous-time and stateless.
// The constructor validates and may throw std::invalid_argument; step() is const, never
// allocates and never throws (non-finite inputs give non-finite outputs).
class HybridController {
 public:
  explicit HybridController(const HybridControllerConfig& config)
      : config_(config), motor_(config.motor) {
    if (!config.k.allFinite()) {
      throw std::invalid_argument("HybridController: the gains k must be finite");
    }
    if (!(config.voltage_limit > 0.0)) {
      throw std::invalid_argument("HybridController: voltage_limit must be > 0 (V), got " +
                                  std::to_string(config.voltage_limit));
    }
    a3_ = motor_.a().row(2).transpose();
    k_volts_ = config.k_units == GainUnits::kVolts ? config.k : config.k / motor_.input_gain();
    const HybridVariant v = config.variant;
    use_feedforward_ = v == HybridVariant::kHybrid || v == HybridVariant::kHybridMeasured ||
                       v == HybridVariant::kNoComputedTorque;
    use_cancellation_ = v == HybridVariant::kHybrid || v == HybridVariant::kHybridMeasured ||
                        v == HybridVariant::kNoFeedforward;
  }

  const HybridControllerConfig& config() const { return config_; }
  const motor::ThirdOrderMotor& motor() const { return motor_; }
  // Gains in volts per unit of state, whatever k_units was.
  const Eigen::Vector3d& gains_volts() const { return k_volts_; }
  // Gains acting on u, i.e. the k of A - b kᵀ.
  Eigen::Vector3d gains_input() const { return k_volts_ * motor_.input_gain(); }
  // A - b kᵀ with k on u: the tracking-error dynamics of the full hybrid law.
  Eigen::Matrix3d closed_loop_matrix() const {
    return motor_.a() - motor_.b() * gains_input().transpose();
  }
  bool uses_feedforward() const { return use_feedforward_; }
  bool uses_cancellation() const { return use_cancellation_; }

  void step(const HybridControllerInput& in, HybridControllerOutput& out) const noexcept {
    out.feedback = k_volts_.dot(in.x_d - in.x);
    out.feedforward =
        use_feedforward_ ? motor_.input_to_volts(in.x_d_dot(2) - a3_.dot(in.x_d)) : 0.0;
    out.cancellation =
        use_cancellation_ ? motor_.input_to_volts(-motor_.disturbance3(in.tau, in.tau_dot)) : 0.0;
    out.volts_unsaturated = out.feedback + out.feedforward + out.cancellation;
    const double lim = config_.voltage_limit;
    out.saturated = std::abs(out.volts_unsaturated) > lim;
    out.volts = out.volts_unsaturated > lim ? lim
                : out.volts_unsaturated < -lim ? -lim
                                               : out.volts_unsaturated;
  }

  HybridControllerOutput compute(const HybridControllerInput& in) const noexcept {
    HybridControllerOutput out;
    step(in, out);
    return out;
  }

 private:
  HybridControllerConfig config_;
  motor::ThirdOrderMotor motor_;
  Eigen::Vector3d a3_;
  Eigen::Vector3d k_volts_;
  bool use_feedforward_ = true;
  bool use_cancellation_ = true;
};

}  // namespace servoflow::control
