#pragma once

#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::motor {

// Permanent-magnet DC geared motor parameters (armature circuit, rotor, gear).
// The defaults are the paper's Table I motor (Fateh & Izadbakhsh, two-link manipulator).
// Gear convention: load angle = r × motor angle, so r < 1 is a reduction.
struct ThirdOrderMotorParams {
  double R = 0.1;    // armature resistance, Ω
  double L = 1e-3;   // armature inductance, H
  double Jm = 1e-4;  // rotor inertia, kg·m²
  double Bm = 1e-3;  // rotor viscous damping, N·m·s/rad
  double Km = 0.02;  // torque constant, N·m/A
  double Kb = 0.02;  // back-emf constant, V·s/rad
  double r = 0.02;   // gear ratio (load/motor)
};

// The third-order load-side motor model of Eq. (17)-(21):
//   x = (θ, θ̇, θ̈) of the load (rad, rad/s, rad/s²),   ẋ = A x + b u + d,
//   b = e3,   u = r Km / (Jm L) · v  (v in volts),
//   d = -e3 · r² (R τ + L τ̇) / (Jm L)  (τ: load torque the arm applies, N·m; τ̇ in N·m/s).
// Eliminating the armature current from the motor's mechanical and electrical equations gives
// exactly this model, so a plant that integrates (θ, θ̇, i) follows it whenever τ is the true
// load torque. Header-only; the constructor validates and may throw std::invalid_argument; every
// other member is const, allocation-free and never throws.
class ThirdOrderMotor {
 public:
  using Vector3 = Eigen::Vector3d;
  using Matrix3 = Eigen::Matrix3d;

  explicit ThirdOrderMotor(const ThirdOrderMotorParams& p = ThirdOrderMotorParams{}) : p_(p) {
    check(p.R, "R");
    check(p.L, "L");
    check(p.Jm, "Jm");
    check(p.Km, "Km");
    check(p.Kb, "Kb");
    check(p.r, "r");
    if (!(p.Bm >= 0.0) || !std::isfinite(p.Bm)) {
      throw std::invalid_argument("ThirdOrderMotorParams: Bm must be finite and >= 0, got " +
                                  std::to_string(p.Bm));
    }
    const double jl = p.Jm * p.L;
    a_ = Matrix3::Zero();
    a_(0, 1) = 1.0;
    a_(1, 2) = 1.0;
    a_(2, 1) = -(p.R * p.Bm + p.Km * p.Kb) / jl;
    a_(2, 2) = -(p.Jm * p.R + p.L * p.Bm) / jl;
    b_ = Vector3::UnitZ();
    input_gain_ = p.r * p.Km / jl;
    torque_gain_ = -p.r * p.r * p.R / jl;
    torque_rate_gain_ = -p.r * p.r * p.L / jl;
  }

  const ThirdOrderMotorParams& params() const { return p_; }
  const Matrix3& a() const { return a_; }
  const Vector3& b() const { return b_; }

  // u per volt, r Km / (Jm L), rad/(s³·V): u enters the jerk equation directly.
  double input_gain() const { return input_gain_; }
  double volts_to_input(double volts) const { return input_gain_ * volts; }
  double input_to_volts(double u) const { return u / input_gain_; }

  // Third component of d: torque_gain·τ + torque_rate_gain·τ̇ = -r²(Rτ + Lτ̇)/(Jm L).
  double disturbance3(double tau, double tau_dot) const {
    return torque_gain_ * tau + torque_rate_gain_ * tau_dot;
  }
  Vector3 disturbance(double tau, double tau_dot) const {
    return Vector3(0.0, 0.0, disturbance3(tau, tau_dot));
  }
  double torque_gain() const { return torque_gain_; }
  double torque_rate_gain() const { return torque_rate_gain_; }

  // ẋ = A x + b u(v) + d(τ, τ̇).
  Vector3 derivative(const Vector3& x, double volts, double tau, double tau_dot) const {
    Vector3 dx = a_ * x;
    dx(2) += volts_to_input(volts) + disturbance3(tau, tau_dot);
    return dx;
  }

  // [b, A b, A² b]; the paper's Eq. after (20) has det = -1 for Table I.
  Matrix3 controllability_matrix() const {
    Matrix3 c;
    c.col(0) = b_;
    c.col(1) = a_ * b_;
    c.col(2) = a_ * c.col(1);
    return c;
  }

  // Load-side view of the geared rotor, used by plants that integrate (θ, θ̇, i):
  // (Jm/r²) θ̈ + (Bm/r²) θ̇ = (Km/r) i - τ,   L di/dt = v - R i - (Kb/r) θ̇.
  double reflected_inertia() const { return p_.Jm / (p_.r * p_.r); }  // kg·m²
  double reflected_damping() const { return p_.Bm / (p_.r * p_.r); }  // N·m·s/rad
  double load_torque_constant() const { return p_.Km / p_.r; }        // N·m/A at the load
  double load_back_emf_constant() const { return p_.Kb / p_.r; }      // V·s/rad at the load

  // Armature current that makes the state x consistent with load torque τ (A).
  double current(const Vector3& x, double tau) const {
    return (reflected_inertia() * x(2) + reflected_damping() * x(1) + tau) / load_torque_constant();
  }

 private:
  static void check(double value, const char* name) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      throw std::invalid_argument(std::string("ThirdOrderMotorParams: ") + name +
                                  " must be finite and > 0, got " + std::to_string(value));
    }
  }

  ThirdOrderMotorParams p_;
  Matrix3 a_;
  Vector3 b_;
  double input_gain_ = 0.0;
  double torque_gain_ = 0.0;
  double torque_rate_gain_ = 0.0;
};

}  // namespace servoflow::motor
