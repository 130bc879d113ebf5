// control.hybrid_chain: the two-link paper's hybrid computed-torque law (Eqs. 2, 8, 16, 21, 22)
// for every joint of a serial chain, each joint with its own motor from the robot file
// (components/control/hybrid_chain_controller.hpp). The ports, the variants and the reading of
// the inputs are control.hybrid's, so the two give the same voltages on the same motor:
//   inputs:  reference      (JointState[n], rad: x_d = θd, θ̇d, θ̈d)
//            reference_rate (JointState[n], rad/s: ẋ_d; its acceleration field is θ⃛d). Required
//                           by the variants with feedforward
//            measured       (JointState[n], rad: x = θ, θ̇, θ̈ measured or estimated)
//            load_torque    (JointState[n], N*m: effort = τ, velocity = dτ/dt, as
//                           dynamics.chain_inverse publishes it). Required by the variants that
//                           cancel d
//   output:  command        (ActuatorCommand[n], V), saturated at ±voltage_limit
// n is the chain's joint count. Gains: `k` for every joint, or `gains` with one row per joint
// (chain order); k_units says what they multiply. voltage_limit 0 takes the robot file's supply.
// The law couples the joints only through τ and dτ/dt. configure() refuses bad gains or motors;
// step() never allocates.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../common/chain_robot.hpp"
#include "../common/hybrid_law.hpp"
#include "control/hybrid_chain_controller.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class HybridChainBlock : public Block {
 public:
  Role role() const override { return Role::controller; }

  void declare_params(ParamSchema& s) override {
    declare_chain_robot(s, &robot_file_);
    s.add("k", &k_, "state-feedback gains [k_θ, k_θ̇, k_θ̈] of every joint").size(3).finite();
    s.add("gains", &gains_, "one [k_θ, k_θ̇, k_θ̈] row per joint in chain order; replaces k").columns(3).finite();
    declare_hybrid_law(s, &k_units_, &variant_,
                       "what the gains multiply: u (rad/s³ per unit of state) or volts (V/rad, V/(rad/s), V/(rad/s²))");
    s.add("voltage_limit", &voltage_limit_, "command saturation, ±; 0 = the robot file's supply.voltage_limit", "V")
        .non_negative()
        .finite();
  }

  void configure(ConfigureContext& ctx) override {
    const ChainRobot robot = load_chain_robot(robot_file_);
    n_ = robot.model.dof();
    if (!gains_.empty() && static_cast<int>(gains_.size()) != n_)
      throw ConfigError("gains: " + std::to_string(gains_.size()) + " rows for a chain of " + std::to_string(n_) +
                        " joints (" + joint_list(robot.model) + ")");
    control::HybridChainControllerConfig c;
    for (int j = 0; j < n_; ++j) {
      c.motors.push_back(robot.drives[static_cast<std::size_t>(j)].motor);
      const std::vector<double>& k = gains_.empty() ? k_ : gains_[static_cast<std::size_t>(j)];
      c.k.emplace_back(k[0], k[1], k[2]);
    }
    c.k_units = k_units_;
    c.variant = variant_;
    c.voltage_limit = voltage_limit_ > 0.0 ? voltage_limit_ : robot.voltage_limit;
    controller_.emplace(c);
    const bool ff = controller_->uses_feedforward();
    const bool ct = controller_->uses_cancellation();
    ports_.declare(ctx, n_, ff, ct);
  }

  Status step(const StepContext&) override {
    // Joint by joint as control.hybrid reads its channels (ẋ_d from reference_rate), so a chain
    // of the two-link motors gives that block's voltages exactly.
    return ports_.step(n_, [this](int i) -> const control::HybridController& { return controller_->joint(i); });
  }

 private:
  std::string robot_file_;
  std::vector<double> k_{100.0, 16.0, 0.0};
  std::vector<std::vector<double>> gains_;
  control::GainUnits k_units_ = control::GainUnits::kInput;
  control::HybridVariant variant_ = control::HybridVariant::kHybrid;
  double voltage_limit_ = 0.0;
  int n_ = 0;
  std::optional<control::HybridChainController> controller_;
  HybridLawPorts ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::HybridChainBlock, "control.hybrid_chain",
                         "hybrid computed-torque control of every joint of a URDF chain, one third-order motor each")
