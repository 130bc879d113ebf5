#pragma once

#include <chain/chain_model.hpp>
#include <motor/third_order_motor.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace servoflow::chain {

// Joint friction at the load side: tau_f = viscous q̇ + coulomb tanh(q̇ / coulomb_velocity).
// The tanh is a regularised sign (its slope at rest is coulomb / coulomb_velocity), so a
// fixed-step integrator sees a smooth right-hand side; stiction is not modelled.
struct JointFriction {
  double viscous = 0.0;            // N·m·s/rad (N·s/m for a prismatic joint), >= 0
  double coulomb = 0.0;            // N·m (N), >= 0
  double coulomb_velocity = 0.01;  // rad/s (m/s), > 0: where the Coulomb term reaches 76 %

  // tau_f(q̇) and its slope d tau_f / d q̇ (so d tau_f/dt = slope(q̇) q̈).
  double torque(double qd) const { return viscous * qd + coulomb * std::tanh(qd / coulomb_velocity); }
  double slope(double qd) const {
    const double c = std::cosh(qd / coulomb_velocity);
    return viscous + coulomb / (coulomb_velocity * c * c);
  }
};

// What a URDF does not hold about one joint's drive: a geared PM DC motor with the third-order
// model of the two-link paper, the encoder, and the joint friction.
struct JointDrive {
  std::string joint;  // the URDF joint it drives
  std::string where;  // where these values were read ("robot.yaml:14:5"), for error messages
  motor::ThirdOrderMotorParams motor;
  int counts_per_rev = 4096;  // load-side quadrature counts per revolution (per metre if prismatic)
  JointFriction friction;
};

// The servoflow robot file's content beside the URDF, already parsed (the YAML belongs to the
// plugin); plain values, checked by match_drives().
struct RobotDescription {
  std::string source;  // the robot file, for error messages
  std::vector<JointDrive> drives;
  double voltage_limit = 24.0;  // supply, V (> 0): every motor's command is saturated at ±this
};

// The drives in the chain's joint order. Throws std::invalid_argument, naming the robot file and
// the URDF, on a drive for a joint the URDF does not have, for a URDF joint outside the chain,
// for a joint listed twice, on a chain joint without a drive, and on invalid motor, encoder,
// friction or supply values.
std::vector<JointDrive> match_drives(const ChainModel& model, const RobotDescription& robot);

}  // namespace servoflow::chain
