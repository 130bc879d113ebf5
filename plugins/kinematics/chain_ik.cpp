// kinematics.chain_ik: tool reference -> joint reference of a serial chain from a URDF, by damped
// least squares with Levenberg–Marquardt damping (components/chain/chain_ik.hpp), warm-started
// from the last solution and clamped into the URDF's joint limits.
//   input:  reference       (TaskState[6], m,rad: pose (x, y, z, ψ, θ, φ), its rate, its
//                           acceleration; the layout kinematics.chain_fk publishes)
//   output: joint_reference (JointState[n], rad: q_d, q̇_d, q̈_d; effort 0)
//           ik_status       (ActuatorCommand[3], 1: failed solves so far, iterations of the last
//                           solve, its status: 0 converged, 1 not converged, 2 joint step above
//                           max_joint_step, 3 invalid target)
// q̇_d solves the same weighted, damped least squares for the reference's rate, q̈_d is its time
// derivative along the reference (ChainIk::joint_accelerations). A failed solve never moves the
// joints: the block holds the last solution at rest (q̇_d = q̈_d = 0), counts the failure and,
// with on_failure: fault, stops the run. The first solve starts from `seed` and may go anywhere;
// every later one must stay within max_joint_step of the last (a larger step is another IK
// branch or a pass through a singularity). Before the reference has data it publishes the seed.
// step() never allocates.

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "../common/chain_robot.hpp"
#include "chain/chain_ik.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

enum class OnFailure { kHold, kFault };

class ChainIkBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    declare_chain_robot(s, &robot_file_);
    s.add("seed", &seed_, "joint positions the first solve starts from, chain order", "rad").required().finite();
    s.add("weights", &weights_, "weights of the error in x, y, z and rotation about x, y, z (0 = free)")
        .size(6)
        .non_negative()
        .finite();
    s.add("position_tolerance", &config_.position_tolerance, "converged below this position error", "m").positive();
    s.add("orientation_tolerance", &config_.orientation_tolerance, "converged below this rotation error", "rad")
        .positive();
    s.add("max_iterations", &config_.max_iterations, "iterations per solve").range(1, 10000);
    s.add("initial_damping", &config_.initial_damping, "Levenberg–Marquardt damping at the first iteration").positive();
    s.add("max_joint_step", &config_.max_joint_step, "largest joint move between two solves", "rad").positive();
    s.add_enum("on_failure", &on_failure_, {{"hold", OnFailure::kHold}, {"fault", OnFailure::kFault}},
               "a failed solve: hold the last solution at rest (counted), or stop the run");
  }

  void configure(ConfigureContext& ctx) override {
    const ChainRobot robot = load_chain_robot(robot_file_);
    n_ = robot.model.dof();
    if (static_cast<int>(seed_.size()) != n_)
      throw ConfigError("seed: " + std::to_string(seed_.size()) + " values for a chain of " + std::to_string(n_) +
                        " joints (" + chain::joint_list(robot.model) + ")");
    config_.weights = Eigen::Map<const chain::Vector6d>(weights_.data());
    ik_.emplace(robot.model, config_);
    chain::IkConfig first = config_;
    first.max_joint_step = std::numeric_limits<double>::infinity();
    first_ik_.emplace(robot.model, first);
    seed_q_ = Eigen::Map<const Eigen::VectorXd>(seed_.data(), n_);
    for (auto* v : {&q_, &qd_, &qdd_}) *v = Eigen::VectorXd::Zero(n_);
    ctx.input("reference", reference_, 6, "m,rad", "desired tip pose, its rate and acceleration");
    ctx.output("joint_reference", joints_, n_, "rad", "desired joint positions, speeds, accelerations");
    ctx.output("ik_status", status_, 3, "1", "failed solves so far, iterations and status of the last solve");
  }

  void activate() override {
    q_ = seed_q_;
    qd_.setZero();
    qdd_.setZero();
    solved_once_ = false;
    failures_ = 0;
    iterations_ = 0;
    last_status_ = chain::IkStatus::kConverged;
  }

  Status step(const StepContext& ctx) override {
    log_ = ctx.log;
    bool ok = true;
    if (reference_.has_data()) {
      const TaskState& r = reference_.get();
      pose_ = r.pose.head<6>();
      rate_ = r.twist.head<6>();
      acceleration_ = r.acceleration.head<6>();
      const chain::IkResult res = (solved_once_ ? *ik_ : *first_ik_).solve(pose_, q_);
      iterations_ = res.iterations;
      last_status_ = res.status;
      ok = res.status == chain::IkStatus::kConverged;
      if (ok) {
        solved_once_ = true;
        ik_->joint_rates(q_, rate_, qd_);
        ik_->joint_accelerations(q_, qd_, rate_, acceleration_, qdd_);
      } else {
        ++failures_;
        qd_.setZero();
        qdd_.setZero();
      }
    }
    JointState& out = joints_.value();
    out.position.head(n_) = q_;
    out.velocity.head(n_) = qd_;
    out.acceleration.head(n_) = qdd_;
    out.effort.setZero();
    ActuatorCommand& st = status_.value();
    st.value[0] = static_cast<double>(failures_);
    st.value[1] = iterations_;
    st.value[2] = static_cast<double>(static_cast<int>(last_status_));
    if (!ok && on_failure_ == OnFailure::kFault) return Status::fault("inverse kinematics failed (on_failure: fault)");
    return q_.allFinite() && qd_.allFinite() && qdd_.allFinite() ? Status::ok()
                                                                 : Status::fault("non-finite joint reference");
  }

  void deactivate() override {
    if (failures_ > 0 && log_)
      log_->warn(std::to_string(failures_) + " failed inverse-kinematics solves (joints held); last: " +
                 chain::to_string(last_status_));
  }

 private:
  std::string robot_file_;
  std::vector<double> seed_;
  std::vector<double> weights_{1, 1, 1, 1, 1, 1};
  chain::IkConfig config_ = [] {
    chain::IkConfig c;
    c.max_joint_step = 0.1;
    return c;
  }();
  OnFailure on_failure_ = OnFailure::kHold;
  int n_ = 0;
  std::optional<chain::ChainIk> ik_, first_ik_;
  Eigen::VectorXd seed_q_, q_, qd_, qdd_;
  chain::Vector6d pose_, rate_, acceleration_;
  bool solved_once_ = false;
  std::int64_t failures_ = 0;
  int iterations_ = 0;
  chain::IkStatus last_status_ = chain::IkStatus::kConverged;
  Logger* log_ = nullptr;
  Input<TaskState> reference_;
  Output<JointState> joints_;
  Output<ActuatorCommand> status_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ChainIkBlock, "kinematics.chain_ik",
                         "serial chain from a URDF: tip reference -> joint reference by damped least squares, failures held and counted")
