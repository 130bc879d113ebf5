#pragma once

#include <pwm_map/pwm_tables.hpp>

#include <cstddef>
#include <vector>

namespace servoflow::pwm_map {

// One recorded point of a calibration sweep: drum speed (rpm) reached at a PWM (%).
struct SpeedPwmSample {
  double speed_rpm = 0.0;
  double pwm_percent = 0.0;
};

// All points recorded with one hanging load; torque = r m g (N m, Eq. 13).
struct LoadSweep {
  double torque = 0.0;
  std::vector<SpeedPwmSample> samples;
};

struct TableFitOptions {
  int speed_degree = 3;  // 3 for the steady-state form (Eq. 14, Table 3); 2 gives Table 2's form
};

// Quality of one load's curve (Eq. 14 evaluated with the shared speed polynomial).
struct LoadFitQuality {
  double torque = 0.0;
  std::size_t count = 0;
  double intercept = 0.0;         // c_j of Eq. (14) for this load, before the line of Eq. (15)
  double r_squared = 0.0;         // of the final Eq. (12) on this load's points
  double max_abs_residual = 0.0;  // % PWM
};

struct TableFitResult {
  PwmPolynomial equation;            // d, e, f (d = 0 for degree 2), a, b
  double r_squared = 0.0;            // Eq. (12) over all points
  double max_abs_residual = 0.0;     // % PWM, Eq. (12) over all points
  double rms_residual = 0.0;         // % PWM
  double intercept_max_residual = 0.0;  // Eq. (15) line through the c_j (0 for two loads)
  std::vector<LoadFitQuality> per_load;
};

// Least-squares fit of one direction's equation from calibration sweeps, Section 4.2.
// Reading of the paper: Eq. (14) is fitted with d, e, f SHARED by both loads and only the constant
// c differing per load (Eq. 12 has one d, e, f per motor and direction, and the text says c alone
// "is a linear function of the applied torque"); so all sweeps are fitted at once with one speed
// polynomial and one intercept c_j per load, and then c = a tau + b is the line through the
// (tau_j, c_j), which for the paper's two loads is exactly Eqs. (16)-(17). With more loads the
// line is a least-squares fit and its residual is reported.
// Speeds are magnitudes: negative speeds are made positive, but a sweep mixing signs is rejected.
// Offline tool: allocates, and throws std::invalid_argument on too few loads, speeds or points.
TableFitResult fit_pwm_equation(const std::vector<LoadSweep>& sweeps, const TableFitOptions& options = {});

}  // namespace servoflow::pwm_map
