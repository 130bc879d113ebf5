#pragma once

#include <control/hybrid_controller.hpp>
#include <motor/third_order_motor.hpp>

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <vector>

namespace servoflow::control {

// The hybrid computed-torque law for N joints, each with its own motor and gains.
struct HybridChainControllerConfig {
  std::vector<motor::ThirdOrderMotorParams> motors;  // one per joint
  std::vector<Eigen::Vector3d> k;                    // one per joint, [k_θ, k_θ̇, k_θ̈]
  GainUnits k_units = GainUnits::kInput;
  HybridVariant variant = HybridVariant::kHybrid;
  double voltage_limit = 24.0;  // V, > 0, every joint
};

// One sample of everything the law needs, one row per joint. Allocate with
// HybridChainController::make_input() (sizes fixed at construction).
struct HybridChainInput {
  Eigen::MatrixX3d x;       // measured (θ, θ̇, θ̈), load side
  Eigen::MatrixX3d x_d;     // desired (θd, θ̇d, θ̈d)
  Eigen::VectorXd jerk_d;   // θ⃛d
  Eigen::VectorXd tau;      // load torque for the cancellation, N·m (Eq. 22, or measured)
  Eigen::VectorXd tau_dot;  // its time derivative, N·m/s
};

struct HybridChainOutput {
  Eigen::VectorXd volts;              // saturated commands, V
  Eigen::VectorXd volts_unsaturated;  // feedback + feedforward + cancellation, V
  Eigen::VectorXd feedback;
  Eigen::VectorXd feedforward;
  Eigen::VectorXd cancellation;
  int saturated = 0;  // how many joints are at ±voltage_limit
};

// HybridController's per-joint law (see hybrid_controller.hpp: Eqs. 2, 8, 16, 21, 22 of the
// two-link paper) applied to every joint of a chain: joint j runs exactly the scalar law with its
// own motor's A, u-per-volt gain and disturbance, so a chain of two Table I joints gives the
// two-link controller's voltages bit for bit. The coupling between joints enters only through
// τ, τ̇, which the caller computes from the whole arm (RNE on the desired or measured motion).
// The constructor validates (std::invalid_argument); step() is const, never allocates and never
// throws.
class HybridChainController {
 public:
  explicit HybridChainController(const HybridChainControllerConfig& config) : config_(config) {
    const std::size_t n = config.motors.size();
    if (n == 0) throw std::invalid_argument("HybridChainController: no joints (motors is empty)");
    if (config.k.size() != n)
      throw std::invalid_argument("HybridChainController: " + std::to_string(config.k.size()) + " gain vectors for " +
                                  std::to_string(n) + " joints");
    joints_.reserve(n);
    for (std::size_t j = 0; j < n; ++j) {
      HybridControllerConfig c;
      c.motor = config.motors[j];
      c.k = config.k[j];
      c.k_units = config.k_units;
      c.variant = config.variant;
      c.voltage_limit = config.voltage_limit;
      try {
        joints_.emplace_back(c);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("joint " + std::to_string(j) + ": " + e.what());
      }
    }
  }

  int dof() const { return static_cast<int>(joints_.size()); }
  const HybridChainControllerConfig& config() const { return config_; }
  const HybridController& joint(int j) const { return joints_[static_cast<std::size_t>(j)]; }
  bool uses_feedforward() const { return joints_.front().uses_feedforward(); }
  bool uses_cancellation() const { return joints_.front().uses_cancellation(); }

  HybridChainInput make_input() const {
    const int n = dof();
    return HybridChainInput{Eigen::MatrixX3d::Zero(n, 3), Eigen::MatrixX3d::Zero(n, 3), Eigen::VectorXd::Zero(n),
                            Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  }
  HybridChainOutput make_output() const {
    const int n = dof();
    const Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    return HybridChainOutput{z, z, z, z, z, 0};
  }

  void step(const HybridChainInput& in, HybridChainOutput& out) const noexcept {
    out.saturated = 0;
    for (int j = 0; j < dof(); ++j) {
      HybridControllerInput ji;
      ji.x = in.x.row(j).transpose();
      ji.x_d = in.x_d.row(j).transpose();
      ji.x_d_dot = Eigen::Vector3d(in.x_d(j, 1), in.x_d(j, 2), in.jerk_d(j));
      ji.tau = in.tau(j);
      ji.tau_dot = in.tau_dot(j);
      HybridControllerOutput jo;
      joints_[static_cast<std::size_t>(j)].step(ji, jo);
      out.volts(j) = jo.volts;
      out.volts_unsaturated(j) = jo.volts_unsaturated;
      out.feedback(j) = jo.feedback;
      out.feedforward(j) = jo.feedforward;
      out.cancellation(j) = jo.cancellation;
      out.saturated += jo.saturated ? 1 : 0;
    }
  }

 private:
  HybridChainControllerConfig config_;
  std::vector<HybridController> joints_;
};

}  // namespace servoflow::control
