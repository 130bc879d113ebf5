// DualPid (Eq. 19) against hand-computed closed forms: each term on its own, the unit readings of
// the Table 4 gains, the torque trim's limit, and anti-windup of the speed integrator.
#include <control/dual_pid.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace servoflow::control;

namespace {

DualPidInput input(double angle_err, double speed_err, double tension_err = 0.0, double ff = 0.0) {
  DualPidInput in;
  in.angle_ref = 1.0 + angle_err;
  in.angle = 1.0;
  in.speed_ref = 2.0 + speed_err;
  in.speed = 2.0;
  in.tension_ref = 2.0 + tension_err;
  in.tension = 2.0;
  in.feedforward = ff;
  return in;
}

}  // namespace

TEST(DualPid, Eq18TermsWithTable4GainsInFractionPerRad) {
  DualPid pid{DualPidConfig{}};
  const double dt = 0.01;
  // P + I: kp e + ki e dt on the first step; D on the given speed error, not an angle difference.
  DualPidOutput o = pid.step(input(0.5, 0.0, 0.0, 0.1), dt);
  EXPECT_NEAR(o.output, 0.1 + 0.035 * 0.5 + 0.02 * 0.5 * dt, 1e-15);
  EXPECT_NEAR(o.speed_term, 0.035 * 0.5 + 0.02 * 0.5 * dt, 1e-15);
  EXPECT_EQ(o.torque_term, 0.0);
  pid.reset();
  o = pid.step(input(0.0, 3.0), dt);
  EXPECT_NEAR(o.output, 0.004 * 3.0, 1e-15);
  // The integral accumulates: after 100 steps of e = 0.5 at 0.01 s, ki * 0.5 * 1 s.
  pid.reset();
  for (int k = 0; k < 100; ++k) o = pid.step(input(0.5, 0.0), dt);
  EXPECT_NEAR(o.output, 0.035 * 0.5 + 0.02 * 0.5 * 1.0, 1e-12);
  EXPECT_FALSE(pid.torque_loop());
}

TEST(DualPid, GainUnitReadings) {
  const double deg = 180.0 / M_PI;
  DualPidConfig c;
  c.pwm_unit = PwmGainUnit::kPercent;
  c.angle_unit = AngleGainUnit::kDeg;
  EXPECT_NEAR(DualPid(c).kp_si(), 0.035 * 0.01 * deg, 1e-15);  // 0.035 %/deg = 0.0201 fraction/rad
  c.angle_unit = AngleGainUnit::kRad;
  EXPECT_NEAR(DualPid(c).ki_si(), 0.02 * 0.01, 1e-18);
  c.pwm_unit = PwmGainUnit::kFraction;
  c.angle_unit = AngleGainUnit::kDeg;
  EXPECT_NEAR(DualPid(c).kd_si(), 0.004 * deg, 1e-15);
  // Same error in rad, percent/deg gains: the output is what the converted gain gives.
  c.pwm_unit = PwmGainUnit::kPercent;
  DualPid pid(c);
  EXPECT_NEAR(pid.step(input(0.1, 0.0), 0.01).output, 0.035 * 0.01 * deg * 0.1 + 0.02 * 0.01 * deg * 0.1 * 0.01, 1e-15);
}

TEST(DualPid, TorqueLoopActsOnDrumTorqueAndIsLimited) {
  DualPidConfig c;
  c.kp = c.ki = c.kd = 0.0;
  c.torque_kp = 1.0;
  c.torque_ki = 2.0;
  c.torque_limit = 0.05;
  c.drum_radius = 0.015;
  DualPid pid(c);
  EXPECT_TRUE(pid.torque_loop());
  // T_d - T = 1 N -> r (T_d - T) = 0.015 N*m -> kp2 0.015 + ki2 0.015 dt.
  DualPidOutput o = pid.step(input(0.0, 0.0, 1.0), 0.01);
  EXPECT_NEAR(o.torque_term, 0.015 + 2.0 * 0.015 * 0.01, 1e-15);
  EXPECT_NEAR(o.output, o.torque_term, 1e-15);
  // A large tension error saturates the trim at its limit, and its integral stays inside it.
  for (int k = 0; k < 1000; ++k) o = pid.step(input(0.0, 0.0, 100.0), 0.01);
  EXPECT_NEAR(o.torque_term, 0.05, 1e-15);
  o = pid.step(input(0.0, 0.0, 0.0), 0.01);  // error gone: what is left is the integral, <= limit
  EXPECT_LE(o.torque_term, 0.05 + 1e-15);
  EXPECT_GT(o.torque_term, 0.0);
  // Sign: measured tension above desired lowers the duty (Eq. 19 as printed).
  pid.reset();
  EXPECT_LT(pid.step(input(0.0, 0.0, -0.5), 0.01).output, 0.0);
}

TEST(DualPid, OutputLimitsAndAntiWindup) {
  DualPidConfig c;
  c.kp = 0.0;
  c.ki = 1.0;
  c.kd = 0.0;
  DualPid pid(c);
  DualPidOutput o;
  // Feedforward already at the limit: the integrator must not wind up while saturated ...
  for (int k = 0; k < 500; ++k) o = pid.step(input(1.0, 0.0, 0.0, 1.0), 0.01);
  EXPECT_EQ(o.output, 1.0);
  EXPECT_TRUE(o.saturated);
  // ... so when the feedforward drops, the output follows at once instead of after unwinding 5 s.
  o = pid.step(input(0.0, 0.0, 0.0, 0.2), 0.01);
  EXPECT_LT(o.output, 0.3);
  // Lower limit too.
  o = pid.step(input(0.0, 0.0, 0.0, -3.0), 0.01);
  EXPECT_EQ(o.output, -1.0);
}

TEST(DualPid, NonFiniteInputFaultsWithZeroOutput) {
  DualPid pid{DualPidConfig{}};
  DualPidInput in = input(0.1, 0.1);
  in.speed = std::nan("");
  const DualPidOutput o = pid.step(in, 0.01);
  EXPECT_TRUE(o.fault);
  EXPECT_EQ(o.output, 0.0);
  EXPECT_TRUE(pid.step(input(0.1, 0.1), 0.0).fault);
}

TEST(DualPid, RejectsBadConfig) {
  DualPidConfig c;
  c.torque_limit = 0.0;
  EXPECT_THROW(DualPid{c}, std::invalid_argument);
  c = {};
  c.output_min = 1.0;
  c.output_max = -1.0;
  EXPECT_THROW(DualPid{c}, std::invalid_argument);
  c = {};
  c.drum_radius = -0.01;
  EXPECT_THROW(DualPid{c}, std::invalid_argument);
}
