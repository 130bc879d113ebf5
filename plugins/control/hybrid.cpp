// control.hybrid: the two-link paper's hybrid computed-torque controller in state space
// (Eqs. 2, 8, 16, 21, 22), one third-order motor loop per channel, sharing one motor model.
//   inputs:  reference      (JointState[n], rad: x_d = θd, θ̇d, θ̈d)
//            reference_rate (JointState[n], rad/s: ẋ_d; its acceleration field is θ⃛d). Required
//                           by the variants with feedforward (hybrid, hybrid_measured,
//                           no_computed_torque)
//            measured       (JointState[n], rad: x = θ, θ̇, θ̈ measured or estimated)
//            load_torque    (JointState[n], N*m: effort = τ, velocity = dτ/dt in N·m/s, as
//                           dynamics.two_link_inverse publishes it). Required by the variants
//                           that cancel d (hybrid, hybrid_measured, no_feedforward)
//   output:  command        (ActuatorCommand[n], V), saturated at ±voltage_limit
// Gains: exactly one of `k` (with `k_units`), `poles` (pole placement of A − b kᵀ by Ackermann)
// or `lqr` (k = R⁻¹ bᵀ P, Eq. 4-5) may be given; with none, k = [100, 16, 0] (the paper's).
// poles and lqr design k acting on u, whatever k_units says (k_units only tells how to read an
// explicit k). hybrid and hybrid_measured run the same law: they differ in where the graph's
// dynamics node takes τ from, so the variant name here documents the experiment.
// The controller is stateless and continuous-time: run it fast (10-100 kHz) to approximate the
// paper's continuous control; at 1 kHz the zero-order hold and the sensor matter.
// configure() refuses bad gains or motor parameters; step() never allocates.

#include <cmath>
#include <complex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "../common/hybrid_law.hpp"
#include "../common/third_order_motor_params.hpp"
#include "control/hybrid_controller.hpp"
#include "control/lqr.hpp"
#include "control/pole_placement.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

std::string format_gains(const Eigen::Vector3d& k) {
  std::ostringstream s;
  s.precision(6);
  s << "[" << k(0) << ", " << k(1) << ", " << k(2) << "]";
  return s.str();
}

class HybridBlock : public Block {
 public:
  Role role() const override { return Role::controller; }

  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of joints (one motor loop each)").range(1, kMaxChannels);
    s.add("k", &k_, "state-feedback gains [k_θ, k_θ̇, k_θ̈]; empty = [100, 16, 0] unless poles or lqr is given")
        .size(3).finite().or_empty();
    declare_hybrid_law(s, &k_units_, &variant_,
                       "what an explicit k multiplies: u (rad/s³ per unit of state, the paper's pole table) "
                       "or volts (V/rad, V/(rad/s), V/(rad/s²), the paper's ablation runs)");
    s.add("poles", &poles_, "closed-loop poles of A - b kᵀ as [re, im] pairs (conjugates both listed); replaces k", "1/s")
        .size(3).columns(2).or_empty();
    s.add("lqr.q", &lqr_q_, "diagonal of Q for k = R⁻¹ bᵀ P (Eq. 4-5); replaces k").size(3).non_negative().or_empty();
    s.add("lqr.r", &lqr_r_, "R of the LQR design").positive();
    s.add("voltage_limit", &voltage_limit_, "command saturation, ±", "V").positive();
    declare_third_order_motor(s, "motor", motor_);
  }

  void configure(ConfigureContext& ctx) override {
    control::HybridControllerConfig c;
    c.motor = motor_;
    c.variant = variant_;
    c.voltage_limit = voltage_limit_;
    const motor::ThirdOrderMotor motor(motor_);
    c.k = design_gains(motor, c.k_units);
    controller_.emplace(c);
    ctx.log().info("gains on u " + format_gains(controller_->gains_input()) + ", in volts " +
                   format_gains(controller_->gains_volts()));
    const bool ff = controller_->uses_feedforward();
    const bool ct = controller_->uses_cancellation();
    ports_.declare(ctx, channels_, ff, ct);
  }

  Status step(const StepContext&) override {
    // One law for every channel: they share the motor.
    return ports_.step(channels_, [this](int) -> const control::HybridController& { return *controller_; });
  }

 private:
  // Exactly one of k, poles and lqr.q may be given; none gives the paper's k. poles and lqr
  // design k acting on u.
  Eigen::Vector3d design_gains(const motor::ThirdOrderMotor& motor, control::GainUnits& units) const {
    const int given = (!k_.empty() ? 1 : 0) + (!poles_.empty() ? 1 : 0) + (!lqr_q_.empty() ? 1 : 0);
    if (given > 1) throw ConfigError("give at most one of k, poles and lqr (they all set the gains)");
    if (!poles_.empty()) {
      std::vector<std::complex<double>> p;
      for (const auto& pair : poles_) p.emplace_back(pair[0], pair[1]);
      units = control::GainUnits::kInput;
      return control::place_poles(motor.a(), motor.b(), p);
    }
    if (!lqr_q_.empty()) {
      const Eigen::Vector3d q(lqr_q_[0], lqr_q_[1], lqr_q_[2]);
      units = control::GainUnits::kInput;
      const control::LqrResult r = control::lqr(motor.a(), motor.b(), Eigen::Matrix3d(q.asDiagonal()),
                                                Eigen::MatrixXd::Constant(1, 1, lqr_r_));
      return r.k.row(0).transpose();
    }
    units = k_units_;
    if (k_.empty()) return Eigen::Vector3d(100.0, 16.0, 0.0);
    return Eigen::Vector3d(k_[0], k_[1], k_[2]);
  }

  int channels_ = 2;
  std::vector<double> k_;
  control::GainUnits k_units_ = control::GainUnits::kInput;
  control::HybridVariant variant_ = control::HybridVariant::kHybrid;
  std::vector<std::vector<double>> poles_;
  std::vector<double> lqr_q_;
  double lqr_r_ = 1.0;
  double voltage_limit_ = 24.0;
  motor::ThirdOrderMotorParams motor_;
  std::optional<control::HybridController> controller_;
  HybridLawPorts ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::HybridBlock, "control.hybrid",
                         "hybrid computed-torque state-space control of third-order motors, with the paper's ablations")
