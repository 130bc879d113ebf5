// plant.chain: a serial chain from a URDF driven by one geared PM DC motor per joint (the
// two-link paper's plant for N joints, components/chain/chain_plant.hpp): rigid-body dynamics
// with the reflected rotor inertia and damping, the third-order motor, viscous and regularised
// Coulomb joint friction, and the URDF's position limits as inelastic stops; all from the robot
// file (motors, encoders, friction) and its URDF. The chain's generalisation of plant.two_link,
// with the same ports and parameters.
//   input:   voltage     (ActuatorCommand[n], V): armature voltages, held between ticks
//   outputs: truth       (JointState[n], rad: q, q̇, q̈; effort = τ the joint takes from its gear,
//                        M q̈ + C q̇ + G + friction, N·m)
//            sensors     (SensorFrame[n]: load-side encoder counts of each drive's counts_per_rev)
//            load_torque (JointState[n], N*m: effort = τ, velocity = dτ/dt in N·m/s under the
//                        voltage held up to this tick), the layout dynamics.chain_inverse publishes
// No direct feedthrough: each tick it first integrates the voltage it held since the last tick
// (classical RK4, a whole number of equal steps no longer than integration_step), then publishes
// the state at this tick. Initial state: `rest` holds the arm still at initial_position (currents
// balancing gravity and nothing else); `state` starts at initial_position/velocity/acceleration
// with the currents that give that acceleration. How many RK4 steps ended on a joint stop is
// logged when the run ends. step() never allocates.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "../common/chain_robot.hpp"
#include "chain/chain_plant.hpp"
#include "estimation/encoder.hpp"
#include "motor/third_order_motor.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

enum class Initial { kRest, kState };

class ChainPlantBlock : public Block {
 public:
  Role role() const override { return Role::plant; }
  bool direct_feedthrough() const override { return false; }
  void declare_params(ParamSchema& s) override;
  void configure(ConfigureContext& ctx) override;
  void activate() override;
  Status step(const StepContext& ctx) override;
  void deactivate() override;

 private:
  Eigen::VectorXd joint_vector(const std::vector<double>& v, const char* key) const;
  void publish();

  std::string robot_file_;
  chain::ChainPlantConfig config_;
  std::vector<double> gravity_{0.0, 0.0, -9.81};
  Initial initial_ = Initial::kRest;
  std::vector<double> initial_position_, initial_velocity_, initial_acceleration_;
  int n_ = 0;
  int substeps_ = 1;
  std::optional<chain::ChainPlant> plant_;
  std::vector<estimation::Encoder> encoders_;
  Eigen::VectorXd back_emf_, resistance_;  // load-side Kb/r and R per joint
  chain::ChainPlantState x0_, x_;
  chain::ChainPlantOutputs o_;
  Eigen::VectorXd held_, tau_dot_;  // voltage applied over the last interval, V
  std::int64_t stops_ = 0;          // RK4 steps that ended on a joint limit
  Logger* log_ = nullptr;
  Input<ActuatorCommand> voltage_;
  Output<JointState> truth_;
  Output<SensorFrame> sensors_;
  Output<JointState> load_torque_;
};

void ChainPlantBlock::declare_params(ParamSchema& s) {
  declare_chain_robot(s, &robot_file_);
  s.add("gravity", &gravity_, "gravity in the URDF's base frame", "m/s^2").size(3).finite();
  s.add("integration_step", &config_.step, "largest RK4 step", "s").positive().finite();
  s.add("joint_limits", &config_.joint_limits, "stop the joints at the URDF's position limits");
  s.add_enum("initial", &initial_, {{"rest", Initial::kRest}, {"state", Initial::kState}},
             "rest: held still at initial_position; state: at initial_position/velocity/acceleration");
  s.add("initial_position", &initial_position_, "joint positions at t = 0, chain order (empty: all 0)", "rad").finite();
  s.add("initial_velocity", &initial_velocity_, "joint speeds at t = 0 (initial: state; empty: all 0)", "rad/s").finite();
  s.add("initial_acceleration", &initial_acceleration_,
        "joint accelerations at t = 0 (initial: state; empty: all 0)", "rad/s^2")
      .finite();
}

Eigen::VectorXd ChainPlantBlock::joint_vector(const std::vector<double>& v, const char* key) const {
  if (v.empty()) return Eigen::VectorXd::Zero(n_);
  if (static_cast<int>(v.size()) != n_)
    throw ConfigError(std::string(key) + ": " + std::to_string(v.size()) + " values for a chain of " +
                      std::to_string(n_) + " joints (" + robot_file_ + ")");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n_);
}

void ChainPlantBlock::configure(ConfigureContext& ctx) {
  const ChainRobot robot = load_chain_robot(robot_file_);
  n_ = robot.model.dof();
  config_.gravity = Eigen::Vector3d(gravity_[0], gravity_[1], gravity_[2]);
  const Eigen::VectorXd q0 = joint_vector(initial_position_, "initial_position");
  const Eigen::VectorXd qd0 = joint_vector(initial_velocity_, "initial_velocity");
  const Eigen::VectorXd qdd0 = joint_vector(initial_acceleration_, "initial_acceleration");
  if (initial_ == Initial::kRest && (qd0.norm() != 0.0 || qdd0.norm() != 0.0))
    throw ConfigError("initial_velocity and initial_acceleration need initial: state (rest starts still)");
  for (int j = 0; j < n_; ++j) {
    const chain::ChainJoint& cj = robot.model.joints()[static_cast<std::size_t>(j)];
    if (config_.joint_limits && cj.has_position_limits && (q0(j) < cj.lower || q0(j) > cj.upper))
      throw ConfigError("initial_position: joint '" + cj.name + "' at " + std::to_string(q0(j)) +
                        " is outside its URDF limits [" + std::to_string(cj.lower) + ", " + std::to_string(cj.upper) +
                        "]");
  }
  plant_.emplace(robot.model, robot.drives, config_);
  encoders_.clear();
  back_emf_.resize(n_);
  resistance_.resize(n_);
  for (int j = 0; j < n_; ++j) {
    const chain::JointDrive& d = robot.drives[static_cast<std::size_t>(j)];
    encoders_.emplace_back(estimation::EncoderConfig{d.counts_per_rev, false});
    back_emf_(j) = motor::ThirdOrderMotor(d.motor).load_back_emf_constant();
    resistance_(j) = d.motor.R;
  }
  x0_ = plant_->make_state();
  if (initial_ == Initial::kRest) plant_->rest_state(q0, x0_);
  else plant_->consistent_state(q0, qd0, qdd0, x0_);
  if (!(x0_.q.allFinite() && x0_.qd.allFinite() && x0_.i.allFinite())) throw ConfigError("initial state is not finite");
  x_ = x0_;
  o_ = plant_->make_outputs();
  held_ = Eigen::VectorXd::Zero(n_);
  tau_dot_ = Eigen::VectorXd::Zero(n_);
  substeps_ = std::max(1, static_cast<int>(std::ceil(ctx.period() / config_.step - 1e-9)));
  ctx.input("voltage", voltage_, n_, "V", "armature voltages");
  ctx.output("truth", truth_, n_, "rad", "true q, q̇, q̈; effort = load torque τ (N·m)");
  ctx.output("sensors", sensors_, n_, "1", "load-side encoder counts");
  ctx.output("load_torque", load_torque_, n_, "N*m", "true effort = τ, velocity = dτ/dt (N·m/s)");
}

void ChainPlantBlock::activate() {
  x_ = x0_;
  stops_ = 0;
  // Before any command the held voltage is the one that keeps the currents steady (di/dt = 0),
  // so the first published dτ/dt describes the initial state rather than a switch-on transient.
  held_ = resistance_.cwiseProduct(x_.i) + back_emf_.cwiseProduct(x_.qd);
}

Status ChainPlantBlock::step(const StepContext& ctx) {
  log_ = ctx.log;
  if (ctx.tick > 0) {
    if (voltage_.has_data()) held_ = voltage_.get().value.head(n_);
    const double h = ctx.dt / substeps_;
    for (int i = 0; i < substeps_; ++i) stops_ += plant_->step(x_, held_, h) ? 1 : 0;
  }
  publish();
  return x_.q.allFinite() && x_.qd.allFinite() && x_.i.allFinite() ? Status::ok() : Status::fault("arm state is not finite");
}

void ChainPlantBlock::deactivate() {
  if (stops_ > 0 && log_)
    log_->warn(std::to_string(stops_) + " RK4 steps ended with a joint on its URDF position limit");
}

void ChainPlantBlock::publish() {
  plant_->outputs(x_, o_);
  plant_->load_torque_rate(x_, held_, tau_dot_);
  JointState& s = truth_.value();
  s.position.head(n_) = x_.q;
  s.velocity.head(n_) = x_.qd;
  s.acceleration.head(n_) = o_.qdd;
  s.effort.head(n_) = o_.tau;
  JointState& lt = load_torque_.value();
  lt.effort.head(n_) = o_.tau;
  lt.velocity.head(n_) = tau_dot_;
  SensorFrame& f = sensors_.value();
  for (int j = 0; j < n_; ++j)
    f.encoder_counts[j] = static_cast<std::int32_t>(encoders_[static_cast<std::size_t>(j)].quantise(x_.q(j)));
}

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ChainPlantBlock, "plant.chain",
                         "serial chain from a URDF with one third-order DC motor per joint, RK4; state, encoder counts, load torque")
