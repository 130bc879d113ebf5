#pragma once

#include <motor/drum_motor.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

// Header-only.

namespace servoflow::motor {

// Which drum motor a plant simulates: the inverse of Table 3 (DrumMotor) or the physical motor
// identified from Tables 2 and 3 (PhysicalDrumMotor).
enum class DrumMotorModel { table_inverse, physical };

// Friction of the drum train for one direction of motion, drum side (N m, rad/s). Kinetic:
//   F(w, tau_L) = coulomb + stribeck exp(-(w / stribeck_speed)^2) + viscous w + mu_k |tau_L|
// (mu_k is PhysicalDrumMotorParams::load_friction, one per motor); static, at rest:
//   S(tau_L) = breakaway + static_load_friction |tau_L|.
struct DrumFriction {
  double coulomb = 0.05;
  double stribeck = 0.03;
  double stribeck_speed = 4.0;
  double viscous = 0.0;
  double breakaway = 0.1;
  double static_load_friction = 0.3;

  double kinetic(double speed, double load, double mu_k) const {
    const double x = speed / stribeck_speed;
    return coulomb + stribeck * std::exp(-x * x) + viscous * speed + mu_k * std::abs(load);
  }
  double kinetic_slope(double speed) const {  // dF/dw at w >= 0
    const double x = speed / stribeck_speed;
    return viscous - 2.0 * stribeck * x / stribeck_speed * std::exp(-x * x);
  }
  // Minimum of dF/dw over w >= 0 (at w = stribeck_speed / sqrt 2).
  double min_kinetic_slope() const { return viscous - std::sqrt(2.0) * std::exp(-0.5) * stribeck / stribeck_speed; }
  double static_limit(double load) const { return breakaway + static_load_friction * std::abs(load); }
};

// Parameters of one physical drum motor. Defaults: an ICaSbot-like motor (12 V, 1:175).
struct PhysicalDrumMotorParams {
  double supply_voltage = 12.0;    // V, the H-bridge supply (Section 3.2: 0-12 V)
  double dead_band = 0.0;          // duty fraction below which the bridge gives no voltage
  double resistance = 3.0;         // R, ohm (armature + bridge)
  double inductance = 2.0e-3;      // L, H; 0 = algebraic current
  double torque_constant = 2.5e-3; // Km = Kb, motor side, N m/A = V s/rad
  double gear_ratio = 175.0;       // N: the motor turns N times per drum turn
  double efficiency_drive = 0.65;  // gearbox efficiency when the motor drives the drum
  double efficiency_back = 0.4615; // ... when the drum back-drives the motor (> 0); 2 - 1/0.65
  double inertia = 5.0e-3;         // J, drum side: drum + N^2 rotor + gearbox, kg m^2
  double load_friction = 0.2;      // mu_k: kinetic friction grows by mu_k |tau_L| (bearings, pulley)
  DrumFriction up, down;           // friction while winding (beta_dot > 0) / paying out
  double max_substep = 1.0e-4;     // s, integration step inside step()

  double emf_constant() const { return gear_ratio * torque_constant; }  // Ke = N Km, V s/rad at the drum
  const DrumFriction& friction(int dir) const { return dir >= 0 ? up : down; }
};

struct PhysicalDrumMotorState : DrumMotorState {
  double current = 0.0;  // armature current, A (> 0 drives in the winding polarity)
};

// A geared permanent-magnet DC motor behind an H-bridge, turning a drum, from physics.
//
// Input: signed duty u in [-1, 1] (+ winds, as pwm_map::PwmCommand::signed_fraction) and the load
// torque tau_L (N m, r T, opposing winding); output: drum angle, speed, acceleration, and current.
//   bridge:   v = sgn(u) V (|u| - u0) / (1 - u0) for |u| > u0, else 0 (u0 = dead_band)
//   armature: L di/dt = v - R i - Ke w,  Ke = N Km (back-EMF at the drum speed w)
//   gearbox:  T_g = eta_d N Km i while the motor drives (i w >= 0), N Km i / eta_b when the drum
//             back-drives it (power flows the other way, the losses now on the drum's side)
//   drum:     J_tot w_dot = T_g - tau_L - sgn(w) F(|w|, tau_L)   (DrumFriction of the direction)
// At rest the drum is held while the torque T_g - tau_L stays within the static limit of the
// direction it would move in; a moving drum that reaches zero speed is caught and held again.
//
// Why this structure (decided from Tables 2 and 3; docs/drum-motor-physics.md has the numbers):
// - Table 3 is linear in tau at every speed with one speed curve for both loads: so the speed
//   nonlinearity is a loss that depends on speed alone (a friction curve), not a duty- or
//   current-dependent driver effect, which would bend the two loads' curves differently.
// - Its downward rows still need a positive PWM at n -> 0 for both loads: the motor pushes the load
//   down, the gearbox is not back-driven there, so the up/down slope ratio |a_down| / a_up (0.63 in
//   Table 3) cannot be eta_b eta_d; it is a friction that grows with the load whatever the
//   direction: a_up ~ (1 + mu_k), a_down ~ -(1 - mu_k). (The identified motors reach zero current
//   only with 460 g at 42-50 rpm down, so eta_b barely enters the tables.)
// - Table 3's speed curve falls in slope from 0 to ~27 rpm and rises again: a Stribeck curve.
// - Table 2's intercepts exceed Table 3's: static friction above kinetic (breakaway).
// The bridge's dead band cannot be told from Coulomb friction by the tables (each intercept is one
// number) and is 0 in the identified motors; eta_d cannot be told from R and is assumed.
//
// Integration: per substep h <= max_substep, the current exactly (exponential, w frozen over h),
// then the drum semi-implicitly (as DrumMotor). The constructor throws std::invalid_argument on bad
// parameters, including friction curves whose steady speed would not rise with duty; step() and
// the queries do not allocate or throw.
class PhysicalDrumMotor {
 public:
  explicit PhysicalDrumMotor(const PhysicalDrumMotorParams& params = {}) : p_(params) { validate(p_); }

  const PhysicalDrumMotorParams& params() const { return p_; }
  const PhysicalDrumMotorState& state() const { return s_; }
  void reset(double angle = 0.0) {
    s_ = PhysicalDrumMotorState{};
    s_.angle = angle;
  }

  // Bridge output voltage (V) for a signed duty; a non-finite duty is the bridge's safe state, 0.
  double voltage(double duty) const {
    if (!std::isfinite(duty)) return 0.0;
    const double u = std::clamp(std::abs(duty), 0.0, 1.0);
    if (u <= p_.dead_band) return 0.0;
    return std::copysign(p_.supply_voltage * (u - p_.dead_band) / (1.0 - p_.dead_band), duty);
  }
  // Signed duty that gives voltage v (inverse of voltage(), unclamped).
  double duty_for_voltage(double v) const {
    if (v == 0.0) return 0.0;
    return std::copysign(p_.dead_band + (1.0 - p_.dead_band) * std::abs(v) / p_.supply_voltage, v);
  }

  // Torque the gearbox puts on the drum (N m, winding sense) at armature current i and drum speed w.
  double gear_torque(double current, double speed) const {
    const double ideal = p_.emf_constant() * current;
    return ideal * speed >= 0.0 ? p_.efficiency_drive * ideal : ideal / p_.efficiency_back;
  }

  // Steady state: the signed duty that holds the drum turning at speed magnitude w >= 0 in
  // direction dir (+1 winding, -1 paying out) under load tau_L, and the current it draws.
  double steady_state_duty(double speed, int dir, double load) const { return duty_for_voltage(steady_voltage(speed, dir, load)); }
  double steady_state_current(double speed, int dir, double load) const {
    const double s = dir >= 0 ? 1.0 : -1.0;
    const double t_req = load + s * p_.friction(dir).kinetic(speed, load, p_.load_friction);  // T_g needed
    const double ideal = t_req * s >= 0.0 ? t_req / p_.efficiency_drive : t_req * p_.efficiency_back;
    return ideal / p_.emf_constant();
  }

  // Moving equilibrium speed (rad/s, signed) under duty u and load tau_L; 0 if the duty cannot
  // keep the drum turning in either direction (it stops and is held). Bisection on the monotone
  // steady_state_duty (the constructor checks it is monotone).
  double steady_state_speed(double duty, double load) const {
    const double v = voltage(duty);
    for (int dir : {+1, -1}) {
      const double s = dir;
      if (s * v <= s * steady_voltage(0.0, dir, load)) continue;
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 60 && s * steady_voltage(hi, dir, load) < s * v; ++i) hi *= 2.0;
      for (int i = 0; i < 200 && hi - lo > 1e-13 * (1.0 + hi); ++i) {
        const double mid = 0.5 * (lo + hi);
        (s * steady_voltage(mid, dir, load) < s * v ? lo : hi) = mid;
      }
      return s * 0.5 * (lo + hi);
    }
    return 0.0;
  }

  // At rest, with the current settled to v / R (stalled): +1 breaks away winding, -1 paying out, 0 held.
  int breakaway(double duty, double load) const { return breakaway_at(gear_torque(voltage(duty) / p_.resistance, 0.0), load); }

  // Advances by dt under duty and load held over dt; load_inertia (kg m^2) adds to J (m r^2).
  void step(double duty, double load_torque, double dt, double load_inertia = 0.0) {
    if (!(dt > 0.0) || !std::isfinite(load_torque)) return;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / p_.max_substep - 1e-9)));
    const double h = dt / n;
    const double j = p_.inertia + std::max(load_inertia, 0.0);
    for (int k = 0; k < n; ++k) {
      update_current(duty, h);
      if (s_.stuck) {
        const int dir = breakaway_now(load_torque);
        if (dir == 0) {
          s_.acceleration = 0.0;
          continue;
        }
        release(dir);
      }
      advance((drive_torque() - load_factor(load_torque) * load_torque) / j, h);
    }
  }

  // Building blocks for a coupled plant (plants::CableRobotPlant), which solves the load itself;
  // step() is made of them. Per substep: update_current, then breakaway_now / release for a held
  // drum, then advance with (drive_torque() - load_factor(tau_L) tau_L) / J.
  // The current over h, exactly (exponential) with the drum speed frozen over h.
  void update_current(double duty, double h) {
    const double i_inf = (voltage(duty) - p_.emf_constant() * s_.speed) / p_.resistance;
    const double decay = p_.inductance > 0.0 ? std::exp(-p_.resistance * h / p_.inductance) : 0.0;
    s_.current = i_inf + (s_.current - i_inf) * decay;
  }
  // Torque on the moving drum apart from the load's share: T_g - sgn(w) F(|w|, 0).
  double drive_torque() const {
    const double f = p_.friction(s_.direction).kinetic(std::abs(s_.speed), 0.0, p_.load_friction);
    return gear_torque(s_.current, s_.speed) - s_.direction * f;
  }
  // The load enters the moving drum's balance as -load_factor tau_L: 1 + sgn(w) mu_k sgn(tau_L)
  // (the load friction mu_k |tau_L| opposes the motion).
  double load_factor(double load) const {
    return 1.0 + s_.direction * p_.load_friction * (load > 0.0 ? 1.0 : (load < 0.0 ? -1.0 : 0.0));
  }
  // A held drum under the present current and load: +1 breaks away winding, -1 paying out, 0 held.
  int breakaway_now(double load) const { return breakaway_at(gear_torque(s_.current, 0.0), load); }
  void release(int dir) {
    s_.stuck = false;
    s_.direction = dir > 0 ? 1 : -1;
  }
  // Semi-implicit Euler over h; a sign change of the speed is a stop (caught by the static friction).
  void advance(double acceleration, double h) {
    if (s_.stuck) {
      s_.acceleration = 0.0;
      return;
    }
    s_.acceleration = acceleration;
    const double w = s_.speed + acceleration * h;
    if ((s_.direction > 0 && w <= 0.0) || (s_.direction < 0 && w >= 0.0)) {
      s_.speed = 0.0;
      s_.stuck = true;
      s_.direction = 0;
      return;
    }
    s_.speed = w;
    s_.angle += w * h;
  }

  static void validate(const PhysicalDrumMotorParams& p);

 private:
  double steady_voltage(double speed, int dir, double load) const {
    const double s = dir >= 0 ? 1.0 : -1.0;
    return p_.resistance * steady_state_current(speed, dir, load) + p_.emf_constant() * s * speed;
  }
  int breakaway_at(double gear_torque, double load) const {
    const double net = gear_torque - load;
    if (net > p_.up.static_limit(load)) return +1;
    if (-net > p_.down.static_limit(load)) return -1;
    return 0;
  }
  PhysicalDrumMotorParams p_;
  PhysicalDrumMotorState s_;
};

inline void PhysicalDrumMotor::validate(const PhysicalDrumMotorParams& p) {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("PhysicalDrumMotor: " + what);
  };
  auto pos = [&](double v, const char* name, const char* unit) {
    need(std::isfinite(v) && v > 0.0, std::string(name) + " must be finite and > 0 (" + unit + "), got " + std::to_string(v));
  };
  pos(p.supply_voltage, "supply_voltage", "V");
  pos(p.resistance, "resistance", "ohm");
  pos(p.torque_constant, "torque_constant", "N m/A");
  pos(p.gear_ratio, "gear_ratio", "motor turns per drum turn");
  pos(p.inertia, "inertia", "kg m^2");
  pos(p.max_substep, "max_substep", "s");
  need(std::isfinite(p.inductance) && p.inductance >= 0.0, "inductance must be finite and >= 0 (H)");
  need(p.dead_band >= 0.0 && p.dead_band < 1.0, "dead_band must be in [0, 1) (duty fraction)");
  need(p.efficiency_drive > 0.0 && p.efficiency_drive <= 1.0, "efficiency_drive must be in (0, 1]");
  need(p.efficiency_back > 0.0 && p.efficiency_back <= 1.0, "efficiency_back must be in (0, 1]");
  need(p.load_friction >= 0.0 && p.load_friction < 1.0, "load_friction must be in [0, 1)");
  const double ke = p.emf_constant();
  for (int dir : {+1, -1}) {
    const DrumFriction& f = p.friction(dir);
    const std::string d = dir > 0 ? "up" : "down";
    need(f.coulomb >= 0.0 && f.stribeck >= 0.0 && f.viscous >= 0.0 && f.static_load_friction >= 0.0,
         d + ": coulomb, stribeck, viscous and static_load_friction must be >= 0");
    pos(f.stribeck_speed, (d + ".stribeck_speed").c_str(), "rad/s");
    need(f.breakaway >= 0.0 && std::isfinite(f.breakaway), d + ".breakaway must be finite and >= 0 (N m)");
    // Unique moving equilibrium: dv/dw = Ke + (R / (Ke eta)) dF/dw > 0 for the gearbox's worst case.
    const double eta = std::min(p.efficiency_drive, 1.0 / p.efficiency_back);
    need(ke + p.resistance / (ke * eta) * f.min_kinetic_slope() > 0.0,
         d + ": the Stribeck drop is too steep (stribeck / stribeck_speed): the steady speed would not rise with duty");
  }
}

// Parameters from the robot file's rows (graphs/icasbot/robot.yaml, drum_motors_physical): one row
// per motor [resistance, torque_constant, inertia, load_friction] and one per motor and direction
// [coulomb, stribeck, stribeck_speed, viscous, breakaway, static_load_friction]; `common` gives the
// rest. Allocates; throws std::invalid_argument naming the row.
inline std::vector<PhysicalDrumMotorParams> physical_drum_motors_from_rows(
    const PhysicalDrumMotorParams& common, const std::vector<std::vector<double>>& motor,
    const std::vector<std::vector<double>>& up, const std::vector<std::vector<double>>& down, const std::string& what) {
  if (motor.empty() || motor.size() != up.size() || motor.size() != down.size())
    throw std::invalid_argument(what + ": motor, up and down need one row per motor each, got " + std::to_string(motor.size()) +
                                ", " + std::to_string(up.size()) + " and " + std::to_string(down.size()));
  auto friction = [&](const std::vector<double>& r, const std::string& where) {
    if (r.size() != 6)
      throw std::invalid_argument(where + ": expected [coulomb, stribeck, stribeck_speed, viscous, breakaway, "
                                          "static_load_friction], got " + std::to_string(r.size()) + " numbers");
    return DrumFriction{r[0], r[1], r[2], r[3], r[4], r[5]};
  };
  std::vector<PhysicalDrumMotorParams> out(motor.size(), common);
  for (std::size_t i = 0; i < motor.size(); ++i) {
    const std::string at = "[" + std::to_string(i) + "]";
    if (motor[i].size() != 4)
      throw std::invalid_argument(what + ".motor" + at + ": expected [resistance, torque_constant, inertia, load_friction], got " +
                                  std::to_string(motor[i].size()) + " numbers");
    out[i].resistance = motor[i][0];
    out[i].torque_constant = motor[i][1];
    out[i].inertia = motor[i][2];
    out[i].load_friction = motor[i][3];
    out[i].up = friction(up[i], what + ".up" + at);
    out[i].down = friction(down[i], what + ".down" + at);
    try {
      PhysicalDrumMotor::validate(out[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(what + " motor " + std::to_string(i + 1) + ": " + e.what());
    }
  }
  return out;
}

}  // namespace servoflow::motor
