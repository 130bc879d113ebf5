// The control family through the harness: each law against its closed form on a few steps, the
// enum parameters switching what they should, and no allocation in step().

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>

#include "block_test.hpp"
#include "motor/third_order_motor.hpp"

namespace servoflow::test {
namespace {

constexpr double kDt = 1e-3;

JointState joint(const BlockHarness& h, const std::string& port, std::initializer_list<double> position,
                 std::initializer_list<double> velocity = {}, std::initializer_list<double> acceleration = {}) {
  JointState m = h.message<JointState>(port);
  fill(m.position, position);
  fill(m.velocity, velocity);
  fill(m.acceleration, acceleration);
  return m;
}

double command(const BlockHarness& h, int i = 0) { return h.output<ActuatorCommand>("command").value[i]; }

// --- control.pid ---------------------------------------------------------------------------

TEST(Pid, ProportionalPlusIntegralIsTheRectangleRule) {
  auto h = plugin_block("control.pid");
  h.configure("{channels: 2, kp: 2.0, ki: 10.0}");
  h.activate();
  h.set_input("reference", joint(h, "reference", {1.0, -1.0}));
  h.set_input("measured", joint(h, "measured", {0.5, 0.0}));
  for (int k = 1; k <= 100; ++k) {
    ASSERT_TRUE(h.step((k - 1) * kDt, kDt).is_ok());
    ASSERT_EQ(h.allocations(), 0);
    // u_k = kp e + ki e k dt, e constant (the D term of a constant measurement is 0).
    EXPECT_NEAR(command(h, 0), 2.0 * 0.5 + 10.0 * 0.5 * k * kDt, 1e-12) << k;
    EXPECT_NEAR(command(h, 1), 2.0 * -1.0 + 10.0 * -1.0 * k * kDt, 1e-12) << k;
  }
}

TEST(Pid, RatesModeUsesTheMessagesRateFieldsOnTheFirstStep) {
  auto h = plugin_block("control.pid");
  h.configure("{kp: 0.0, kd: 0.3, derivative: rates}");
  h.set_input("reference", joint(h, "reference", {0.0}, {2.0}));
  h.set_input("measured", joint(h, "measured", {0.0}, {0.5}));
  ASSERT_TRUE(h.step(0.0, kDt).is_ok());
  EXPECT_NEAR(command(h), 0.3 * (2.0 - 0.5), 1e-12);
  // On measurement (the default) the first step has no derivative kick.
  auto m = plugin_block("control.pid");
  m.configure("{kp: 0.0, kd: 0.3}");
  m.set_input("reference", joint(m, "reference", {0.0}, {2.0}));
  m.set_input("measured", joint(m, "measured", {0.0}, {0.5}));
  ASSERT_TRUE(m.step(0.0, kDt).is_ok());
  EXPECT_EQ(command(m), 0.0);
}

TEST(Pid, VelocityControlTakesTheErrorOnVelocity) {
  auto h = plugin_block("control.pid");
  h.configure("{kp: 4.0, controlled: velocity}");
  h.set_input("reference", joint(h, "reference", {10.0}, {1.5}));
  h.set_input("measured", joint(h, "measured", {-3.0}, {1.0}));
  ASSERT_TRUE(h.step(0.0, kDt).is_ok());
  EXPECT_NEAR(command(h), 4.0 * 0.5, 1e-12);
}

TEST(Pid, ClampAntiWindupLeavesSaturationAtOnceNoneDoesNot) {
  // ki e dt = 0.1 per step; the output saturates at 1 after 10 steps. 15 steps of e = +1, then
  // one of e = -1: clamp stopped integrating at 1.0 and falls to 0.9; none integrated to 1.5
  // and is still at 1.4, saturated.
  for (const auto& [mode, expected] : {std::pair<const char*, double>{"clamp", 0.9}, {"none", 1.0}}) {
    auto h = plugin_block("control.pid");
    h.configure(std::string("{kp: 0.0, ki: 100.0, output_min: -1.0, output_max: 1.0, anti_windup: ") + mode + "}");
    h.set_input("reference", joint(h, "reference", {1.0}));
    h.set_input("measured", joint(h, "measured", {0.0}));
    for (int k = 0; k < 15; ++k) ASSERT_TRUE(h.step().is_ok());
    EXPECT_DOUBLE_EQ(command(h), 1.0) << mode;
    h.set_input("reference", joint(h, "reference", {-1.0}));
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_NEAR(command(h), expected, 1e-12) << mode;
  }
}

TEST(Pid, FeedforwardIsAddedAndZeroBeforeData) {
  auto h = plugin_block("control.pid");
  h.configure("{kp: 1.0}");
  EXPECT_FALSE(h.input_spec("feedforward").required);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(command(h), 0.0);  // reference and measured have no data
  h.set_input("reference", joint(h, "reference", {0.5}));
  h.set_input("measured", joint(h, "measured", {0.25}));
  ActuatorCommand ff = h.message<ActuatorCommand>("feedforward");
  ff.value[0] = 0.125;
  h.set_input("feedforward", ff);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_NEAR(command(h), 0.25 + 0.125, 1e-12);
}

TEST(Pid, BadChoicesAndRangesAreReportedWithTheirPlaceAndWhatIsValid) {
  auto h = plugin_block("control.pid");
  EXPECT_EQ(h.configure_error("{kp: 1.0, anti_windup: clmap}"),
            "<params>:1:24: error: node 'control.pid': key 'anti_windup': 'clmap' is not allowed; did you mean "
            "'clamp'? valid: clamp, back_calculation, none\n");
  EXPECT_EQ(h.configure_error("{channels: 17}"),
            "<params>:1:12: error: node 'control.pid': key 'channels': expected integer in [1, 16], found 17\n");
  EXPECT_EQ(h.configure_error("{derivative_filter_hz: -5}"),
            "<params>:1:24: error: node 'control.pid': key 'derivative_filter_hz': expected number >= 0 (Hz), found -5\n");
}

// --- control.hybrid ------------------------------------------------------------------------

double ugain(const motor::ThirdOrderMotorParams& p) { return p.r * p.Km / (p.Jm * p.L); }

TEST(Hybrid, StateFeedbackInVoltsIsKTimesTheError) {
  auto h = plugin_block("control.hybrid");
  h.configure("{variant: state_feedback_only, k_units: volts, k: [100, 16, 0.5]}");
  EXPECT_FALSE(h.input_spec("reference_rate").required);  // no feedforward in this variant
  EXPECT_FALSE(h.input_spec("load_torque").required);     // no cancellation
  h.set_input("reference", joint(h, "reference", {0.1, -0.2}, {0.2, 0.0}, {1.0, 0.0}));
  h.set_input("measured", joint(h, "measured", {0.05, -0.2}, {0.0, 0.1}, {0.0, 2.0}));
  ASSERT_TRUE(h.step(0.0, 1e-4).is_ok());
  EXPECT_EQ(h.allocations(), 0);
  EXPECT_NEAR(command(h, 0), 100 * 0.05 + 16 * 0.2 + 0.5 * 1.0, 1e-12);
  EXPECT_NEAR(command(h, 1), 16 * -0.1 + 0.5 * -2.0, 1e-12);
}

TEST(Hybrid, FeedforwardAndCancellationAreTheMotorsInverse) {
  const motor::ThirdOrderMotorParams p;  // the block's default motor (Table I)
  // x = x_d = 0: only the jerk feedforward θ⃛d / ugain is left.
  auto ff = plugin_block("control.hybrid");
  ff.configure("{variant: no_computed_torque, voltage_limit: 1e9}");
  ff.set_input("reference", ff.message<JointState>("reference"));
  ff.set_input("measured", ff.message<JointState>("measured"));
  JointState rate = ff.message<JointState>("reference_rate");
  rate.acceleration[0] = 3000.0;
  ff.set_input("reference_rate", rate);
  ASSERT_TRUE(ff.step(0.0, 1e-4).is_ok());
  EXPECT_NEAR(command(ff, 0), 3000.0 / ugain(p), 1e-9 * 3000.0 / ugain(p));
  // Cancellation of the load torque: r (R τ + L τ̇) / Km.
  auto ct = plugin_block("control.hybrid");
  ct.configure("{variant: no_feedforward, voltage_limit: 1e9}");
  ct.set_input("reference", ct.message<JointState>("reference"));
  ct.set_input("measured", ct.message<JointState>("measured"));
  JointState tau = ct.message<JointState>("load_torque");
  tau.effort[1] = 2.5;
  tau.velocity[1] = -40.0;
  ct.set_input("load_torque", tau);
  ASSERT_TRUE(ct.step(0.0, 1e-4).is_ok());
  EXPECT_NEAR(command(ct, 1), p.r * (p.R * 2.5 + p.L * -40.0) / p.Km, 1e-12);
  EXPECT_EQ(command(ct, 0), 0.0);
}

TEST(Hybrid, PolePlacementGivesThoseClosedLoopPoles) {
  auto h = plugin_block("control.hybrid");
  h.configure("{variant: state_feedback_only, poles: [[-20, 0], [-30, 10], [-30, -10]], voltage_limit: 1e12}");
  // Unit errors in θ, θ̇, θ̈ read the gains back in volts; on u they are ugain times that.
  Eigen::Vector3d k;
  for (int j = 0; j < 3; ++j) {
    JointState r = h.message<JointState>("reference");
    (j == 0 ? r.position : j == 1 ? r.velocity : r.acceleration)[0] = 1.0;
    h.set_input("reference", r);
    h.set_input("measured", h.message<JointState>("measured"));
    ASSERT_TRUE(h.step().is_ok());
    k[j] = command(h, 0) * ugain(motor::ThirdOrderMotorParams{});
  }
  const motor::ThirdOrderMotor m{motor::ThirdOrderMotorParams{}};
  const Eigen::Matrix3d closed = m.a() - m.b() * k.transpose();
  Eigen::EigenSolver<Eigen::Matrix3d> es(closed);
  std::vector<std::complex<double>> got(es.eigenvalues().data(), es.eigenvalues().data() + 3);
  for (std::complex<double> want : {std::complex<double>(-20, 0), {-30, 10}, {-30, -10}}) {
    double best = 1e300;
    for (const auto& g : got) best = std::min(best, std::abs(g - want));
    EXPECT_LT(best, 1e-6) << "pole " << want;
  }
}

TEST(Hybrid, GainsAreGivenOneWayOnly) {
  auto h = plugin_block("control.hybrid");
  EXPECT_NE(h.configure_error("{k: [1, 2, 3], poles: [[-1, 0], [-2, 0], [-3, 0]]}")
                .find("configure failed: give at most one of k, poles and lqr"),
            std::string::npos);
  EXPECT_EQ(h.configure_error("{k: [1, 2]}"),
            "<params>:1:5: error: node 'control.hybrid': key 'k': expected 3 numbers or none, found 2\n");
  EXPECT_NE(h.configure_error("{variant: hybird}").find("did you mean 'hybrid'?"), std::string::npos);
}

// --- control.dual_pid ----------------------------------------------------------------------

TEST(DualPid, Eq18OnTheFirstStep) {
  // PWM = PWM_f + kd (β̇d - β̇) + kp (βd - β) + ki e dt (rectangle rule), fraction per rad.
  for (const auto& [units, scale] :
       {std::pair<const char*, double>{"{pwm: fraction, angle: rad}", 1.0}, {"{pwm: percent, angle: deg}", 0.01 * 180.0 / M_PI}}) {
    auto h = plugin_block("control.dual_pid");
    h.configure(std::string("{channels: 2, kp: 0.1, ki: 0.5, kd: 0.02, pid_units: ") + units + "}");
    EXPECT_FALSE(h.input_spec("tension_reference").required);  // the torque loop is off
    h.set_input("drum_reference", joint(h, "drum_reference", {0.3, 0.0}, {1.0, 0.0}));
    h.set_input("measured", joint(h, "measured", {0.1, 0.0}, {0.5, 0.0}));
    ActuatorCommand ff = h.message<ActuatorCommand>("feedforward");
    ff.value[0] = 0.05;
    h.set_input("feedforward", ff);
    ASSERT_TRUE(h.step(0.0, kDt).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    EXPECT_NEAR(command(h, 0), 0.05 + scale * (0.1 * 0.2 + 0.5 * 0.2 * kDt + 0.02 * 0.5), 1e-12) << units;
    EXPECT_EQ(command(h, 1), 0.0);
  }
}

TEST(DualPid, TorqueLoopTrimsByRTimesTheTensionError) {
  auto h = plugin_block("control.dual_pid");
  h.configure("{channels: 1, kp: 0.0, ki: 0.0, kd: 0.0, torque: {kp: 1.0, limit: 0.1}, drum_radius: 0.015}");
  EXPECT_TRUE(h.input_spec("tension_reference").required);
  JointState m = h.message<JointState>("measured");
  m.effort[0] = 8.0;
  h.set_input("measured", m);
  h.set_input("drum_reference", h.message<JointState>("drum_reference"));
  JointState td = h.message<JointState>("tension_reference");
  td.effort[0] = 10.0;
  h.set_input("tension_reference", td);
  ASSERT_TRUE(h.step(0.0, kDt).is_ok());
  EXPECT_NEAR(command(h), 1.0 * 0.015 * (10.0 - 8.0), 1e-12);
  td.effort[0] = 100.0;  // the trim is bounded by torque.limit
  h.set_input("tension_reference", td);
  ASSERT_TRUE(h.step(kDt, kDt).is_ok());
  EXPECT_NEAR(command(h), 0.1, 1e-12);
}

// --- control.constant ----------------------------------------------------------------------

TEST(Constant, ValueOnOneChannelInsideTheWindow) {
  auto h = plugin_block("control.constant");
  h.configure("{channels: 3, channel: 1, value: 0.5, start_time: 0.1, duration: 0.2}", 0.01);
  for (const auto& [t, inside] : {std::pair<double, bool>{0.0, false}, {0.09, false}, {0.1, true}, {0.2, true},
                                  {0.29, true}, {0.3, false}, {1.0, false}}) {
    ASSERT_TRUE(h.step(t, 0.01).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    EXPECT_EQ(command(h, 0), 0.0) << t;
    EXPECT_EQ(command(h, 1), inside ? 0.5 : 0.0) << t;
    EXPECT_EQ(command(h, 2), 0.0) << t;
  }
}

TEST(Constant, PerChannelValuesAndTheirChecks) {
  auto h = plugin_block("control.constant");
  h.configure("{channels: 2, values: [0.25, -0.75]}");
  ASSERT_TRUE(h.step(0.0, kDt).is_ok());
  EXPECT_EQ(command(h, 0), 0.25);
  EXPECT_EQ(command(h, 1), -0.75);
  EXPECT_NE(h.configure_error("{channels: 2, values: [1, 2, 3]}").find("key 'values': expected 2 (channels) numbers or none, found 3"),
            std::string::npos);
  EXPECT_NE(h.configure_error("{channels: 2, channel: 2}").find("channel 2 does not exist: valid 0..1 or -1 for all"),
            std::string::npos);
}

// --- control.pwm_sweep ---------------------------------------------------------------------

TEST(PwmSweep, LevelsInterleavedWithRestsAsDesigned) {
  auto h = plugin_block("control.pwm_sweep");
  h.configure("{channels: 2}", 0.01);
  // Up 0.08..0.52 by 0.01 (45 levels), down 0.04..0.32 by 0.005 (57); each 2.5 s + 0.5 s rest
  // after a 0.5 s delay: 0.5 + 102 x 3 = 306.5 s.
  ASSERT_FALSE(h.log().empty());
  EXPECT_NE(h.log().front().find("102 steps (45 up, 57 down), 306.5 s"), std::string::npos) << h.log().front();
  auto duty_at = [&](double t) {
    EXPECT_TRUE(h.step(t, 0.01).is_ok());
    EXPECT_EQ(h.allocations(), 0);
    EXPECT_EQ(command(h, 0), command(h, 1));
    return command(h, 0);
  };
  EXPECT_EQ(duty_at(0.0), 0.0);          // start delay
  EXPECT_DOUBLE_EQ(duty_at(0.5), 0.08);  // first up level
  EXPECT_DOUBLE_EQ(duty_at(2.99), 0.08);
  EXPECT_EQ(duty_at(3.2), 0.0);           // rest
  EXPECT_DOUBLE_EQ(duty_at(3.5), -0.04);  // first down level
  EXPECT_NEAR(duty_at(6.6), 0.09, 1e-12); // second up level
  EXPECT_EQ(duty_at(400.0), 0.0);         // after the sweep
}

TEST(PwmSweep, UpOnlyInPercent) {
  auto h = plugin_block("control.pwm_sweep");
  h.configure("{channels: 1, directions: up, unit: '%', start_delay: 0, up: {from: 0.1, to: 0.3, increment: 0.1}}", 0.01);
  EXPECT_EQ(h.output_spec("command").unit, "%");
  EXPECT_NEAR((h.step(0.0, 0.01), command(h)), 10.0, 1e-9);
  EXPECT_NEAR((h.step(3.0, 0.01), command(h)), 20.0, 1e-9);  // the next level up: no down levels
  EXPECT_NEAR((h.step(6.0, 0.01), command(h)), 30.0, 1e-9);
}

// --- control.relay -------------------------------------------------------------------------

TEST(Relay, SwitchesOutsideTheHysteresisBandOnly) {
  auto h = plugin_block("control.relay");
  h.configure("{channels: 2, channel: 1, amplitude: 1.0, hysteresis: 0.1, bias: 0.2, output_unit: V}");
  h.activate();
  const double expected[][2] = {{0.5, 1.2}, {0.05, 1.2}, {-0.05, 1.2}, {-0.2, -0.8}, {0.05, -0.8}, {0.15, 1.2}};
  for (const auto& [error, out] : expected) {
    h.set_input("reference", joint(h, "reference", {0.0, error}));
    h.set_input("measured", joint(h, "measured", {5.0, 0.0}));
    ASSERT_TRUE(h.step().is_ok());
    EXPECT_EQ(h.allocations(), 0);
    EXPECT_DOUBLE_EQ(command(h, 1), out) << "error " << error;
    EXPECT_DOUBLE_EQ(command(h, 0), 0.2) << "channel 0 does not relay";
  }
}

TEST(Relay, VelocityAndLimits) {
  auto h = plugin_block("control.relay");
  h.configure("{amplitude: 2.0, controlled: velocity, output_min: -1.5, output_max: 1.5}");
  h.set_input("reference", joint(h, "reference", {-100.0}, {1.0}));  // position error ignored
  h.set_input("measured", joint(h, "measured", {0.0}, {0.0}));
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_DOUBLE_EQ(command(h), 1.5);
  EXPECT_NE(h.configure_error("{amplitude: 0}").find("key 'amplitude': expected number > 0, found 0"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
