#pragma once

#include <motor/physical_drum_motor.hpp>
#include <pwm_map/pwm_tables.hpp>

#include <vector>

namespace servoflow::motor {

// Identification of a PhysicalDrumMotor from the paper's fitted tables (one motor, both
// directions), with the project's own Levenberg-Marquardt (least_squares.hpp).
//
// Stage 1, Table 3 (steady state): the model's steady duty at speed n and load tau has a closed
// form (PhysicalDrumMotor::steady_state_duty), so the residuals are PWM[%] model - table at
// n = 0, step, ..., max_speed and both loads, over R / (eta_d Ke), mu_k and each direction's
// linear speed coefficient, Coulomb friction, Stribeck drop and speed. Ke = N Km and viscous
// friction c both add PWM linearly in speed and cannot be told apart from speeds alone: Ke is the
// largest the tables allow (c = 0 in the direction with the smaller linear term); the datasheet's
// Km is larger still (docs/drum-motor-physics.md).
// Stage 2, Table 2 (transient): with stage 1 fixed, the inertia J and each direction's breakaway
// excess and static load friction, from the mean speed over the first 0.2 s after a start from
// rest at Table 2's PWM (simulated, load inertia m r^2 included): residual (n_model - n) times
// Table 2's slope dPWM/dn, i.e. in % PWM too, at n = step, ..., max_speed. (The PWM the model
// needs for n, by root finding, is the better residual across the breakaway jump but ~20x slower;
// it is what table_residuals reports.)
// Fixed, from Table 1 / Section 3 or assumed (not identifiable from speed-PWM data): supply
// voltage, gear ratio, inductance (L/R << 0.2 s), gearbox efficiencies, bridge dead band.
// Deterministic (fixed start from the table coefficients, fixed iteration). Offline: allocates.
struct IdentificationOptions {
  PhysicalDrumMotorParams fixed{};  // supply, gear ratio, inductance, efficiencies, dead band, substep
  double max_speed_rpm = pwm_map::kTableMaxSpeedRpm;
  double speed_step_rpm = 2.5;
  double torque_low = pwm_map::kTableTorqueLow, torque_high = pwm_map::kTableTorqueHigh;  // N m
  double drum_radius = 0.015, gravity = 9.81;  // for the hanging mass's inertia m r^2, m = tau / (r g)
  double transient_window = 0.2;                 // s, Table 2's window
};

// Residuals of a model against the tables, one direction, over the points of IdentificationOptions.
struct TableResiduals {
  double steady_pwm_max = 0.0, steady_pwm_mean = 0.0;        // % PWM: model's steady duty - Table 3
  double steady_speed_max = 0.0, steady_speed_mean = 0.0;    // rpm: model's steady speed at Table 3's PWM - n
  double transient_pwm_max = 0.0, transient_pwm_mean = 0.0;  // % PWM: duty for a 0.2 s mean of n - Table 2
  double transient_speed_max = 0.0, transient_speed_mean = 0.0;  // rpm: 0.2 s mean at Table 2's PWM - n
};

struct DrumMotorIdentification {
  PhysicalDrumMotorParams params;
  TableResiduals up, down;
  int steady_iterations = 0, transient_iterations = 0;
  double steady_rms = 0.0, transient_rms = 0.0;  // % PWM, the stages' least-squares residuals
};

// Mean drum speed magnitude (rad/s) over `window` after a start from rest at signed duty u, load
// tau and load inertia; the simulated counterpart of a Table 2 point.
double start_from_rest_mean_speed(const PhysicalDrumMotor& motor, double duty, double load, double load_inertia,
                                  double window);

DrumMotorIdentification identify_drum_motor(const pwm_map::MotorPwmTable& table3, const pwm_map::MotorPwmTable& table2,
                                            const IdentificationOptions& options = {});

// Residuals of `params` against Tables 3 and 2 for direction dir (+1 up, -1 down).
TableResiduals table_residuals(const PhysicalDrumMotorParams& params, const pwm_map::MotorPwmTable& table3,
                               const pwm_map::MotorPwmTable& table2, int dir, const IdentificationOptions& options = {});

}  // namespace servoflow::motor
