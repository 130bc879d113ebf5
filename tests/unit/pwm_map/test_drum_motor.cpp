// Tests of motor/drum_motor.hpp (header-only): here because they exercise it against the PWM map.
#include <motor/drum_motor.hpp>
#include <pwm_map/pwm_map.hpp>
#include <pwm_map/table_fit.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace servoflow;
using pwm_map::Direction;
using pwm_map::PwmRegime;

namespace {

constexpr double kRpm = 2.0 * M_PI / 60.0;  // rad/s per rpm
constexpr double kR = 0.015, kG = 9.81;

// Brings the drum to a turning state in `dir` with a short full-duty kick (so the start-up dead
// band does not hold it), then applies `duty` for `seconds`.
void run_moving(motor::DrumMotor& m, int dir, double duty, double load, double seconds) {
  m.reset();
  m.step(0.6 * dir, load, 0.05);
  m.step(duty, load, seconds);
}

}  // namespace

TEST(DrumMotor, SteadyStateInvertsTable3Exactly) {
  const pwm_map::PwmMap map;
  double worst_sim = 0.0, worst_inv = 0.0;
  for (int i = 0; i < 6; ++i) {
    motor::DrumMotor m(motor::icasbot_drum_motor_params(i));
    for (int dir : {+1, -1})
      for (double tau : {0.0294, 0.045, 0.0676})
        for (double n : {5.0, 20.0, 40.0}) {
          const double w = dir * n * kRpm;
          const auto cmd = map.evaluate(static_cast<std::size_t>(i), w, tau, PwmRegime::kSteadyState);
          ASSERT_FALSE(cmd.clamped());
          worst_inv = std::max(worst_inv, std::abs(m.steady_state_speed(cmd.signed_fraction, tau) - w));
          run_moving(m, dir, cmd.signed_fraction, tau, 4.0);
          EXPECT_FALSE(m.state().stuck) << "motor " << i + 1 << " n " << n << " dir " << dir;
          worst_sim = std::max(worst_sim, std::abs(m.state().speed - w));
        }
  }
  EXPECT_LT(worst_inv, 1e-10);
  EXPECT_LT(worst_sim, 1e-6);
  std::printf("Table 3 inversion: |inverse - n| %.3g rad/s, |simulated - n| %.3g rad/s (after 4 s)\n", worst_inv,
              worst_sim);
}

TEST(DrumMotor, CalibrationSweepOnTheSimMotorGivesBackTable3) {
  // Section 4.1 on the sim motor: steady speeds at a PWM sweep with 200 g and 460 g, then Eq. 14-17.
  double worst_rel = 0.0;
  for (int i = 0; i < 6; ++i) {
    const auto params = motor::icasbot_drum_motor_params(i);
    motor::DrumMotor m(params);
    for (int dir : {+1, -1}) {
      const pwm_map::PwmPolynomial& truth = dir > 0 ? params.steady_state.up : params.steady_state.down;
      std::vector<pwm_map::LoadSweep> sweeps;
      for (double tau : {0.0294, 0.0676}) {
        pwm_map::LoadSweep s;
        s.torque = tau;
        for (double target = 4.0; target <= 48.0; target += 4.0) {
          const double pwm = truth(target, tau);  // PWM levels, then measure the speed they give
          run_moving(m, dir, dir * pwm / 100.0, tau, 4.0);
          s.samples.push_back({std::abs(m.state().speed) / kRpm, pwm});
        }
        sweeps.push_back(s);
      }
      const auto fit = pwm_map::fit_pwm_equation(sweeps);
      const double got[5] = {fit.equation.d, fit.equation.e, fit.equation.f, fit.equation.a, fit.equation.b};
      const double want[5] = {truth.d, truth.e, truth.f, truth.a, truth.b};
      for (int k = 0; k < 5; ++k) worst_rel = std::max(worst_rel, std::abs(got[k] - want[k]) / std::abs(want[k]));
    }
  }
  EXPECT_LT(worst_rel, 1e-5);
  std::printf("calibration sweep on sim motor -> Table 3: worst relative coefficient error %.3g\n", worst_rel);
}

TEST(DrumMotor, StartUpDeadBandIsTheTable2Intercept) {
  const auto params = motor::icasbot_drum_motor_params(0);
  for (double tau : {0.0294, 0.0676}) {
    const double up_start = params.start_up.up(0.0, tau);      // Table 2 intercept, %
    const double up_hold = params.steady_state.up(0.0, tau);   // Table 3 intercept, %
    ASSERT_GT(up_start, up_hold);
    motor::DrumMotor m(params);
    m.step((up_start - 0.01) / 100.0, tau, 1.0);
    EXPECT_TRUE(m.state().stuck);
    EXPECT_EQ(m.state().angle, 0.0);
    m.step((up_start + 0.01) / 100.0, tau, 0.5);
    EXPECT_FALSE(m.state().stuck);
    EXPECT_GT(m.state().speed, 0.0);
    // Once turning it keeps turning below the start threshold (hysteresis), and stops below Table 3's.
    const double between = 0.5 * (up_start + up_hold) / 100.0;
    m.step(between, tau, 2.0);
    EXPECT_FALSE(m.state().stuck);
    EXPECT_NEAR(m.state().speed, m.steady_state_speed(between, tau), 1e-6);
    m.step((up_hold - 0.5) / 100.0, tau, 2.0);
    EXPECT_TRUE(m.state().stuck);
    const double down_start = params.start_up.down(0.0, tau);
    m.step(-(down_start - 0.01) / 100.0, tau, 1.0);
    EXPECT_TRUE(m.state().stuck);
    m.step(-(down_start + 0.01) / 100.0, tau, 0.5);
    EXPECT_LT(m.state().speed, 0.0);
  }
}

TEST(DrumMotor, TimeConstantMatchesTheLinearisedTable) {
  // Near a moving equilibrium the drum is first order with tau_m = J a / (dP/dn * 60 / 2 pi).
  for (int dir : {+1, -1}) {
    const auto params = motor::icasbot_drum_motor_params(0);
    const auto& c = dir > 0 ? params.steady_state.up : params.steady_state.down;
    const double load = 0.0294, n0 = 10.0;
    motor::DrumMotor m(params);
    const double duty0 = dir * c(n0, load) / 100.0;
    run_moving(m, dir, duty0, load, 3.0);
    const double w0 = m.state().speed;
    const double duty1 = duty0 + dir * 0.001;  // +0.1 % PWM
    const double w1 = m.steady_state_speed(duty1, load);
    double t = 0.0;
    while (std::abs(m.state().speed - w0) < (1.0 - std::exp(-1.0)) * std::abs(w1 - w0) && t < 1.0) {
      m.step(duty1, load, 1e-4);
      t += 1e-4;
    }
    const double expected = params.inertia * std::abs(c.a) / (c.speed_slope(n0) * 60.0 / (2.0 * M_PI));
    EXPECT_NEAR(t, expected, 0.02 * expected);
    std::printf("time constant at %.0f rpm, %s: simulated %.4f s, linearised %.4f s (at rest: %.4f s)\n", n0,
                dir > 0 ? "up" : "down", t, expected,
                params.inertia * std::abs(c.a) / (c.f * 60.0 / (2.0 * M_PI)));
  }
}

TEST(DrumMotor, StartFromRestRoughlyMatchesTable2) {
  // Reading of Table 2: the speed measured over the first 0.2 s control step after a start from
  // rest, i.e. the mean speed (angle / 0.2 s). A hanging mass adds m r^2 to the drum inertia.
  double se = 0.0, ratio = 0.0, worst = 0.0;
  int count = 0;
  for (int i = 0; i < 6; ++i) {
    const auto params = motor::icasbot_drum_motor_params(i);
    for (int dir : {+1, -1})
      for (double mass : {0.2, 0.46})
        for (double n2 = 5.0; n2 <= 45.0; n2 += 5.0) {
          const double tau = kR * mass * kG;
          const double pwm = (dir > 0 ? params.start_up.up : params.start_up.down)(n2, tau);
          motor::DrumMotor m(params);
          m.step(dir * pwm / 100.0, tau, 0.2, mass * kR * kR);
          const double mean_rpm = std::abs(m.state().angle) / 0.2 / kRpm;
          se += (mean_rpm - n2) * (mean_rpm - n2);
          ratio += mean_rpm / n2;
          worst = std::max(worst, std::abs(mean_rpm - n2));
          ++count;
        }
  }
  const double rms = std::sqrt(se / count);
  ratio /= count;
  std::printf("start from rest vs Table 2 (%d points): rms %.2f rpm, worst %.2f rpm, mean ratio %.3f\n", count, rms,
              worst, ratio);
  EXPECT_LT(rms, 8.0);
  EXPECT_NEAR(ratio, 1.0, 0.1);
}

TEST(DrumMotor, PlantMismatchScalesTheRequiredPwm) {
  auto params = motor::icasbot_drum_motor_params(3);
  params.plant_mismatch = 1.2;
  motor::DrumMotor weak(params);
  const motor::DrumMotor nominal(motor::icasbot_drum_motor_params(3));
  const double duty = 0.2;
  EXPECT_NEAR(weak.steady_state_speed(1.2 * duty, 0.04), nominal.steady_state_speed(duty, 0.04), 1e-12);
  EXPECT_LT(weak.steady_state_speed(duty, 0.04), nominal.steady_state_speed(duty, 0.04));
}

TEST(DrumMotor, RejectsBadParameters) {
  auto p = motor::icasbot_drum_motor_params(0);
  p.inertia = 0.0;
  EXPECT_THROW(motor::DrumMotor{p}, std::invalid_argument);
  p = motor::icasbot_drum_motor_params(0);
  p.steady_state.up.f = -1.0;  // PWM falling with speed: not invertible
  EXPECT_THROW(motor::DrumMotor{p}, std::invalid_argument);
  EXPECT_THROW(motor::icasbot_drum_motor_params(6), std::invalid_argument);
  // A NaN duty acts as zero duty: the drum keeps its state and stays finite.
  motor::DrumMotor m(motor::icasbot_drum_motor_params(0));
  m.step(0.5, 0.03, 0.2);
  m.step(std::nan(""), 0.03, 0.5);
  EXPECT_TRUE(std::isfinite(m.state().angle));
  EXPECT_TRUE(m.state().stuck);  // zero duty: decelerated and held
}
