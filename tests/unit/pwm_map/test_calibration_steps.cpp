// pwm_map/calibration_steps.hpp: splitting a recorded command into steps, the mean speeds of a
// step from the drum angle, and the selection of points for the fit; plus the hanging-load drum
// (motor/hanging_load_drum.hpp) the calibration plant is made of.
#include <motor/hanging_load_drum.hpp>
#include <pwm_map/calibration_steps.hpp>
#include <pwm_map/pwm_map.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

using namespace servoflow;
using pwm_map::Direction;
using pwm_map::PwmRegime;

namespace {

constexpr double kRpm = 2.0 * M_PI / 60.0;

std::vector<std::int64_t> times(std::size_t n, std::int64_t dt_ns) {
  std::vector<std::int64_t> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = static_cast<std::int64_t>(i) * dt_ns;
  return t;
}

}  // namespace

TEST(CalibrationSteps, SegmentsRunsOfEqualNonZeroCommands) {
  //            0    1    2    3     4     5    6    7    8    9
  const std::vector<double> u = {0.0, 0.2, 0.2, 0.0, -0.1, -0.1, 0.3, 0.0, 0.4, 0.4};
  const auto t = times(u.size(), 10'000'000);
  const auto s = pwm_map::segment_command_steps(t, u);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(s[0].begin, 1u);
  EXPECT_EQ(s[0].end, 3u);
  EXPECT_EQ(s[0].start_ns, 10'000'000);
  EXPECT_EQ(s[0].end_ns, 30'000'000);  // the first sample after the step: the duty held until then
  EXPECT_TRUE(s[0].from_rest);
  EXPECT_FALSE(s[0].truncated);
  EXPECT_EQ(s[1].duty, -0.1);
  EXPECT_TRUE(s[1].from_rest);
  EXPECT_EQ(s[2].duty, 0.3);
  EXPECT_FALSE(s[2].from_rest);  // -0.1 -> 0.3 with no rest between: a direction flip
  EXPECT_EQ(s[2].begin, s[1].end);
  EXPECT_TRUE(s[3].truncated);
  EXPECT_EQ(s[3].end_ns, -1);
  EXPECT_FALSE(pwm_map::segment_command_steps(t, std::vector<double>(u.size(), 0.5))[0].from_rest);  // non-zero at start
  EXPECT_TRUE(pwm_map::segment_command_steps(t, std::vector<double>(u.size(), 0.0)).empty());
}

TEST(CalibrationSteps, SegmentationRejectsBadSeries) {
  EXPECT_THROW(pwm_map::segment_command_steps({0, 1}, {0.0}), std::invalid_argument);
  EXPECT_THROW(pwm_map::segment_command_steps({0, 0}, {0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(pwm_map::segment_command_steps({0, 1}, {0.0, std::nan("")}), std::invalid_argument);
}

TEST(CalibrationSteps, MeanSpeedsAreAngleDifferencesOverTheWindows) {
  // A drum at rest until 0.5 s, then beta = w (t - t0) - w tau (1 - exp(-(t - t0) / tau)) (a
  // first-order start with time constant tau towards w), sampled at 100 Hz and quantised to
  // 2400 counts/rev; the step lasts 1.5 s. Closed forms of the two mean speeds:
  const double w = 3.0, tau = 0.08, t0 = 0.5, t1 = 2.0;
  const double res = 2.0 * M_PI / 2400.0;
  auto beta = [&](double t) { return t <= t0 ? 0.0 : w * (t - t0) - w * tau * (1.0 - std::exp(-(t - t0) / tau)); };
  const auto t = times(301, 10'000'000);
  std::vector<double> exact(t.size()), quantised(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    exact[i] = beta(t[i] * 1e-9);
    quantised[i] = std::floor(exact[i] / res) * res;
  }
  const double transient = (beta(t0 + 0.2) - beta(t0)) / 0.2;  // = w (1 - tau/0.2 (1 - e^-2.5))
  const double steady = (beta(t1) - beta(t1 - 0.5)) / 0.5;
  const auto e = pwm_map::measure_step(t, exact, t0, t1, 0.25);
  EXPECT_NEAR(e.transient_speed, transient, 1e-12);
  EXPECT_NEAR(e.transient_speed, w * (1.0 - tau / 0.2 * (1.0 - std::exp(-2.5))), 1e-12);
  EXPECT_NEAR(e.steady_speed, steady, 1e-12);
  EXPECT_NEAR(e.steady_speed, w, 2e-5);  // the start has decayed to w tau/W e^(-1/tau) = 1.8e-6 rad/s
  EXPECT_EQ(e.direction, 1);
  EXPECT_TRUE(e.at_rest_before);
  EXPECT_LT(std::abs(e.settle_change), 1e-5);
  EXPECT_GT(std::abs(pwm_map::measure_step(t, exact, t0, t0 + 0.5, 0.25).settle_change), 0.1);  // not settled yet
  // Quantisation: at most one count over each window.
  const auto q = pwm_map::measure_step(t, quantised, t0, t1, 0.25);
  EXPECT_LE(std::abs(q.transient_speed - transient), res / 0.2);
  EXPECT_LE(std::abs(q.steady_speed - steady), res / 0.5);
  // A drum still moving before the start is flagged; a step shorter than a window is refused.
  const auto moving = pwm_map::measure_step(t, exact, t0 + 0.3, t1, 0.25);
  EXPECT_FALSE(moving.at_rest_before);
  EXPECT_THROW(pwm_map::measure_step(t, exact, t0, t0 + 0.15, 0.25), std::invalid_argument);
  EXPECT_THROW(pwm_map::measure_step(t, exact, 2.5, 3.5, 0.25), std::invalid_argument);  // beyond the recording
  // Between samples the angle is interpolated linearly: a window ending mid-sample still works.
  const auto mid = pwm_map::measure_step(t, exact, t0, t1 - 0.005, 0.25);
  EXPECT_NEAR(mid.steady_speed, w, 1e-3);
}

TEST(CalibrationSteps, SelectionKeepsOneDirectionAndTheFitRange) {
  std::vector<pwm_map::CalibrationPoint> pts;
  auto add = [&](int ch, double tau, double duty, double rpm_transient, double rpm_steady) {
    pwm_map::CalibrationPoint p;
    p.channel = ch;
    p.torque = tau;
    p.speeds.duty = duty;
    p.speeds.direction = duty > 0 ? 1 : -1;
    p.speeds.transient_speed = rpm_transient * kRpm;
    p.speeds.steady_speed = rpm_steady * kRpm;
    pts.push_back(p);
  };
  add(0, 0.0294, 0.10, 0.0, 0.0);     // did not start
  add(0, 0.0294, 0.15, 8.0, 12.0);
  add(0, 0.0294, 0.30, 40.0, 60.0);   // steady beyond 50 rpm
  add(0, 0.0676, 0.20, 9.0, 14.0);
  add(0, 0.0294, -0.10, -20.0, -30.0);
  add(1, 0.0294, 0.15, 7.0, 11.0);    // another motor
  const auto up_ss = pwm_map::select_sweeps(pts, 0, Direction::kUp, PwmRegime::kSteadyState);
  ASSERT_EQ(up_ss.sweeps.size(), 2u);
  EXPECT_EQ(up_ss.sweeps[0].torque, 0.0294);  // sorted by torque
  ASSERT_EQ(up_ss.sweeps[0].samples.size(), 1u);
  EXPECT_NEAR(up_ss.sweeps[0].samples[0].speed_rpm, 12.0, 1e-12);
  EXPECT_NEAR(up_ss.sweeps[0].samples[0].pwm_percent, 15.0, 1e-12);
  EXPECT_EQ(up_ss.skipped_still, 1u);
  EXPECT_EQ(up_ss.skipped_fast, 1u);
  const auto up_tr = pwm_map::select_sweeps(pts, 0, Direction::kUp, PwmRegime::kTransient);
  EXPECT_EQ(up_tr.sweeps[0].samples.size(), 2u);  // 40 rpm is inside the range for the transient
  const auto down = pwm_map::select_sweeps(pts, 0, Direction::kDown, PwmRegime::kSteadyState);
  ASSERT_EQ(down.sweeps.size(), 1u);
  EXPECT_NEAR(down.sweeps[0].samples[0].speed_rpm, 30.0, 1e-12);  // a magnitude
  EXPECT_NEAR(down.sweeps[0].samples[0].pwm_percent, 10.0, 1e-12);
  // A lifting duty under which the drum turned downwards: the recording mixes directions.
  add(0, 0.0676, 0.12, -3.0, -4.0);
  try {
    pwm_map::select_sweeps(pts, 0, Direction::kUp, PwmRegime::kSteadyState);
    FAIL() << "accepted a drum turning against its command";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mixes directions"), std::string::npos) << e.what();
  }
}

TEST(HangingLoadDrum, TorqueTensionAndSteadyStateOfTheTables) {
  const motor::HangingLoad light{0.2, 0.015, 9.81}, heavy{0.46, 0.015, 9.81};
  EXPECT_NEAR(light.torque(), 0.0294, 1e-4);   // the paper's 0.0294 N*m (Section 4.1)
  EXPECT_NEAR(heavy.torque(), 0.0676, 2e-4);   // and 0.0676 N*m
  EXPECT_DOUBLE_EQ(light.inertia(), 0.2 * 0.015 * 0.015);
  const pwm_map::PwmMap map;
  for (const auto& load : {light, heavy})
    for (int dir : {+1, -1}) {
      motor::HangingLoadDrum d(motor::icasbot_drum_motor_params(2), load);
      const double w = dir * 20.0 * kRpm;
      const auto cmd = map.evaluate(2, w, load.torque(), PwmRegime::kSteadyState);
      d.step(0.6 * dir, 0.05);  // break away
      d.step(cmd.signed_fraction, 3.0);
      EXPECT_NEAR(d.state().speed, w, 1e-6);                 // Table 3 inverted at tau = r m g
      EXPECT_NEAR(d.tension(), load.mass * load.gravity, 1e-6);  // no acceleration left
      EXPECT_NEAR(d.lift(), load.radius * d.state().angle, 1e-15);
    }
  // While accelerating upward the cable carries more than m g: m (g + r beta_ddot).
  motor::HangingLoadDrum d(motor::icasbot_drum_motor_params(0), heavy);
  d.step(0.4, 0.01);
  EXPECT_GT(d.state().acceleration, 0.0);
  EXPECT_NEAR(d.tension(), 0.46 * (9.81 + 0.015 * d.state().acceleration), 1e-12);
  EXPECT_THROW(motor::HangingLoadDrum(motor::icasbot_drum_motor_params(0), motor::HangingLoad{0.0, 0.015, 9.81}),
               std::invalid_argument);
}
