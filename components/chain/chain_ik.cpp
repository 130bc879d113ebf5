#include "chain/chain_ik.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <utility>
#include <stdexcept>
#include <string>

#include "kinematics/euler_zyx.hpp"

namespace servoflow::chain {

namespace {
constexpr double kMaxDamping = 1e10;  // beyond this no step can lower the error: give up
}

const char* to_string(IkStatus status) {
  switch (status) {
    case IkStatus::kConverged: return "converged";
    case IkStatus::kNotConverged: return "not converged";
    case IkStatus::kJointStep: return "joint step above max_joint_step";
    case IkStatus::kInvalidTarget: return "invalid target";
  }
  return "unknown";
}

ChainIk::ChainIk(const ChainModel& model, const IkConfig& config) : config_(config), kinematics_(model) {
  if (!config.weights.allFinite() || config.weights.minCoeff() < 0.0 || !(config.weights.maxCoeff() > 0.0))
    throw std::invalid_argument("IkConfig: weights must be finite, >= 0, and not all zero");
  if (!(config.position_tolerance > 0.0) || !(config.orientation_tolerance > 0.0))
    throw std::invalid_argument("IkConfig: tolerances must be > 0");
  if (config.max_iterations < 1) throw std::invalid_argument("IkConfig: max_iterations must be >= 1");
  if (!(config.initial_damping > 0.0)) throw std::invalid_argument("IkConfig: initial_damping must be > 0");
  if (!(config.max_joint_step > 0.0)) throw std::invalid_argument("IkConfig: max_joint_step must be > 0");
  const int n = model.dof();
  lower_.resize(n);
  upper_.resize(n);
  for (int i = 0; i < n; ++i) {
    const ChainJoint& j = model.joints()[static_cast<std::size_t>(i)];
    lower_(i) = j.has_position_limits ? j.lower : -std::numeric_limits<double>::infinity();
    upper_(i) = j.has_position_limits ? j.upper : std::numeric_limits<double>::infinity();
  }
  q_.resize(n);
  best_.resize(n);
  trial_.resize(n);
  step_.resize(n);
  gradient_.resize(n);
  q_s_.resize(n);
  qd_s_.resize(n);
  weighted_jacobian_.resize(6, n);
  normal_.resize(n, n);
  ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(n);
}

void ChainIk::clamp(Eigen::VectorXd& q) const { q = q.cwiseMax(lower_).cwiseMin(upper_); }

// Weighted error W e at q; returns |W e|².
double ChainIk::error_at(const Eigen::VectorXd& q, const Eigen::Vector3d& p_target, const Eigen::Matrix3d& r_target,
                         Vector6d& e) {
  const TipState& tip = kinematics_.forward(q);
  e.head<3>() = p_target - tip.position;
  const Eigen::AngleAxisd rot(r_target * tip.rotation.transpose());
  e.tail<3>() = rot.angle() * rot.axis();
  e = e.cwiseProduct(config_.weights);
  return e.squaredNorm();
}

bool ChainIk::within_tolerance(const Vector6d& e, IkResult& r) const {
  // e is weighted: undo the weights on the components that count.
  double pos = 0.0, rot = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (config_.weights(k) == 0.0) continue;
    const double x = e(k) / config_.weights(k);
    (k < 3 ? pos : rot) += x * x;
  }
  r.position_error = std::sqrt(pos);
  r.orientation_error = std::sqrt(rot);
  return r.position_error <= config_.position_tolerance && r.orientation_error <= config_.orientation_tolerance;
}

IkResult ChainIk::solve(const Vector6d& target, Eigen::Ref<Eigen::VectorXd> q) {
  IkResult r;
  if (!target.allFinite() || !q.allFinite()) {
    r.status = IkStatus::kInvalidTarget;
    return r;
  }
  const Eigen::Vector3d p_target = target.head<3>();
  const Eigen::Matrix3d r_target = kinematics::rotation_zyx(target(3), target(4), target(5));
  q_ = q;
  clamp(q_);
  Vector6d e, e_trial;
  double cost = error_at(q_, p_target, r_target, e);
  double lambda = config_.initial_damping;
  bool converged = within_tolerance(e, r);
  while (!converged && r.iterations < config_.max_iterations && lambda < kMaxDamping) {
    ++r.iterations;
    weighted_jacobian_.noalias() = config_.weights.asDiagonal() * kinematics_.jacobian(q_);
    gradient_.noalias() = weighted_jacobian_.transpose() * e;
    normal_.noalias() = weighted_jacobian_.transpose() * weighted_jacobian_;
    // Retry with more damping until a step lowers the error (or the damping runs out).
    while (lambda < kMaxDamping) {
      normal_.diagonal().array() += lambda;
      ldlt_.compute(normal_);
      step_ = ldlt_.solve(gradient_);
      normal_.diagonal().array() -= lambda;
      trial_ = q_ + step_;
      clamp(trial_);
      const double trial_cost = error_at(trial_, p_target, r_target, e_trial);
      if (trial_cost < cost) {
        q_ = trial_;
        e = e_trial;
        cost = trial_cost;
        lambda = std::max(lambda / 3.0, 1e-12);
        break;
      }
      lambda *= 5.0;
    }
    converged = within_tolerance(e, r);
  }
  best_ = q_;
  if (!converged) {
    r.status = IkStatus::kNotConverged;
  } else if ((q_ - q).cwiseAbs().maxCoeff() > config_.max_joint_step) {
    r.status = IkStatus::kJointStep;
  } else {
    r.status = IkStatus::kConverged;
    q = q_;
  }
  return r;
}

double ChainIk::joint_rates(const Eigen::Ref<const Eigen::VectorXd>& q, const Vector6d& pose_rate,
                            Eigen::Ref<Eigen::VectorXd> qd) {
  const TipState& tip = kinematics_.forward(q);
  Vector6d twist;
  twist.head<3>() = pose_rate.head<3>();
  // ω_body = P(ψ, θ) Θ̇ (kinematics/euler_zyx.hpp), ω = R ω_body.
  twist.tail<3>() = tip.rotation * (kinematics::euler_rate_matrix(tip.pose(3), tip.pose(4)) * pose_rate.tail<3>());
  twist = twist.cwiseProduct(config_.weights);
  weighted_jacobian_.noalias() = config_.weights.asDiagonal() * kinematics_.jacobian(q);
  gradient_.noalias() = weighted_jacobian_.transpose() * twist;
  normal_.noalias() = weighted_jacobian_.transpose() * weighted_jacobian_;
  normal_.diagonal().array() += config_.initial_damping * config_.initial_damping;
  ldlt_.compute(normal_);
  step_ = ldlt_.solve(gradient_);
  qd = step_;
  Vector6d residual;
  residual.noalias() = weighted_jacobian_ * step_;
  return (residual - twist).norm();
}

void ChainIk::joint_accelerations(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd,
                                  const Vector6d& pose_rate, const Vector6d& pose_acceleration,
                                  Eigen::Ref<Eigen::VectorXd> qdd) {
  const double h = 1e-3 / std::max(1.0, qd.cwiseAbs().maxCoeff());
  qdd.setZero();
  for (const auto& [s, w] : {std::pair{h, 8.0}, std::pair{-h, -8.0}, std::pair{2.0 * h, -1.0}, std::pair{-2.0 * h, 1.0}}) {
    q_s_ = q + s * qd;
    joint_rates(q_s_, pose_rate + s * pose_acceleration, qd_s_);
    qdd += w * qd_s_;
  }
  qdd /= 12.0 * h;
}

}  // namespace servoflow::chain
