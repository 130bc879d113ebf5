#include <motor/dc_motor.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::motor {
namespace {

void require(bool ok, const char* name, double value, const char* rule) {
  if (!ok) {
    throw std::invalid_argument(std::string("DcMotor: ") + name + " must be " + rule + " (got " +
                                std::to_string(value) + ")");
  }
}

}  // namespace

DcMotor::DcMotor(const DcMotorParams& p) : p_(p) {
  require(std::isfinite(p.resistance) && p.resistance > 0, "resistance", p.resistance,
          "finite and > 0");
  require(std::isfinite(p.inductance) && p.inductance >= 0, "inductance", p.inductance,
          "finite and >= 0 (0 = algebraic current)");
  require(std::isfinite(p.torque_constant) && p.torque_constant > 0, "torque_constant",
          p.torque_constant, "finite and > 0");
  require(std::isfinite(p.back_emf_constant) && p.back_emf_constant >= 0, "back_emf_constant",
          p.back_emf_constant, "finite and >= 0");
  require(std::isfinite(p.rotor_inertia) && p.rotor_inertia > 0, "rotor_inertia",
          p.rotor_inertia, "finite and > 0");
  require(std::isfinite(p.viscous_damping) && p.viscous_damping >= 0, "viscous_damping",
          p.viscous_damping, "finite and >= 0");
  require(std::isfinite(p.gear_ratio) && p.gear_ratio > 0, "gear_ratio", p.gear_ratio,
          "finite and > 0 (load angle = gear_ratio * motor angle)");
}

DcMotorDerivative DcMotor::derivative(const DcMotorState& x, double v,
                                      double tau_load) const noexcept {
  DcMotorDerivative dx;
  double i = x.current;
  if (current_is_algebraic()) {
    i = (v - p_.back_emf_constant * x.motor_speed) / p_.resistance;
  } else {
    dx.current_rate =
        (v - p_.resistance * x.current - p_.back_emf_constant * x.motor_speed) / p_.inductance;
  }
  dx.motor_speed = x.motor_speed;
  dx.motor_acceleration = (p_.torque_constant * i - p_.viscous_damping * x.motor_speed -
                           p_.gear_ratio * tau_load) /
                          p_.rotor_inertia;
  return dx;
}

DcMotorState DcMotor::step(const DcMotorState& x, double v, double tau_load,
                           double h) const noexcept {
  if (!std::isfinite(v) || !std::isfinite(tau_load) || !std::isfinite(h) || h <= 0.0) return x;

  auto along = [](const DcMotorState& s, const DcMotorDerivative& d, double dt) {
    return DcMotorState{s.current + dt * d.current_rate, s.motor_angle + dt * d.motor_speed,
                        s.motor_speed + dt * d.motor_acceleration};
  };
  const DcMotorDerivative k1 = derivative(x, v, tau_load);
  const DcMotorDerivative k2 = derivative(along(x, k1, 0.5 * h), v, tau_load);
  const DcMotorDerivative k3 = derivative(along(x, k2, 0.5 * h), v, tau_load);
  const DcMotorDerivative k4 = derivative(along(x, k3, h), v, tau_load);
  const double w = h / 6.0;
  DcMotorState out{
      x.current + w * (k1.current_rate + 2 * k2.current_rate + 2 * k3.current_rate +
                       k4.current_rate),
      x.motor_angle + w * (k1.motor_speed + 2 * k2.motor_speed + 2 * k3.motor_speed +
                           k4.motor_speed),
      x.motor_speed + w * (k1.motor_acceleration + 2 * k2.motor_acceleration +
                           2 * k3.motor_acceleration + k4.motor_acceleration)};
  if (current_is_algebraic()) {
    out.current = (v - p_.back_emf_constant * out.motor_speed) / p_.resistance;
  }
  return out;
}

double DcMotor::load_acceleration(const DcMotorState& x, double v,
                                  double tau_load) const noexcept {
  return p_.gear_ratio * derivative(x, v, tau_load).motor_acceleration;
}

DcMotorSteadyState DcMotor::steady_state(double v, double tau_load) const noexcept {
  const double R = p_.resistance;
  const double w = (p_.torque_constant * v - R * p_.gear_ratio * tau_load) /
                   (p_.torque_constant * p_.back_emf_constant + R * p_.viscous_damping);
  return {(v - p_.back_emf_constant * w) / R, w, p_.gear_ratio * w};
}

double DcMotor::mechanical_time_constant() const noexcept {
  return p_.rotor_inertia * p_.resistance /
         (p_.torque_constant * p_.back_emf_constant + p_.resistance * p_.viscous_damping);
}

}  // namespace servoflow::motor
