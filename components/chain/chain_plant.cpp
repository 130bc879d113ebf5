#include "chain/chain_plant.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace servoflow::chain {

namespace {
void resize(ChainPlantState& s, int n) {
  s.q = Eigen::VectorXd::Zero(n);
  s.qd = Eigen::VectorXd::Zero(n);
  s.i = Eigen::VectorXd::Zero(n);
}
}  // namespace

ChainPlant::ChainPlant(const ChainModel& model, const std::vector<JointDrive>& drives, const ChainPlantConfig& config)
    : config_(config), dof_(model.dof()), dynamics_(model, config.gravity), drives_(drives) {
  if (!(config.step > 0.0) || !std::isfinite(config.step))
    throw std::invalid_argument("ChainPlantConfig: step must be finite and > 0 (s), got " + std::to_string(config.step));
  if (static_cast<int>(drives.size()) != dof_)
    throw std::invalid_argument("ChainPlant: " + std::to_string(drives.size()) + " drives for a chain of " +
                                std::to_string(dof_) + " joints (use match_drives)");
  const int n = dof_;
  for (auto* v : {&rotor_inertia_, &rotor_damping_, &torque_constant_, &back_emf_, &resistance_, &inductance_,
                  &lower_, &upper_})
    v->resize(n);
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) {
    const JointDrive& d = drives[static_cast<std::size_t>(j)];
    if (d.joint != model.joints()[static_cast<std::size_t>(j)].name)
      throw std::invalid_argument("ChainPlant: drive " + std::to_string(j) + " is for joint '" + d.joint +
                                  "', the chain's joint there is '" + model.joints()[static_cast<std::size_t>(j)].name +
                                  "' (use match_drives)");
    const motor::ThirdOrderMotor m(d.motor);
    rotor_inertia_(j) = m.reflected_inertia();
    rotor_damping_(j) = m.reflected_damping();
    torque_constant_(j) = m.load_torque_constant();
    back_emf_(j) = m.load_back_emf_constant();
    resistance_(j) = d.motor.R;
    inductance_(j) = d.motor.L;
    const ChainJoint& cj = model.joints()[static_cast<std::size_t>(j)];
    const bool limited = config.joint_limits && cj.has_position_limits;
    lower_(j) = limited ? cj.lower : -inf;
    upper_(j) = limited ? cj.upper : inf;
  }
  for (State* s : {&k1_, &k2_, &k3_, &k4_, &stage_, &ds_}) resize(*s, n);
  o_ = make_outputs();
  for (auto* v : {&torque_, &zero_, &h_, &rhs_, &jerk_, &slope_}) *v = Eigen::VectorXd::Zero(n);
}

ChainPlant::State ChainPlant::make_state() const {
  State s;
  resize(s, dof_);
  return s;
}

ChainPlant::Outputs ChainPlant::make_outputs() const {
  return Outputs{Eigen::VectorXd::Zero(dof_), Eigen::VectorXd::Zero(dof_)};
}

void ChainPlant::friction(ConstRef qd, Eigen::Ref<Eigen::VectorXd> f) const {
  for (int j = 0; j < dof_; ++j) f(j) = drives_[static_cast<std::size_t>(j)].friction.torque(qd(j));
}

void ChainPlant::motor_torque(const State& s, Eigen::VectorXd& out) const {
  friction(s.qd, out);
  out = torque_constant_.cwiseProduct(s.i) - rotor_damping_.cwiseProduct(s.qd) - out;
}

void ChainPlant::outputs(const State& s, Outputs& out) {
  motor_torque(s, torque_);
  dynamics_.forward_dynamics(s.q, s.qd, torque_, rotor_inertia_, out.qdd);
  // What the joint takes from the gear: the motor torque less what accelerates the rotor, less
  // the rotor's damping, i.e. M q̈ + C q̇ + G + f by construction.
  out.tau = torque_ - rotor_inertia_.cwiseProduct(out.qdd);
  friction(s.qd, rhs_);
  out.tau += rhs_;
}

void ChainPlant::derivative(const State& s, ConstRef v, State& ds, Outputs* out) {
  Outputs& o = out ? *out : o_;
  motor_torque(s, torque_);
  dynamics_.forward_dynamics(s.q, s.qd, torque_, rotor_inertia_, o.qdd);
  if (out) {
    o.tau = torque_ - rotor_inertia_.cwiseProduct(o.qdd);
    friction(s.qd, rhs_);
    o.tau += rhs_;
  }
  ds.q = s.qd;
  ds.qd = o.qdd;
  ds.i = (v - resistance_.cwiseProduct(s.i) - back_emf_.cwiseProduct(s.qd)).cwiseQuotient(inductance_);
}

void ChainPlant::load_torque_rate(const State& s, ConstRef v, Eigen::Ref<Eigen::VectorXd> tau_dot,
                                  Eigen::VectorXd* jerk) {
  derivative(s, v, ds_, &o_);
  // inverse_dynamics_rate is affine in the jerk with slope M(q): at zero jerk it leaves the part
  // the state already fixes.
  dynamics_.inverse_dynamics_rate(s.q, s.qd, o_.qdd, zero_, h_);
  for (int j = 0; j < dof_; ++j) slope_(j) = drives_[static_cast<std::size_t>(j)].friction.slope(s.qd(j)) * o_.qdd(j);
  rhs_ = torque_constant_.cwiseProduct(ds_.i) - rotor_damping_.cwiseProduct(o_.qdd) - slope_ - h_;
  // forward_dynamics() of this state left M + diag(Jm/r²) factorised.
  jerk_ = dynamics_.last_factor().solve(rhs_);
  if (jerk) *jerk = jerk_;
  // M q⃛ = (M + diag(Jm/r²)) q⃛ - diag(Jm/r²) q⃛ (the product into a workspace: no temporary).
  rhs_.noalias() = dynamics_.last_inertia() * jerk_;
  tau_dot = rhs_ - rotor_inertia_.cwiseProduct(jerk_) + h_ + slope_;
}

void ChainPlant::axpy(const State& s, double h, const State& ds, State& out) {
  out.q = s.q + h * ds.q;
  out.qd = s.qd + h * ds.qd;
  out.i = s.i + h * ds.i;
}

bool ChainPlant::apply_limits(State& s) const {
  bool stopped = false;
  for (int j = 0; j < dof_; ++j) {
    if (s.q(j) < lower_(j)) {
      s.q(j) = lower_(j);
      s.qd(j) = std::max(s.qd(j), 0.0);
      stopped = true;
    } else if (s.q(j) > upper_(j)) {
      s.q(j) = upper_(j);
      s.qd(j) = std::min(s.qd(j), 0.0);
      stopped = true;
    }
  }
  return stopped;
}

bool ChainPlant::step(State& s, ConstRef v, double h) {
  derivative(s, v, k1_);
  axpy(s, 0.5 * h, k1_, stage_);
  derivative(stage_, v, k2_);
  axpy(s, 0.5 * h, k2_, stage_);
  derivative(stage_, v, k3_);
  axpy(s, h, k3_, stage_);
  derivative(stage_, v, k4_);
  const double w = h / 6.0;
  s.q += w * (k1_.q + 2.0 * k2_.q + 2.0 * k3_.q + k4_.q);
  s.qd += w * (k1_.qd + 2.0 * k2_.qd + 2.0 * k3_.qd + k4_.qd);
  s.i += w * (k1_.i + 2.0 * k2_.i + 2.0 * k3_.i + k4_.i);
  return apply_limits(s);
}

void ChainPlant::consistent_state(ConstRef q, ConstRef qd, ConstRef qdd, State& s) {
  s.q = q;
  s.qd = qd;
  dynamics_.inverse_dynamics(q, qd, qdd, h_);
  friction(qd, rhs_);
  // (Km/r) i = (Jm/r²) q̈ + (Bm/r²) q̇ + τ, τ = M q̈ + C q̇ + G + f.
  s.i = (rotor_inertia_.cwiseProduct(qdd) + rotor_damping_.cwiseProduct(qd) + h_ + rhs_).cwiseQuotient(torque_constant_);
}

void ChainPlant::rest_state(ConstRef q, State& s) { consistent_state(q, zero_, zero_, s); }

}  // namespace servoflow::chain
