#include "plants/two_link_plant.hpp"

#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::plants {

TwoLinkPlant::TwoLinkPlant(const TwoLinkPlantConfig& config)
    : config_(config),
      arm_(config.arm),
      motors_{motor::ThirdOrderMotor(config.motors[0]), motor::ThirdOrderMotor(config.motors[1])} {
  if (!(config.step > 0.0) || !std::isfinite(config.step)) {
    throw std::invalid_argument("TwoLinkPlantConfig: step must be finite and > 0 (s), got " +
                                std::to_string(config.step));
  }
  for (int j = 0; j < 2; ++j) {
    rotor_inertia_(j) = motors_[j].reflected_inertia();
    rotor_damping_(j) = motors_[j].reflected_damping();
    torque_constant_(j) = motors_[j].load_torque_constant();
    back_emf_(j) = motors_[j].load_back_emf_constant();
    resistance_(j) = config.motors[static_cast<size_t>(j)].R;
    inductance_(j) = config.motors[static_cast<size_t>(j)].L;
  }
}

TwoLinkPlant::Outputs TwoLinkPlant::outputs(const State& s) const {
  return outputs(dynamics::TwoLinkArm::terms(s.q), s);
}

TwoLinkPlant::Outputs TwoLinkPlant::outputs(const dynamics::TwoLinkTerms& t, const State& s) const {
  Outputs o;
  const Vector2 motor_torque =
      torque_constant_.cwiseProduct(s.i) - rotor_damping_.cwiseProduct(s.qd);
  o.qdd = arm_.forward_dynamics(t, s.qd, motor_torque, rotor_inertia_);
  // What the arm takes from the gear: the motor torque less what accelerates the rotor, which
  // equals M q̈ + C q̇ + G by construction.
  o.tau = motor_torque - rotor_inertia_.cwiseProduct(o.qdd);
  return o;
}

TwoLinkPlant::State TwoLinkPlant::derivative(const State& s, const Vector2& v, Outputs* out) const {
  const Outputs o = outputs(s);
  State ds;
  ds.q = s.qd;
  ds.qd = o.qdd;
  current_rates(s, v, ds);
  if (out) *out = o;
  return ds;
}

// Forced inline into step(): the four stages then share registers and loads, which measurably
// matters at 40 evaluations per 10 kHz tick (graphs/two_link/hybrid.yaml).
[[gnu::always_inline]] inline TwoLinkPlant::State TwoLinkPlant::stage_derivative(const State& s,
                                                                                 const Vector2& v) const {
  const Vector2 motor_torque =
      torque_constant_.cwiseProduct(s.i) - rotor_damping_.cwiseProduct(s.qd);
  State ds;
  ds.q = s.qd;
  ds.qd = arm_.forward_dynamics(dynamics::TwoLinkArm::terms(s.q), s.qd, motor_torque, rotor_inertia_);
  current_rates(s, v, ds);
  return ds;
}

TwoLinkPlant::Vector2 TwoLinkPlant::load_torque_rate(const State& s, const Vector2& v, Vector2* jerk) const {
  const dynamics::TwoLinkRateTerms t = dynamics::TwoLinkArm::rate_terms(s.q);
  const Outputs o = outputs(t, s);
  State ds;
  current_rates(s, v, ds);
  // inverse_dynamics_derivative is affine in the jerk with slope M(q): evaluating it at zero
  // jerk leaves the part that the state already fixes.
  const Vector2 h = arm_.inverse_dynamics_derivative(t, s.qd, o.qdd, Vector2::Zero());
  const Eigen::Matrix2d m = arm_.mass_matrix(t);
  Eigen::Matrix2d total = m;
  total.diagonal() += rotor_inertia_;
  const Vector2 rhs = torque_constant_.cwiseProduct(ds.i) - rotor_damping_.cwiseProduct(o.qdd) - h;
  const Vector2 qddd = total.inverse() * rhs;  // 2x2, positive definite: closed-form inverse
  if (jerk) *jerk = qddd;
  return m * qddd + h;
}

void TwoLinkPlant::step(State& s, const Vector2& v, double h) const {
  const State k1 = stage_derivative(s, v);
  const State k2 = stage_derivative(axpy(s, 0.5 * h, k1), v);
  const State k3 = stage_derivative(axpy(s, 0.5 * h, k2), v);
  const State k4 = stage_derivative(axpy(s, h, k3), v);
  combine(s, h, k1, k2, k3, k4);
}

TwoLinkPlant::State TwoLinkPlant::consistent_state(const Vector2& q, const Vector2& qd,
                                                   const Vector2& qdd) const {
  State s;
  s.q = q;
  s.qd = qd;
  const Vector2 tau = arm_.inverse_dynamics(q, qd, qdd);
  for (int j = 0; j < 2; ++j) {
    s.i(j) = motors_[j].current(Eigen::Vector3d(q(j), qd(j), qdd(j)), tau(j));
  }
  return s;
}

}  // namespace servoflow::plants
