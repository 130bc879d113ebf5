// kinematics.chain_fk: joint motion -> tool motion of a serial chain from a URDF (the robot
// file's base_link to tip_link), components/chain/chain_kinematics.hpp.
//   input:  joints (JointState[n], rad: q, q̇, q̈; effort ignored)
//   output: pose   (TaskState[6], m,rad: pose (x, y, z, ψ, θ, φ) with R = Rz(φ) Ry(θ) Rx(ψ) of the
//                  tip in the base frame; twist = its time derivative (ẋ, ẏ, ż, ψ̇, θ̇, φ̇);
//                  acceleration = the second derivative)
// The layout of TaskState everywhere in servoflow (plant.cable_robot's pose, kinematics.chain_ik's
// reference), so the output can be compared with a Cartesian reference. The Euler rates are
// undefined where cos θ = 0 (gimbal lock): there they and the acceleration are published as 0
// and the samples are counted (logged when the run ends). Before the input has data it publishes
// the pose at q = 0. step() never allocates.

#include <cstdint>
#include <optional>
#include <string>

#include "../common/chain_robot.hpp"
#include "chain/chain_kinematics.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class ChainFkBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override { declare_chain_robot(s, &robot_file_); }

  void configure(ConfigureContext& ctx) override {
    const ChainRobot robot = load_chain_robot(robot_file_);
    n_ = robot.model.dof();
    kinematics_.emplace(robot.model);
    for (auto* v : {&q_, &qd_, &qdd_}) *v = Eigen::VectorXd::Zero(n_);
    ctx.input("joints", joints_, n_, "rad", "joint positions, speeds, accelerations");
    ctx.output("pose", pose_, 6, "m,rad", "tip pose (x, y, z, ψ, θ, φ), its rate and its acceleration");
  }

  void activate() override { singular_ = 0; }

  Status step(const StepContext& ctx) override {
    log_ = ctx.log;
    if (joints_.has_data()) {
      const JointState& j = joints_.get();
      q_ = j.position.head(n_);
      qd_ = j.velocity.head(n_);
      qdd_ = j.acceleration.head(n_);
    }
    Vector6 acceleration;
    const bool regular = kinematics_->pose_acceleration(q_, qd_, qdd_, acceleration);
    const chain::TipState& tip = kinematics_->forward(q_, qd_);
    if (!regular || tip.euler_singular) ++singular_;
    TaskState& out = pose_.value();
    out.pose.head<6>() = tip.pose;
    out.twist.head<6>() = tip.pose_rate;
    out.acceleration.head<6>() = tip.euler_singular ? Vector6::Zero().eval() : acceleration;
    return out.pose.allFinite() && out.twist.allFinite() && out.acceleration.allFinite()
               ? Status::ok()
               : Status::fault("non-finite joint state or tip pose");
  }

  void deactivate() override {
    if (singular_ > 0 && log_)
      log_->warn(std::to_string(singular_) + " samples at gimbal lock (cos θ = 0): Euler rates published as 0");
  }

 private:
  using Vector6 = chain::Vector6d;
  std::string robot_file_;
  int n_ = 0;
  std::optional<chain::ChainKinematics> kinematics_;
  Eigen::VectorXd q_, qd_, qdd_;
  std::int64_t singular_ = 0;
  Logger* log_ = nullptr;
  Input<JointState> joints_;
  Output<TaskState> pose_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ChainFkBlock, "kinematics.chain_fk",
                         "serial chain from a URDF: joint motion -> tip pose, its rate and acceleration")
