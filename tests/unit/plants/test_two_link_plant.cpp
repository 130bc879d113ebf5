#include <control/hybrid_controller.hpp>
#include <plants/two_link_plant.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using servoflow::control::GainUnits;
using servoflow::control::HybridController;
using servoflow::control::HybridControllerConfig;
using servoflow::control::HybridControllerInput;
using servoflow::control::HybridControllerOutput;
using servoflow::control::HybridVariant;
using servoflow::dynamics::MassModel;
using servoflow::plants::TwoLinkPlant;
using servoflow::plants::TwoLinkPlantConfig;
using State = servoflow::plants::TwoLinkPlantState;
using Outputs = servoflow::plants::TwoLinkPlantOutputs;
using Vector2 = Eigen::Vector2d;

// The paper's trajectory θd = a - a cos(π t / T) on both joints, optionally held at 2a after T.
struct Sample {
  Vector2 q, qd, qdd, qddd;
};
Sample cosine_trajectory(double t, bool hold_after_end, double a = 0.5, double duration = 1.0) {
  Sample s;
  if (hold_after_end && t > duration) {
    s.q.setConstant(2.0 * a);
    s.qd.setZero();
    s.qdd.setZero();
    s.qddd.setZero();
    return s;
  }
  const double w = M_PI / duration;
  s.q.setConstant(a - a * std::cos(w * t));
  s.qd.setConstant(a * w * std::sin(w * t));
  s.qdd.setConstant(a * w * w * std::cos(w * t));
  s.qddd.setConstant(-a * w * w * w * std::sin(w * t));
  return s;
}

struct RunResult {
  Vector2 max_error = Vector2::Zero();  // max |q - qd| per joint, rad
  double peak_volts = 0.0;              // largest |v| applied (after saturation)
  double peak_volts_unsaturated = 0.0;
  bool saturated = false;
};

// Closed loop: plant + one hybrid controller per joint, controller evaluated at every RK4
// stage (continuous-time control). `measured_torque` selects where τ, τ̇ come from: Eq. (22) on
// the desired trajectory, or the arm dynamics at the measured q, q̇, q̈ (the jerk, which no
// sensor gives, is taken from the trajectory).
RunResult run_closed_loop(const TwoLinkPlant& plant, const HybridController& ctrl, State s,
                          double duration, bool hold_after_end, bool measured_torque) {
  const auto& arm = plant.arm();
  RunResult res;
  auto policy = [&](double t, const State& st, const Outputs& o) {
    const Sample d = cosine_trajectory(t, hold_after_end);
    Vector2 tau, tau_dot;
    if (measured_torque) {
      tau = arm.inverse_dynamics(st.q, st.qd, o.qdd);
      tau_dot = arm.inverse_dynamics_derivative(st.q, st.qd, o.qdd, d.qddd);
    } else {
      tau = arm.inverse_dynamics(d.q, d.qd, d.qdd);
      tau_dot = arm.inverse_dynamics_derivative(d.q, d.qd, d.qdd, d.qddd);
    }
    Vector2 v;
    for (int j = 0; j < 2; ++j) {
      HybridControllerInput in;
      in.x = plant.motor_state(st, o, j);
      in.x_d << d.q(j), d.qd(j), d.qdd(j);
      in.x_d_dot << d.qd(j), d.qdd(j), d.qddd(j);
      in.tau = tau(j);
      in.tau_dot = tau_dot(j);
      HybridControllerOutput out;
      ctrl.step(in, out);
      v(j) = out.volts;
      res.peak_volts = std::max(res.peak_volts, std::abs(out.volts));
      res.peak_volts_unsaturated =
          std::max(res.peak_volts_unsaturated, std::abs(out.volts_unsaturated));
      res.saturated = res.saturated || out.saturated;
    }
    return v;
  };
  const double h = plant.step_size();
  const long steps = std::lround(duration / h);
  for (long n = 0; n < steps; ++n) {
    plant.step_closed_loop(s, n * h, h, policy);
    const Sample d = cosine_trajectory((n + 1) * h, hold_after_end);
    res.max_error = res.max_error.cwiseMax((s.q - d.q).cwiseAbs());
  }
  return res;
}

HybridControllerConfig controller_config(HybridVariant variant, GainUnits units) {
  HybridControllerConfig c;  // Table I motor, k = [100, 16, 0], ±24 V
  c.variant = variant;
  c.k_units = units;
  return c;
}

// --- plant on its own --------------------------------------------------------------------------

TEST(TwoLinkPlant, LoadTorqueIsTheArmInverseDynamics) {
  const TwoLinkPlant plant{TwoLinkPlantConfig{}};
  State s;
  s.q << 0.3, -0.8;
  s.qd << 1.2, -0.4;
  s.i << 15.0, -4.0;
  const Outputs o = plant.outputs(s);
  EXPECT_LT((o.tau - plant.arm().inverse_dynamics(s.q, s.qd, o.qdd)).norm(), 1e-12);
  // And the rotor balance (Jm/r²) q̈ + (Bm/r²) q̇ = (Km/r) i - τ on each joint (Table I:
  // Jm/r² = 0.25 kg·m², Bm/r² = 2.5 N·m·s/rad, Km/r = 1 N·m/A).
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(0.25 * o.qdd(j) + 2.5 * s.qd(j), 1.0 * s.i(j) - o.tau(j), 1e-12);
  }
}

TEST(TwoLinkPlant, RestStateIsAnEquilibriumUnderTheHoldingVoltage) {
  const TwoLinkPlant plant{TwoLinkPlantConfig{}};
  const Vector2 q0(0.2, 0.5);
  State s = plant.rest_state(q0);
  // At rest di/dt = 0 requires v = R i; gravity at the paper's arm needs tens of amps.
  const Vector2 v = 0.1 * s.i;
  EXPECT_GT(s.i(0), 10.0);
  for (int n = 0; n < 10000; ++n) plant.step(s, v);
  EXPECT_LT((s.q - q0).norm(), 1e-12);
  EXPECT_LT(s.qd.norm(), 1e-12);
}

// Eq. (17) along a simulated open-loop motion: θ⃛ (from finite differences of the plant's
// q̈) must equal row 3 of A x + b u + d with τ, τ̇ taken from the plant's own load torque.
TEST(TwoLinkPlant, EachJointObeysTheThirdOrderMotorEquation) {
  const TwoLinkPlant plant{TwoLinkPlantConfig{}};
  const double h = 1e-5;
  auto voltage = [](double t) { return Vector2(3.0 + 2.0 * std::sin(7.0 * t), -1.0 + std::cos(5.0 * t)); };
  State s = plant.rest_state(Vector2(0.0, 0.3));
  std::vector<Outputs> o;
  std::vector<State> st;
  const int steps = 30000;
  for (int n = 0; n <= steps; ++n) {
    st.push_back(s);
    o.push_back(plant.outputs(s));
    plant.step_closed_loop(s, n * h, h, [&](double t, const State&, const Outputs&) { return voltage(t); });
  }
  double worst = 0.0;
  for (int n = 1000; n < steps; n += 997) {
    for (int j = 0; j < 2; ++j) {
      const double jerk = (o[n + 1].qdd(j) - o[n - 1].qdd(j)) / (2.0 * h);
      const double tau_dot = (o[n + 1].tau(j) - o[n - 1].tau(j)) / (2.0 * h);
      const Eigen::Vector3d x = plant.motor_state(st[n], o[n], j);
      const double model =
          plant.motor(j).derivative(x, voltage(n * h)(j), o[n].tau(j), tau_dot)(2);
      worst = std::max(worst, std::abs(jerk - model) / (1.0 + std::abs(jerk)));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

// load_torque_rate() against central differences of the plant's own τ and q̈ along an
// open-loop motion under a constant voltage, and the jerk against the third-order motor
// equation (row 3 of A x + b u + d with that τ̇), an independent route to the same number.
TEST(TwoLinkPlant, LoadTorqueRateMatchesDifferencesAndMotorEquation) {
  const TwoLinkPlant plant{TwoLinkPlantConfig{}};
  const double h = 1e-5;
  const Vector2 v(6.0, -2.5);
  State s = plant.rest_state(Vector2(0.1, 0.4));
  std::vector<State> st;
  for (int n = 0; n <= 4000; ++n) {
    st.push_back(s);
    plant.step(s, v, h);
  }
  double worst_tau = 0.0, worst_jerk = 0.0, worst_motor = 0.0;
  for (int n = 100; n < 4000; n += 389) {
    Vector2 jerk;
    const Vector2 tau_dot = plant.load_torque_rate(st[n], v, &jerk);
    const Outputs prev = plant.outputs(st[n - 1]);
    const Outputs next = plant.outputs(st[n + 1]);
    const Outputs now = plant.outputs(st[n]);
    const Vector2 tau_dot_fd = (next.tau - prev.tau) / (2.0 * h);
    const Vector2 jerk_fd = (next.qdd - prev.qdd) / (2.0 * h);
    worst_tau = std::max(worst_tau, (tau_dot - tau_dot_fd).cwiseAbs().maxCoeff() / (1.0 + tau_dot_fd.norm()));
    worst_jerk = std::max(worst_jerk, (jerk - jerk_fd).cwiseAbs().maxCoeff() / (1.0 + jerk_fd.norm()));
    for (int j = 0; j < 2; ++j) {
      const double model = plant.motor(j).derivative(plant.motor_state(st[n], now, j), v(j), now.tau(j), tau_dot(j))(2);
      worst_motor = std::max(worst_motor, std::abs(model - jerk(j)) / (1.0 + std::abs(jerk(j))));
    }
  }
  // Central differences at h = 10 µs leave O(h²) truncation error (~1e-6 relative on the jerk,
  // whose own rate is set by the 100 1/s electrical pole); the motor identity is exact.
  EXPECT_LT(worst_tau, 1e-5);
  EXPECT_LT(worst_jerk, 1e-5);
  EXPECT_LT(worst_motor, 1e-12);
  // At rest under the holding voltage nothing moves, so τ̇ = 0.
  const State rest = plant.rest_state(Vector2(0.2, 0.5));
  EXPECT_LT(plant.load_torque_rate(rest, 0.1 * rest.i).norm(), 1e-9);
}

TEST(TwoLinkPlant, Rk4ConvergesAtFourthOrder) {
  const TwoLinkPlant plant{TwoLinkPlantConfig{}};
  auto run = [&](double h) {
    State s = plant.rest_state(Vector2::Zero());
    const long steps = std::lround(0.05 / h);
    for (long n = 0; n < steps; ++n) plant.step(s, Vector2(8.0, -5.0), h);
    return s;
  };
  const State ref = run(1.25e-5);
  const double e1 = (run(1e-4).q - ref.q).norm();
  const double e2 = (run(5e-5).q - ref.q).norm();
  // Halving h must cut the error ~16x (with ref at h/8, the ratio is (1 - 1/4096)/(1/16 - 1/4096)).
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

TEST(TwoLinkPlant, RejectsBadConfig) {
  TwoLinkPlantConfig c;
  c.step = 0.0;
  EXPECT_THROW(TwoLinkPlant{c}, std::invalid_argument);
  c = TwoLinkPlantConfig{};
  c.motors[1].R = -1.0;
  EXPECT_THROW(TwoLinkPlant{c}, std::invalid_argument);
  c = TwoLinkPlantConfig{};
  c.arm.l1 = 0.0;
  EXPECT_THROW(TwoLinkPlant{c}, std::invalid_argument);
}

// --- the paper's claim -------------------------------------------------------------------------

// Section III: with d cancelled exactly and x(0) = x_d(0), the tracking error is zero for all
// time. The plant starts on the trajectory's state at t = 0, including θ̈d(0) = a π²/T² (so with
// the current that produces it), and the controller (k on u, as in the pole table) runs in
// continuous time. Only integration error remains.
TEST(TwoLinkPlantClosedLoop, HybridControllerTracksExactlyFromAConsistentStart) {
  for (MassModel mm : {MassModel::kPoint, MassModel::kRod}) {
    TwoLinkPlantConfig cfg;
    cfg.arm.mass_model = mm;
    const TwoLinkPlant plant(cfg);
    const HybridController ctrl(controller_config(HybridVariant::kHybrid, GainUnits::kInput));
    const Sample d0 = cosine_trajectory(0.0, false);
    ASSERT_NEAR(d0.qdd(0), 0.5 * M_PI * M_PI, 1e-12);  // 4.93 rad/s², not zero
    const State s0 = plant.consistent_state(d0.q, d0.qd, d0.qdd);
    const RunResult r = run_closed_loop(plant, ctrl, s0, 1.0, false, false);
    std::printf("[ paper    ] hybrid, k on u, x(0)=x_d(0), %s masses: max error %.3g / %.3g rad, "
                "peak %.2f V\n",
                mm == MassModel::kPoint ? "point" : "rod", r.max_error(0), r.max_error(1),
                r.peak_volts);
    EXPECT_LT(r.max_error(0), 1e-9);
    EXPECT_LT(r.max_error(1), 1e-9);
    EXPECT_FALSE(r.saturated);
  }
}

// Figs. 4-11: the five variants with the gains read in volts (100 V/rad, 16 V/(rad/s)), point
// masses, the arm at rest (holding gravity) at t = 0, 2 s with the trajectory held after 1 s.
// The numbers are measured, not tuned; the paper reports 0.0008 (hybrid), 0.05 (no computed
// torque), 0.020 (no feedforward), 0.062 (state feedback only) rad of joint-1 error.
struct AblationCase {
  HybridVariant variant;
  const char* name;
  bool measured;
  double paper;  // rad; negative: not reported
  double j1, j2, volts;  // measured max errors (rad) and peak voltage (V), this implementation
};

class TwoLinkAblation : public ::testing::TestWithParam<AblationCase> {};

TEST_P(TwoLinkAblation, MeasuredErrorAndVoltage) {
  const AblationCase c = GetParam();
  const TwoLinkPlant plant{TwoLinkPlantConfig{}};
  const HybridController ctrl(controller_config(c.variant, GainUnits::kVolts));
  const State s0 = plant.rest_state(Vector2::Zero());
  const RunResult r = run_closed_loop(plant, ctrl, s0, 2.0, true, c.measured);
  std::printf("[ ablation ] %-20s joint-1 max error %.7f rad (paper %s), joint-2 %.7f rad, "
              "peak %.4f V (unsaturated %.4f V)%s\n",
              c.name, r.max_error(0),
              c.paper > 0 ? (std::to_string(c.paper).substr(0, 6)).c_str() : "n/a",
              r.max_error(1), r.peak_volts, r.peak_volts_unsaturated,
              r.saturated ? ", SATURATED" : "");
  // The measured figures, to 0.1 %: the model is deterministic, so this binds every term of the
  // law (a dropped feedforward or cancellation moves joint 1 by 10-60x). The paper's own values
  // are compared, at 10 %, by the ablation experiment's test (tests/tools/test_ablation.cpp).
  EXPECT_NEAR(r.max_error(0), c.j1, 1e-3 * c.j1);
  EXPECT_NEAR(r.max_error(1), c.j2, 1e-3 * c.j2);
  EXPECT_NEAR(r.peak_volts, c.volts, 1e-3 * c.volts);
  // The paper's motor "works well": no run needs more than the 24 V supply.
  EXPECT_LT(r.peak_volts_unsaturated, 24.0);
  EXPECT_FALSE(r.saturated);
}

INSTANTIATE_TEST_SUITE_P(
    PaperVariants, TwoLinkAblation,
    ::testing::Values(AblationCase{HybridVariant::kHybrid, "hybrid", false, 0.0008, 0.0017520, 0.0007729, 7.4228},
                      AblationCase{HybridVariant::kHybridMeasured, "hybrid_measured", true, -1.0, 0.0050095, 0.0021633, 11.4241},
                      AblationCase{HybridVariant::kNoComputedTorque, "no_computed_torque", false, 0.05, 0.0497758, 0.0191119, 7.7499},
                      AblationCase{HybridVariant::kNoFeedforward, "no_feedforward", false, 0.020, 0.0188370, 0.0180330, 7.1703},
                      AblationCase{HybridVariant::kStateFeedbackOnly, "state_feedback_only", false, 0.062, 0.0609531, 0.0317139, 7.5915}),
    [](const ::testing::TestParamInfo<AblationCase>& info) { return std::string(info.param.name); });

}  // namespace
