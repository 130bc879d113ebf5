#pragma once

#include <pwm_map/pwm_tables.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

// Header-only: uses only the header-only tables of pwm_map, so the motor family needs no link.

namespace servoflow::motor {

// Parameters of one simulated ICaSbot drum motor (geared DC motor + drum, seen at the drum).
// steady_state: the motor's Table 3 row; start_up: its Table 2 row; inertia (kg m^2): drum plus
// reflected rotor and gearbox; plant_mismatch: the motor needs plant_mismatch times the PWM the
// tables say (1 = exactly the tables; 1.1 = a motor 10 % weaker than calibrated);
// max_substep (s): integration step used inside step().
struct DrumMotorParams {
  pwm_map::MotorPwmTable steady_state = pwm_map::kIcasbotTable3[0];
  pwm_map::MotorPwmTable start_up = pwm_map::kIcasbotTable2[0];
  double inertia = 3.0e-3;
  double plant_mismatch = 1.0;
  double max_substep = 1.0e-4;
};

// Motor `index` (0-5) of the ICaSbot, with the default inertia.
inline DrumMotorParams icasbot_drum_motor_params(int index) {
  if (index < 0 || index >= pwm_map::kIcasbotMotorCount)
    throw std::invalid_argument("icasbot_drum_motor_params: motor index " + std::to_string(index) + " not in 0-5");
  DrumMotorParams p;
  p.steady_state = pwm_map::kIcasbotTable3[static_cast<std::size_t>(index)];
  p.start_up = pwm_map::kIcasbotTable2[static_cast<std::size_t>(index)];
  return p;
}

struct DrumMotorState {
  double angle = 0.0;         // beta, rad (> 0 winds the cable in)
  double speed = 0.0;         // beta_dot, rad/s
  double acceleration = 0.0;  // beta_ddot, rad/s^2 (last substep)
  bool stuck = true;          // held by the gearbox / static friction
  int direction = 0;          // +1 winding, -1 paying out, 0 stuck
};

// A simulated drum motor that is consistent with the paper's Tables 2 and 3 BY CONSTRUCTION.
//
// Input: signed duty u (fraction, [-1, 1]; + drives in the winding polarity, as
// pwm_map::PwmCommand::signed_fraction) and the load torque tau_L = r T (N m, opposing winding).
// Output: drum angle, speed, acceleration (rad, rad/s, rad/s^2).
//
// Model. Read as tau = (PWM - d n^3 - e n^2 - f n - b) / a, the Table 3 row of a direction IS the
// family of torque-speed curves of the motor at steady state: the torque the motor and gearbox can
// hold against a load while turning at n rpm under PWM. The drum therefore obeys
//     J beta_ddot = tau_m(u, beta_dot) - tau_L,
// with tau_m from the "up" row while winding and from the "down" row (a < 0) while paying out.
// Its moving equilibrium tau_m = tau_L is exactly PWM = Table 3 (n, tau_L), and linearising gives a
// mechanical time constant J a / (f 60 / 2 pi) near rest: 0.078 s (up) and 0.053 s (down) for
// motor 1 with J = 3e-3 kg m^2, inside the 0.04-0.09 s expected from the paper (docs/papers.md).
// Start-up dead band: the geared motor is self-locking; at rest it stays held until the PWM exceeds
// the Table 2 intercept a2 tau_L + b2 of the direction it would move in (breakaway), which is above
// the Table 3 intercept, so stopping and restarting shows the paper's static/dynamic difference.
// When the moving drum reaches zero speed it is caught by the gearbox and the breakaway test
// decides again. Duties of the other polarity while moving extend the same row linearly in PWM.
// The inertia 3e-3 kg m^2 reproduces Table 2 loosely (see the tests for the numbers).
//
// Integration: semi-implicit Euler with substeps <= max_substep (its fixed point is the exact
// equilibrium, so steady state inverts Table 3 to round-off). Constructor throws
// std::invalid_argument on bad parameters (non-monotone speed polynomial, wrong signs of a);
// step() and the query functions do not allocate and do not throw.
class DrumMotor {
 public:
  explicit DrumMotor(const DrumMotorParams& params = {}) : p_(params) {
    if (!(p_.inertia > 0.0)) throw std::invalid_argument("DrumMotor: inertia must be > 0 (kg m^2)");
    if (!(p_.plant_mismatch > 0.0)) throw std::invalid_argument("DrumMotor: plant_mismatch must be > 0");
    if (!(p_.max_substep > 0.0)) throw std::invalid_argument("DrumMotor: max_substep must be > 0 (s)");
    if (!(p_.steady_state.up.a > 0.0) || !(p_.start_up.up.a > 0.0))
      throw std::invalid_argument("DrumMotor: the upward torque coefficient a must be > 0 (heavier load needs more PWM)");
    if (!(p_.steady_state.down.a < 0.0) || !(p_.start_up.down.a < 0.0))
      throw std::invalid_argument("DrumMotor: the downward torque coefficient a must be < 0 (gravity helps)");
    for (const auto* poly : {&p_.steady_state.up, &p_.steady_state.down})
      if (!(min_slope(*poly, kMaxModelRpm) > 0.0))
        throw std::invalid_argument("DrumMotor: steady-state PWM must increase with speed on [0, " +
                                    std::to_string(kMaxModelRpm) + "] rpm to be invertible");
  }

  const DrumMotorParams& params() const { return p_; }
  const DrumMotorState& state() const { return s_; }

  void reset(double angle = 0.0) {
    s_ = DrumMotorState{};
    s_.angle = angle;
  }

  // Torque (N m, winding sense) that motor and gearbox exert on the drum while it turns at `speed`
  // (rad/s) in direction dir (+1 winding, -1 paying out) under signed duty u.
  double drive_torque(double duty, double speed, int dir) const {
    const double u = percent(duty);
    if (dir >= 0) {
      const auto& c = p_.steady_state.up;
      return (u - c.speed_part(std::max(speed, 0.0) * pwm_map::kRadPerSecToRpm) - c.b) / c.a;
    }
    const auto& c = p_.steady_state.down;
    return (-u - c.speed_part(std::max(-speed, 0.0) * pwm_map::kRadPerSecToRpm) - c.b) / c.a;
  }

  // At rest under duty u and load tau_L: +1 breaks away winding, -1 paying out, 0 stays held.
  int breakaway(double duty, double load_torque) const {
    const double u = percent(duty);
    if (u > p_.start_up.up(0.0, load_torque) && drive_torque(duty, 0.0, +1) > load_torque) return +1;
    if (-u > p_.start_up.down(0.0, load_torque) && drive_torque(duty, 0.0, -1) < load_torque) return -1;
    return 0;
  }

  // Moving equilibrium speed (rad/s, signed) under duty u and load tau_L: the inverse of Table 3.
  // 0 when the duty is below the Table 3 intercept in both directions (the drum stops and holds).
  double steady_state_speed(double duty, double load_torque) const {
    const double u = percent(duty);
    const double up = u - p_.steady_state.up.a * load_torque - p_.steady_state.up.b;
    if (up > 0.0) return invert(p_.steady_state.up, up) / pwm_map::kRadPerSecToRpm;
    const double down = -u - p_.steady_state.down.a * load_torque - p_.steady_state.down.b;
    if (down > 0.0) return -invert(p_.steady_state.down, down) / pwm_map::kRadPerSecToRpm;
    return 0.0;
  }

  // Advances a single motor by dt under a load torque held constant over dt; load_inertia (kg m^2)
  // adds what the load contributes at the drum (m r^2 for a hanging mass m).
  void step(double duty, double load_torque, double dt, double load_inertia = 0.0) {
    if (!(dt > 0.0) || !std::isfinite(load_torque)) return;
    const int n = std::max(1, static_cast<int>(std::ceil(dt / p_.max_substep - 1e-9)));
    const double h = dt / n;
    const double j = p_.inertia + std::max(load_inertia, 0.0);
    for (int k = 0; k < n; ++k) {
      if (s_.stuck) {
        const int dir = breakaway(duty, load_torque);
        if (dir == 0) {
          s_.acceleration = 0.0;
          continue;
        }
        release(dir);
      }
      advance((drive_torque(duty, s_.speed, s_.direction) - load_torque) / j, h);
    }
  }

  // Building blocks for a coupled plant, which computes the load itself.
  void release(int dir) {
    s_.stuck = false;
    s_.direction = dir > 0 ? 1 : -1;
  }
  // Semi-implicit Euler over h with the given acceleration; a sign change of the speed is a stop.
  void advance(double acceleration, double h) {
    if (s_.stuck) {
      s_.acceleration = 0.0;
      return;
    }
    s_.acceleration = acceleration;
    const double v = s_.speed + acceleration * h;
    if ((s_.direction > 0 && v <= 0.0) || (s_.direction < 0 && v >= 0.0)) {
      s_.speed = 0.0;
      s_.stuck = true;
      s_.direction = 0;
      return;
    }
    s_.speed = v;
    s_.angle += v * h;
  }

  static constexpr double kMaxModelRpm = 200.0;  // beyond the 150 rpm no-load speed of Table 1

 private:
  // A non-finite duty is treated as 0 (the driver's safe state) rather than poisoning the state.
  double percent(double duty) const {
    return std::isfinite(duty) ? 100.0 * std::clamp(duty, -1.0, 1.0) / p_.plant_mismatch : 0.0;
  }

  // Minimum of dP/dn on [0, n_max] (a quadratic in n).
  static double min_slope(const pwm_map::PwmPolynomial& c, double n_max) {
    double m = std::min(c.speed_slope(0.0), c.speed_slope(n_max));
    if (c.d != 0.0) {
      const double v = -c.e / (3.0 * c.d);
      if (v > 0.0 && v < n_max) m = std::min(m, c.speed_slope(v));
    }
    return m;
  }

  // n >= 0 with speed_part(n) = target > 0, by safeguarded Newton on the monotone polynomial (rpm).
  static double invert(const pwm_map::PwmPolynomial& c, double target) {
    double lo = 0.0, hi = 50.0;
    for (int i = 0; i < 60 && c.speed_part(hi) < target; ++i) hi *= 2.0;
    double n = 0.5 * (lo + hi);
    for (int i = 0; i < 100; ++i) {
      const double r = c.speed_part(n) - target;
      if (r > 0.0) hi = n; else lo = n;
      const double slope = c.speed_slope(n);
      double next = slope > 0.0 ? n - r / slope : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - n) <= 1e-13 * (1.0 + n)) return next;
      n = next;
    }
    return n;
  }

  DrumMotorParams p_;
  DrumMotorState s_;
};

}  // namespace servoflow::motor
