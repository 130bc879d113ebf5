// pwm_map.icasbot against Eq. (12) evaluated by hand from the tables' coefficients:
// PWM[%] = d n^3 + e n^2 + f n + a tau + b, n = |beta_dot| in rpm, per motor and direction.

#include <cmath>

#include "block_test.hpp"
#include "pwm_map/pwm_tables.hpp"

namespace servoflow::test {
namespace {

double eq12(const pwm_map::PwmPolynomial& p, double n, double tau) {
  return p.d * n * n * n + p.e * n * n + p.f * n + p.a * tau + p.b;
}
constexpr double kRpm = 60.0 / 6.283185307179586;

TEST(IcasbotPwm, SteadyStateIsEq12PerMotorAndDirection) {
  auto h = plugin_block("pwm_map.icasbot");
  h.configure("{regime: steady_state}");
  JointState drum = h.message<JointState>("drum_reference");
  fill(drum.velocity, {2.0, -1.5, 0.0, 3.0, -4.0, 1.0});
  h.set_input("drum_reference", drum);
  JointState tau = h.message<JointState>("motor_torque");
  fill(tau.effort, {0.03, 0.02, 0.0, 0.01, 0.04, 0.0});
  h.set_input("motor_torque", tau);
  ASSERT_TRUE(h.step(0.0, 1e-3).is_ok());
  EXPECT_EQ(h.allocations(), 0);
  const ActuatorCommand& ff = h.output<ActuatorCommand>("feedforward");
  for (int i = 0; i < 6; ++i) {
    const auto& t = pwm_map::kIcasbotTable3[static_cast<std::size_t>(i)];
    const double v = drum.velocity[i];
    const double percent = eq12(v >= 0 ? t.up : t.down, std::abs(v) * kRpm, tau.effort[i]);
    EXPECT_NEAR(ff.value[i], (v >= 0 ? 1 : -1) * percent / 100, 1e-12) << "motor " << i;
  }
}

TEST(IcasbotPwm, AutoUsesTable2RightAfterAStartAndTorqueZeroDropsTau) {
  auto h = plugin_block("pwm_map.icasbot");
  h.configure("{torque: zero, transient_duration: 0.2}", 0.01);
  EXPECT_FALSE(h.input_spec("motor_torque").required);
  JointState drum = h.message<JointState>("drum_reference");
  drum.velocity[0] = 2.0;
  const double n = 2.0 * kRpm;
  h.set_input("drum_reference", drum);
  ASSERT_TRUE(h.step(0.0, 0.01).is_ok());  // started from rest at t = 0: Table 2
  EXPECT_NEAR(h.output<ActuatorCommand>("feedforward").value[0], eq12(pwm_map::kIcasbotTable2[0].up, n, 0.0) / 100, 1e-12);
  h.set_input("drum_reference", drum);
  ASSERT_TRUE(h.step(0.3, 0.01).is_ok());  // after transient_duration: Table 3
  EXPECT_NEAR(h.output<ActuatorCommand>("feedforward").value[0], eq12(pwm_map::kIcasbotTable3[0].up, n, 0.0) / 100, 1e-12);
  EXPECT_NE(h.configure_error("{regime: steady_stat}").find("did you mean 'steady_state'?"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
