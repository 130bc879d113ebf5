#pragma once

namespace servoflow::motor {

// Electrical and mechanical constants of a permanent-magnet DC motor behind a gearbox, SI units.
// Defaults are the two-link paper's motor (Fateh & Izadbakhsh, Section 4).
struct DcMotorParams {
  double resistance = 0.1;         // R [Ω], > 0
  double inductance = 1e-3;        // L [H], >= 0; 0 = first-order electrical (current algebraic)
  double torque_constant = 0.02;   // Km [N·m/A], > 0
  double back_emf_constant = 0.02; // Kb [V·s/rad], >= 0
  double rotor_inertia = 1e-4;     // Jm [kg·m²], > 0 (rotor side, gearbox included)
  double viscous_damping = 1e-3;   // Bm [N·m·s/rad], >= 0 (rotor side)
  double gear_ratio = 0.02;        // r, > 0: load angle = r · motor angle
};

// Motor-side state. With inductance 0 the current is not a state but is kept here, equal to the
// algebraic value (v − Kb·ω)/R at the end of the last step, so readers see one layout.
struct DcMotorState {
  double current = 0.0;      // i [A]
  double motor_angle = 0.0;  // θm [rad]
  double motor_speed = 0.0;  // ωm [rad/s]
};

// Time derivative of DcMotorState. current_rate is 0 when inductance is 0 (i is algebraic).
struct DcMotorDerivative {
  double current_rate = 0.0;        // di/dt [A/s]
  double motor_speed = 0.0;         // dθm/dt [rad/s]
  double motor_acceleration = 0.0;  // dωm/dt [rad/s²]
};

struct DcMotorSteadyState {
  double current = 0.0;      // [A]
  double motor_speed = 0.0;  // [rad/s]
  double load_speed = 0.0;   // [rad/s]
};

// Geared permanent-magnet DC motor:
//   L di/dt  = v − R i − Kb ωm
//   Jm dωm/dt = Km i − Bm ωm − r τl
// with θl = r θm, so a load-side torque τl reflects to the rotor as r·τl. Eliminating i gives
// the two-link paper's Eq. (17) for the load angle; integrating i explicitly avoids its τ̇ term.
// Inputs: voltage v [V], load torque τl [N·m] on the load side, both held over a step; step h
// [s]. L = 0 is supported: the current is then algebraic and the model is second order.
// RK4 is explicit: keep h well below L/R (electrical) and the mechanical time constant.
// Construction throws std::invalid_argument on non-physical parameters; derivative() and step()
// never allocate or throw. step() returns the state unchanged when v, τl or h is not finite or
// h <= 0, so a bad command cannot poison the plant (check inputs upstream, see DriveLimits).
class DcMotor {
 public:
  explicit DcMotor(const DcMotorParams& params);

  DcMotorDerivative derivative(const DcMotorState& x, double voltage,
                               double load_torque) const noexcept;
  // One classical fourth-order Runge-Kutta step of length h.
  DcMotorState step(const DcMotorState& x, double voltage, double load_torque,
                    double h) const noexcept;

  double load_angle(const DcMotorState& x) const noexcept { return p_.gear_ratio * x.motor_angle; }
  double load_speed(const DcMotorState& x) const noexcept { return p_.gear_ratio * x.motor_speed; }
  double load_acceleration(const DcMotorState& x, double voltage,
                           double load_torque) const noexcept;
  double motor_torque(const DcMotorState& x) const noexcept { return p_.torque_constant * x.current; }

  // Constant-input equilibrium: ωm = (Km v − R r τl) / (Km Kb + R Bm); infinite when
  // Kb = Bm = 0 (nothing limits the speed).
  DcMotorSteadyState steady_state(double voltage, double load_torque) const noexcept;
  // L/R [s]; 0 when the electrical part is algebraic.
  double electrical_time_constant() const noexcept { return p_.inductance / p_.resistance; }
  // Jm R / (Km Kb + R Bm) [s]: the L = 0 speed time constant.
  double mechanical_time_constant() const noexcept;
  bool current_is_algebraic() const noexcept { return p_.inductance == 0.0; }
  const DcMotorParams& params() const noexcept { return p_; }

 private:
  DcMotorParams p_;
};

}  // namespace servoflow::motor
