#pragma once

#include <array>

// Header-only so that a simulated motor (motor/drum_motor.hpp) can be built from the same tables
// without linking the pwm_map library.

namespace servoflow::pwm_map {

// Direction of drum motion. kUp winds the cable in (beta_dot > 0, the platform rises); kDown pays it
// out (beta_dot < 0). The paper's "upward"/"downward" refer to the load, which is the same thing.
enum class Direction { kUp, kDown };

inline const char* to_string(Direction d) { return d == Direction::kUp ? "up" : "down"; }

// One fitted equation, Eq. (12): PWM[%] = d n^3 + e n^2 + f n + a tau + b, with n the drum speed
// MAGNITUDE in rpm (>= 0 in both directions; see pwm_map.hpp for why) and tau the load torque
// r T in N m. Table 2 equations are quadratic (d = 0).
struct PwmPolynomial {
  double d = 0.0, e = 0.0, f = 0.0, a = 0.0, b = 0.0;

  constexpr double speed_part(double n) const { return ((d * n + e) * n + f) * n; }
  constexpr double speed_slope(double n) const { return (3.0 * d * n + 2.0 * e) * n + f; }  // %/rpm
  constexpr double operator()(double n, double tau) const { return speed_part(n) + a * tau + b; }
};

// The equations of one motor, one per direction.
struct MotorPwmTable {
  PwmPolynomial up, down;
  constexpr const PwmPolynomial& operator[](Direction dir) const { return dir == Direction::kUp ? up : down; }
};

// Which of the paper's tables applies: kTransient (Table 2) for the first 0.2 s after the motor starts
// from rest, kSteadyState (Table 3) once it is turning.
enum class PwmRegime { kTransient, kSteadyState };

inline constexpr int kIcasbotMotorCount = 6;

// Table 2 of the paper (transient state), motors 1-6, coefficients {d, e, f, a, b}.
inline constexpr std::array<MotorPwmTable, kIcasbotMotorCount> kIcasbotTable2 = {{
    {{0.0, 0.00327, 0.27908, 108.55, 8.59}, {0.0, 0.00313, 0.23742, -49.74, 9.17}},
    {{0.0, 0.00344, 0.30371, 108.81, 8.13}, {0.0, 0.00450, 0.16908, -41.45, 10.07}},
    {{0.0, 0.00357, 0.27498, 113.21, 8.16}, {0.0, 0.00387, 0.21694, -56.99, 9.8}},
    {{0.0, 0.00384, 0.28683, 101.55, 8.38}, {0.0, 0.00439, 0.23088, -47.15, 9.17}},
    {{0.0, 0.00278, 0.32256, 111.13, 8.08}, {0.0, 0.00349, 0.25659, -43.78, 9.53}},
    {{0.0, 0.00412, 0.22306, 125.65, 7.78}, {0.0, 0.00366, 0.21438, -43.52, 8.7}},
}};

// Table 3 of the paper (steady state), motors 1-6, coefficients {d, e, f, a, b}.
inline constexpr std::array<MotorPwmTable, kIcasbotMotorCount> kIcasbotTable3 = {{
    {{0.00011, -0.00884, 0.41651, 103.62, 6.9}, {0.00011, -0.00900, 0.38213, -64.76, 7.87}},
    {{0.00013, -0.00978, 0.41734, 116.58, 6.75}, {0.00008, -0.00619, 0.28112, -51.81, 8.34}},
    {{0.00029, -0.01975, 0.73202, 103.62, 9.63}, {0.00006, -0.00509, 0.28136, -64.76, 8.04}},
    {{0.00011, -0.00777, 0.36483, 110.1, 6.72}, {0.00008, -0.00582, 0.30402, -83.16, 8.55}},
    {{0.00014, -0.01197, 0.48955, 129.53, 5.63}, {0.00011, -0.00902, 0.37596, -51.81, 7.66}},
    {{0.00012, -0.00978, 0.42073, 108.8, 6.0}, {0.00006, -0.00420, 0.24346, -57.0, 7.47}},
}};

// The calibration loads of Section 4.1 (200 g and 460 g on a 0.015 m drum, tau = r m g, Eq. 13) and
// the speed range the tables were fitted over.
inline constexpr double kTableTorqueLow = 0.0294;   // N m
inline constexpr double kTableTorqueHigh = 0.0676;  // N m (Eq. 17 prints 0.068)
inline constexpr double kTableMaxSpeedRpm = 50.0;

inline constexpr double kRadPerSecToRpm = 60.0 / (2.0 * 3.14159265358979323846);

}  // namespace servoflow::pwm_map
