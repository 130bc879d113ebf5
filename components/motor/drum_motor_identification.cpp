#include <motor/drum_motor_identification.hpp>
#include <motor/least_squares.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace servoflow::motor {
namespace {

using pwm_map::kRadPerSecToRpm;
using pwm_map::PwmPolynomial;

const PwmPolynomial& row(const pwm_map::MotorPwmTable& t, int dir) { return dir > 0 ? t.up : t.down; }

std::vector<double> speed_grid(const IdentificationOptions& o, bool with_zero) {
  std::vector<double> n;
  for (int k = with_zero ? 0 : 1; k * o.speed_step_rpm <= o.max_speed_rpm + 1e-9; ++k) n.push_back(k * o.speed_step_rpm);
  return n;
}

double load_inertia(const IdentificationOptions& o, double torque) {
  return torque / (o.drum_radius * o.gravity) * o.drum_radius * o.drum_radius;  // m r^2
}

// Stage 1's free parameters and their plausible ranges (SI): g = R / (eta_d Ke) (V per N m of
// drum torque), the linear speed coefficients alpha = Ke + g c of each direction (V s/rad), mu_k,
// then per direction (up, down) Coulomb, Stribeck drop, Stribeck speed. Ke and c only appear as
// alpha: Ke = min(alpha_up, alpha_down), the largest Km the tables allow with c >= 0.
const BoxTransform kSteadyBoxes[] = {{1.0, 100.0}, {0.05, 2.0}, {0.05, 2.0}, {0.0, 0.9}, {0.0, 0.5},
                                     {0.0, 0.5},   {0.2, 20.0}, {0.0, 0.5},  {0.0, 0.5}, {0.2, 20.0}};
constexpr int kSteadyCount = 10;
// Stage 2's: J, then per direction the breakaway excess over the zero-speed kinetic friction and
// the static load friction.
const BoxTransform kTransientBoxes[] = {{1e-4, 5e-2}, {0.0, 0.3}, {0.0, 0.9}, {0.0, 0.3}, {0.0, 0.9}};
constexpr int kTransientCount = 5;

void apply_steady(PhysicalDrumMotorParams& p, const Eigen::VectorXd& x) {
  auto v = [&](int k) { return kSteadyBoxes[k].to_param(x[k]); };
  const double g = v(0), alpha[2] = {v(1), v(2)};
  const double ke = std::min(alpha[0], alpha[1]);
  p.torque_constant = ke / p.gear_ratio;
  p.resistance = g * p.efficiency_drive * ke;
  p.load_friction = v(3);
  for (int d = 0; d < 2; ++d) {
    DrumFriction& f = d == 0 ? p.up : p.down;
    f.viscous = (alpha[d] - ke) / g;
    f.coulomb = v(4 + 3 * d);
    f.stribeck = v(5 + 3 * d);
    f.stribeck_speed = v(6 + 3 * d);
  }
}

void apply_transient(PhysicalDrumMotorParams& p, const Eigen::VectorXd& x) {
  auto v = [&](int k) { return kTransientBoxes[k].to_param(x[k]); };
  p.inertia = v(0);
  for (int d = 0; d < 2; ++d) {
    DrumFriction& f = d == 0 ? p.up : p.down;
    f.breakaway = f.coulomb + f.stribeck + v(1 + 2 * d);
    f.static_load_friction = v(2 + 2 * d);
  }
}

// Start of stage 1 from the table coefficients (dead band 0: PWM% = 100 v / V):
// a_up = k (1 + mu), a_down = -k (1 - mu) with k = 100 g / V; the intercepts are k F(0); the slopes
// f at n = 0 are 100 alpha / V per rad/s.
Eigen::VectorXd steady_start(const pwm_map::MotorPwmTable& t3, const PhysicalDrumMotorParams& fixed) {
  const double a_up = t3.up.a, a_dn = std::abs(t3.down.a);
  const double k = 0.5 * (a_up + a_dn);
  const double to_volts = fixed.supply_voltage / 100.0;
  double p[kSteadyCount] = {k * to_volts, t3.up.f * to_volts * kRadPerSecToRpm, t3.down.f * to_volts * kRadPerSecToRpm,
                            std::clamp((a_up - a_dn) / (a_up + a_dn), 0.01, 0.8)};
  for (int d = 0; d < 2; ++d) {
    const double f0 = std::max(row(t3, d == 0 ? 1 : -1).b / k, 0.01);
    p[4 + 3 * d] = 0.6 * f0;
    p[5 + 3 * d] = 0.4 * f0;
    p[6 + 3 * d] = 3.0;
  }
  Eigen::VectorXd x(kSteadyCount);
  for (int k2 = 0; k2 < kSteadyCount; ++k2) x[k2] = kSteadyBoxes[k2].to_free(p[k2]);
  return x;
}

Eigen::VectorXd transient_start(const pwm_map::MotorPwmTable& t3, const pwm_map::MotorPwmTable& t2) {
  const double g = 0.5 * (t3.up.a + std::abs(t3.down.a));
  double p[kTransientCount] = {5e-3};
  for (int d = 0; d < 2; ++d) {
    const int dir = d == 0 ? 1 : -1;
    p[1 + 2 * d] = std::max((row(t2, dir).b - row(t3, dir).b) / g, 0.005);
    p[2 + 2 * d] = std::clamp(d == 0 ? t2.up.a / g - 1.0 : 1.0 - std::abs(t2.down.a) / g, 0.01, 0.8);
  }
  Eigen::VectorXd x(kTransientCount);
  for (int k = 0; k < kTransientCount; ++k) x[k] = kTransientBoxes[k].to_free(p[k]);
  return x;
}

double rms(const Eigen::VectorXd& r, Eigen::Index count) { return std::sqrt(r.head(count).squaredNorm() / count); }

}  // namespace

double start_from_rest_mean_speed(const PhysicalDrumMotor& motor, double duty, double load, double load_inertia,
                                  double window) {
  PhysicalDrumMotor m = motor;
  m.reset();
  m.step(duty, load, window, load_inertia);
  return std::abs(m.state().angle) / window;
}

// Table 2 PWM (%) the model needs for a mean speed of n rpm over the window after a start from
// rest (dir +1 / -1). Below the breakaway duty nothing moves and just above it the drum jumps to
// a finite mean (static friction releases into the lower kinetic one): for n under that jump the
// answer is the breakaway duty itself, which keeps this residual continuous in the parameters.
// Above it, Illinois regula falsi on the increasing mean speed.
double transient_pwm_for(const PhysicalDrumMotor& m, int dir, double n, double load, double j_load, double window) {
  const PhysicalDrumMotorParams& p = m.params();
  const double s = dir > 0 ? 1.0 : -1.0;
  const double torque = s * (p.friction(dir).static_limit(load)) + load;  // T_g that breaks away
  const double threshold = 100.0 * std::abs(m.duty_for_voltage(torque * p.resistance / (p.efficiency_drive * p.emf_constant())));
  auto excess = [&](double pwm) {
    return start_from_rest_mean_speed(m, s * pwm / 100.0, load, j_load, window) * kRadPerSecToRpm - n;
  };
  double a = threshold * (1.0 + 1e-9) + 1e-9, fa = excess(a);
  if (fa >= 0.0) return threshold;
  double b = std::min(100.0, std::max(2.0 * a, a + 5.0)), fb = excess(b);
  while (fb < 0.0 && b < 100.0) {
    a = b, fa = fb;
    b = std::min(100.0, 2.0 * b);
    fb = excess(b);
  }
  if (fb < 0.0) return 100.0;
  int side = 0;
  for (int it = 0; it < 60 && b - a > 1e-9; ++it) {
    const double c = (a * fb - b * fa) / (fb - fa), fc = excess(c);
    if (fc == 0.0) return c;
    if ((fc < 0.0) == (fa < 0.0)) {
      a = c, fa = fc;
      if (side == -1) fb *= 0.5;
      side = -1;
    } else {
      b = c, fb = fc;
      if (side == 1) fa *= 0.5;
      side = 1;
    }
  }
  return 0.5 * (a + b);
}

DrumMotorIdentification identify_drum_motor(const pwm_map::MotorPwmTable& t3, const pwm_map::MotorPwmTable& t2,
                                            const IdentificationOptions& o) {
  PhysicalDrumMotor::validate(o.fixed);
  const std::vector<double> steady_n = speed_grid(o, true), transient_n = speed_grid(o, false);
  const double loads[2] = {o.torque_low, o.torque_high};
  DrumMotorIdentification out;
  PhysicalDrumMotorParams p = o.fixed;

  const Eigen::Index n1 = static_cast<Eigen::Index>(4 * steady_n.size());
  auto steady_residual = [&](const Eigen::VectorXd& x) {
    PhysicalDrumMotorParams q = p;
    apply_steady(q, x);
    Eigen::VectorXd r(n1);
    try {
      const PhysicalDrumMotor m(q);
      Eigen::Index k = 0;
      for (int dir : {+1, -1})
        for (double tau : loads)
          for (double n : steady_n)
            r[k++] = 100.0 * std::abs(m.steady_state_duty(n / kRadPerSecToRpm, dir, tau)) - row(t3, dir)(n, tau);
    } catch (const std::invalid_argument&) {
      r.head(n1).setConstant(1e3);  // outside the monotone models: a wall the damping steps back from
    }
    return r;
  };
  const LeastSquaresResult s1 = levenberg_marquardt(steady_residual, steady_start(t3, o.fixed));
  apply_steady(p, s1.x);
  out.steady_iterations = s1.iterations;
  out.steady_rms = rms(steady_residual(s1.x), n1);

  const Eigen::Index n2 = static_cast<Eigen::Index>(4 * transient_n.size());
  auto transient_residual = [&](const Eigen::VectorXd& x) {
    PhysicalDrumMotorParams q = p;
    apply_transient(q, x);
    const PhysicalDrumMotor m(q);
    Eigen::VectorXd r(n2);
    Eigen::Index k = 0;
    for (int dir : {+1, -1})
      for (double tau : loads)
        for (double n : transient_n) {
          const double mean = start_from_rest_mean_speed(m, dir * row(t2, dir)(n, tau) / 100.0, tau, load_inertia(o, tau),
                                                         o.transient_window);
          r[k++] = (mean * kRadPerSecToRpm - n) * row(t2, dir).speed_slope(n);
        }
    return r;
  };
  LeastSquaresOptions lo;
  lo.fd_step = 1e-4;  // the breakaway jump makes the mean speed kinked in the parameters: wider differences
  const LeastSquaresResult s2 = levenberg_marquardt(transient_residual, transient_start(t3, t2), lo);
  apply_transient(p, s2.x);
  out.transient_iterations = s2.iterations;
  out.transient_rms = rms(transient_residual(s2.x), n2);

  out.params = p;
  out.up = table_residuals(p, t3, t2, +1, o);
  out.down = table_residuals(p, t3, t2, -1, o);
  return out;
}

TableResiduals table_residuals(const PhysicalDrumMotorParams& params, const pwm_map::MotorPwmTable& t3,
                               const pwm_map::MotorPwmTable& t2, int dir, const IdentificationOptions& o) {
  const PhysicalDrumMotor m(params);
  const double s = dir > 0 ? 1.0 : -1.0;
  TableResiduals r;
  int c3p = 0, c3s = 0, c2 = 0;
  auto add = [](double& mx, double& sum, double e) {
    mx = std::max(mx, std::abs(e));
    sum += std::abs(e);
  };
  for (double tau : {o.torque_low, o.torque_high}) {
    const double j_load = load_inertia(o, tau);
    for (double n : speed_grid(o, true)) {
      const double pwm3 = row(t3, dir)(n, tau);
      add(r.steady_pwm_max, r.steady_pwm_mean, 100.0 * std::abs(m.steady_state_duty(n / kRadPerSecToRpm, dir, tau)) - pwm3);
      ++c3p;
      if (n == 0.0) continue;
      add(r.steady_speed_max, r.steady_speed_mean, s * m.steady_state_speed(s * pwm3 / 100.0, tau) * kRadPerSecToRpm - n);
      ++c3s;
      const double pwm2 = row(t2, dir)(n, tau);
      auto mean_rpm = [&](double pwm) {
        PhysicalDrumMotor copy = m;
        copy.reset();
        copy.step(s * pwm / 100.0, tau, o.transient_window, j_load);
        return s * copy.state().angle / o.transient_window * kRadPerSecToRpm;
      };
      add(r.transient_speed_max, r.transient_speed_mean, mean_rpm(pwm2) - n);
      add(r.transient_pwm_max, r.transient_pwm_mean, transient_pwm_for(m, dir, n, tau, j_load, o.transient_window) - pwm2);
      ++c2;
    }
  }
  r.steady_pwm_mean /= c3p;
  r.steady_speed_mean /= c3s;
  r.transient_speed_mean /= c2;
  r.transient_pwm_mean /= c2;
  return r;
}

}  // namespace servoflow::motor
