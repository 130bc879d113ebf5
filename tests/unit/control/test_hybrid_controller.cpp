#include <control/hybrid_controller.hpp>
#include <motor/third_order_motor.hpp>

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>

namespace {

using servoflow::control::GainUnits;
using servoflow::control::HybridController;
using servoflow::control::HybridControllerConfig;
using servoflow::control::HybridControllerInput;
using servoflow::control::HybridControllerOutput;
using servoflow::control::HybridVariant;
using servoflow::motor::ThirdOrderMotor;
using Vector3 = Eigen::Vector3d;

HybridControllerConfig config_with(HybridVariant variant, GainUnits units) {
  HybridControllerConfig c;
  c.variant = variant;
  c.k_units = units;
  return c;
}

// Desired motion and a load torque that is not a function of the state, with derivatives.
struct Reference {
  Vector3 x_d;
  Vector3 x_d_dot;
  double tau;
  double tau_dot;
};
Reference reference_at(double t) {
  const double w = 3.0;
  Reference r;
  r.x_d << 0.4 * std::sin(w * t), 0.4 * w * std::cos(w * t), -0.4 * w * w * std::sin(w * t);
  r.x_d_dot << r.x_d(1), r.x_d(2), -0.4 * w * w * w * std::cos(w * t);
  r.tau = 20.0 + 5.0 * std::sin(2.0 * t);
  r.tau_dot = 10.0 * std::cos(2.0 * t);
  return r;
}

// Closed loop of one third-order motor (Eq. 13 with the load torque disturbance), controller
// evaluated at every RK4 stage. Returns the largest |θ - θd| and fills the final error.
double simulate_motor(const HybridController& ctrl, Vector3 x, double duration, Vector3* final_error,
                      double* peak_volts = nullptr) {
  const ThirdOrderMotor& motor = ctrl.motor();
  auto f = [&](double t, const Vector3& s) {
    const Reference r = reference_at(t);
    HybridControllerInput in;
    in.x = s;
    in.x_d = r.x_d;
    in.x_d_dot = r.x_d_dot;
    in.tau = r.tau;
    in.tau_dot = r.tau_dot;
    HybridControllerOutput out;
    ctrl.step(in, out);
    if (peak_volts) *peak_volts = std::max(*peak_volts, std::abs(out.volts));
    return motor.derivative(s, out.volts, r.tau, r.tau_dot);
  };
  const double h = 1e-5;
  const int steps = static_cast<int>(std::lround(duration / h));
  double worst = 0.0;
  for (int n = 0; n < steps; ++n) {
    const double t = n * h;
    const Vector3 k1 = f(t, x);
    const Vector3 k2 = f(t + 0.5 * h, x + 0.5 * h * k1);
    const Vector3 k3 = f(t + 0.5 * h, x + 0.5 * h * k2);
    const Vector3 k4 = f(t + h, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    worst = std::max(worst, std::abs(x(0) - reference_at((n + 1) * h).x_d(0)));
  }
  if (final_error) *final_error = reference_at(steps * h).x_d - x;
  return worst;
}

TEST(HybridController, ZeroInitialErrorGivesZeroTrackingError) {
  // Eq. (10)-(11) with d cancelled exactly: e(0) = 0 => e(t) = 0, for both gain readings.
  for (GainUnits units : {GainUnits::kInput, GainUnits::kVolts}) {
    const HybridController ctrl(config_with(HybridVariant::kHybrid, units));
    double peak = 0.0;
    const double worst = simulate_motor(ctrl, reference_at(0.0).x_d, 0.5, nullptr, &peak);
    std::cout << "[ hybrid   ] single motor, e(0)=0, k_units="
              << (units == GainUnits::kInput ? "u" : "volts") << ": max |e| = " << worst
              << " rad, peak " << peak << " V\n";
    EXPECT_LT(worst, 1e-10);
    EXPECT_LT(peak, 24.0);  // so the saturation never acted and the law is the linear one
  }
}

TEST(HybridController, InitialErrorDecaysAsTheClosedLoopMatrixExponential) {
  // Eq. (11): e(t) = exp((A - b kᵀ) t) e(0). Checked against Eigen's matrix exponential.
  const HybridController ctrl(config_with(HybridVariant::kHybrid, GainUnits::kInput));
  const Vector3 e0(0.01, -0.02, 0.3);
  const double t_end = 0.5;
  Vector3 e_end;
  simulate_motor(ctrl, reference_at(0.0).x_d - e0, t_end, &e_end);
  const Eigen::Matrix3d phi = (ctrl.closed_loop_matrix() * t_end).exp();
  const Vector3 expected = phi * e0;
  EXPECT_LT((e_end - expected).norm(), 1e-9 * (1.0 + expected.norm()));
  EXPECT_GT(expected.norm(), 1e-3);  // a non-trivial error is left to compare
}

TEST(HybridController, WithoutCancellationTheLoadTorqueLeavesAnError) {
  const HybridController full(config_with(HybridVariant::kHybrid, GainUnits::kVolts));
  const HybridController no_ct(config_with(HybridVariant::kNoComputedTorque, GainUnits::kVolts));
  const double e_full = simulate_motor(full, reference_at(0.0).x_d, 0.5, nullptr);
  const double e_no_ct = simulate_motor(no_ct, reference_at(0.0).x_d, 0.5, nullptr);
  // The uncancelled 20 N·m needs r R τ / Km = 2 V, which the 100 V/rad loop makes up with about
  // 2 V / 100 V/rad = 0.02 rad of error.
  EXPECT_GT(e_no_ct, 1e-3);
  EXPECT_LT(e_no_ct, 0.05);
  EXPECT_LT(e_full, 1e-10);
}

TEST(HybridController, TermsMatchTheTableIClosedForms) {
  HybridControllerInput in;
  in.x << 0.10, 0.50, 2.0;
  in.x_d << 0.12, 0.40, 3.0;
  in.x_d_dot << 0.40, 3.0, -7.0;
  in.tau = 30.0;
  in.tau_dot = -50.0;
  const Vector3 e = in.x_d - in.x;
  // Table I: ugain = 4000, a3 = [0, -5000, -110], -d3 = 400 τ + 4 τ̇.
  const double ff = (-7.0 + 5000.0 * 0.40 + 110.0 * 3.0) / 4000.0;
  const double ct = (400.0 * 30.0 + 4.0 * -50.0) / 4000.0;
  const double fb_volts = 100.0 * e(0) + 16.0 * e(1);

  const auto out_u = HybridController(config_with(HybridVariant::kHybrid, GainUnits::kInput))
                         .compute(in);
  EXPECT_NEAR(out_u.feedback, fb_volts / 4000.0, 1e-15);
  EXPECT_NEAR(out_u.feedforward, ff, 1e-12);
  EXPECT_NEAR(out_u.cancellation, ct, 1e-12);
  EXPECT_NEAR(out_u.volts_unsaturated, fb_volts / 4000.0 + ff + ct, 1e-12);
  EXPECT_DOUBLE_EQ(out_u.volts, out_u.volts_unsaturated);
  EXPECT_FALSE(out_u.saturated);

  struct Case {
    HybridVariant variant;
    bool ff;
    bool ct;
  };
  for (const Case c : {Case{HybridVariant::kHybrid, true, true},
                       Case{HybridVariant::kHybridMeasured, true, true},
                       Case{HybridVariant::kNoComputedTorque, true, false},
                       Case{HybridVariant::kNoFeedforward, false, true},
                       Case{HybridVariant::kStateFeedbackOnly, false, false}}) {
    const auto out = HybridController(config_with(c.variant, GainUnits::kVolts)).compute(in);
    const double expected = fb_volts + (c.ff ? ff : 0.0) + (c.ct ? ct : 0.0);
    EXPECT_NEAR(out.volts_unsaturated, expected, 1e-12) << static_cast<int>(c.variant);
  }
}

TEST(HybridController, SaturatesAtTheVoltageLimitAndFlagsIt) {
  HybridControllerConfig cfg = config_with(HybridVariant::kStateFeedbackOnly, GainUnits::kVolts);
  const HybridController ctrl(cfg);
  HybridControllerInput in;
  in.x_d(0) = 0.3;  // 30 V demanded
  auto out = ctrl.compute(in);
  EXPECT_NEAR(out.volts_unsaturated, 30.0, 1e-12);
  EXPECT_DOUBLE_EQ(out.volts, 24.0);
  EXPECT_TRUE(out.saturated);
  in.x_d(0) = -0.3;
  out = ctrl.compute(in);
  EXPECT_DOUBLE_EQ(out.volts, -24.0);
  EXPECT_TRUE(out.saturated);
  in.x_d(0) = 0.2;
  out = ctrl.compute(in);
  EXPECT_NEAR(out.volts, 20.0, 1e-12);
  EXPECT_FALSE(out.saturated);

  cfg.voltage_limit = std::numeric_limits<double>::infinity();
  in.x_d(0) = 10.0;
  out = HybridController(cfg).compute(in);
  EXPECT_NEAR(out.volts, 1000.0, 1e-9);
  EXPECT_FALSE(out.saturated);
}

TEST(HybridController, GainUnitsOnlyRescaleTheFeedback) {
  HybridControllerConfig a = config_with(HybridVariant::kHybrid, GainUnits::kInput);
  HybridControllerConfig b = config_with(HybridVariant::kHybrid, GainUnits::kVolts);
  b.k = a.k / 4000.0;  // the same law written in V per unit of state
  const HybridController ca(a);
  const HybridController cb(b);
  EXPECT_LT((ca.gains_input() - Vector3(100.0, 16.0, 0.0)).norm(), 1e-12);
  EXPECT_LT((cb.gains_input() - ca.gains_input()).norm(), 1e-12);
  HybridControllerInput in;
  in.x << 0.2, -1.0, 4.0;
  in.x_d_dot << 0.0, 0.0, 3.0;
  in.tau = 7.0;
  EXPECT_NEAR(ca.compute(in).volts, cb.compute(in).volts, 1e-14);
}

TEST(HybridController, RejectsBadConfig) {
  HybridControllerConfig c;
  c.voltage_limit = 0.0;
  EXPECT_THROW(HybridController{c}, std::invalid_argument);
  c = HybridControllerConfig{};
  c.k(1) = std::nan("");
  EXPECT_THROW(HybridController{c}, std::invalid_argument);
  c = HybridControllerConfig{};
  c.motor.Jm = 0.0;
  EXPECT_THROW(HybridController{c}, std::invalid_argument);
}

}  // namespace
