#pragma once

#include <motor/drum_motor.hpp>
#include <motor/physical_drum_motor.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

// Header-only.

namespace servoflow::motor {

// A mass hanging from a cable wound on the drum: the calibration rig of Section 4.1.
struct HangingLoad {
  double mass = 0.2;       // kg (the paper's loads: 0.2 and 0.46)
  double radius = 0.015;   // m, drum radius
  double gravity = 9.81;   // m/s^2

  // Static load torque r m g (Eq. 13), N m: 0.0294 at 200 g, 0.0677 at 460 g.
  double torque() const { return radius * mass * gravity; }
  // What the mass adds to the drum inertia, m r^2 (kg m^2).
  double inertia() const { return mass * radius * radius; }
  // Cable tension (N) while the drum accelerates at beta_ddot (rad/s^2; > 0 lifts): m (g + r beta_ddot).
  double tension(double drum_acceleration) const { return mass * (gravity + radius * drum_acceleration); }
};

// A drum motor lifting (beta > 0 winds) or lowering a hanging mass, the mass rigidly on the cable:
//   (J + m r^2) beta_ddot = tau_m(u, beta_dot) - r m g,
// which is Motor::step with load torque r m g and load inertia m r^2. With DrumMotor its steady
// state is exactly the Table 3 inverse at tau = r m g, and a start from rest breaks away at the
// Table 2 intercept, as for the robot's drums; with PhysicalDrumMotor both are the identified
// physics. step() never allocates or throws; the constructor throws std::invalid_argument on a
// non-positive mass, radius or gravity (and the motor's own checks).
template <class Motor, class MotorParams>
class BasicHangingLoadDrum {
 public:
  BasicHangingLoadDrum(const MotorParams& motor, const HangingLoad& load) : drum_(motor), load_(load) {
    if (!(load_.mass > 0.0) || !std::isfinite(load_.mass))
      throw std::invalid_argument("HangingLoadDrum: mass must be > 0 (kg), got " + std::to_string(load_.mass));
    if (!(load_.radius > 0.0) || !std::isfinite(load_.radius))
      throw std::invalid_argument("HangingLoadDrum: drum radius must be > 0 (m), got " + std::to_string(load_.radius));
    if (!(load_.gravity > 0.0) || !std::isfinite(load_.gravity))
      throw std::invalid_argument("HangingLoadDrum: gravity must be > 0 (m/s^2), got " + std::to_string(load_.gravity));
  }

  void reset(double angle = 0.0) { drum_.reset(angle); }
  // Duty held over dt (signed fraction, + winds: lifts the mass).
  void step(double duty, double dt) { drum_.step(duty, load_.torque(), dt, load_.inertia()); }

  const auto& state() const { return drum_.state(); }
  const Motor& drum() const { return drum_; }
  const HangingLoad& load() const { return load_; }
  double tension() const { return load_.tension(drum_.state().acceleration); }
  // Height of the mass above its start, m: r beta.
  double lift() const { return load_.radius * drum_.state().angle; }

 private:
  Motor drum_;
  HangingLoad load_;
};

using HangingLoadDrum = BasicHangingLoadDrum<DrumMotor, DrumMotorParams>;
using PhysicalHangingLoadDrum = BasicHangingLoadDrum<PhysicalDrumMotor, PhysicalDrumMotorParams>;

}  // namespace servoflow::motor
