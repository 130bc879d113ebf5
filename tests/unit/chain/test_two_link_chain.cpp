// graphs/two_link/robot.urdf through the chain components against the hand-written two-link
// components (dynamics/two_link_arm, plants/two_link_plant), on random states: M, C q̇, G, τ and
// the forward dynamics to 1e-10, dτ/dt against the analytic derivative, the plant's derivative,
// RK4 trajectory and torque rate, and the closed loop with the hybrid law.
#include <chain/chain_dynamics.hpp>
#include <chain/chain_kinematics.hpp>
#include <chain/chain_model.hpp>
#include <chain/chain_plant.hpp>
#include <chain/robot_description.hpp>
#include <control/hybrid_chain_controller.hpp>
#include <control/hybrid_controller.hpp>
#include <dynamics/two_link_arm.hpp>
#include <plants/two_link_plant.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robot_file.hpp"

namespace {

using namespace servoflow;
using Vector2 = Eigen::Vector2d;

const std::string kRobotFile = SERVOFLOW_SOURCE_DIR "/graphs/two_link/robot_chain.yaml";

struct TwoLinkFixture : ::testing::Test {
  servoflow_test::RobotFile file = servoflow_test::read_robot_file(kRobotFile);
  chain::ChainModel model = servoflow_test::load_chain(file);
  std::vector<chain::JointDrive> drives = chain::match_drives(model, file.description);
  dynamics::TwoLinkArm arm{dynamics::TwoLinkArmModel{}};  // Table I, point masses, g = 9.81
  chain::ChainDynamics dyn{model, Eigen::Vector3d(0.0, 0.0, -9.81)};
  std::mt19937 rng{20260517};
  std::uniform_real_distribution<double> u{-3.0, 3.0};
  Vector2 random2() { return Vector2(u(rng), u(rng)); }
};

TEST_F(TwoLinkFixture, RobotFileHasTableIMotors) {
  ASSERT_EQ(drives.size(), 2u);
  const motor::ThirdOrderMotorParams table_i;
  for (const auto& d : drives) {
    EXPECT_EQ(d.motor.R, table_i.R);
    EXPECT_EQ(d.motor.L, table_i.L);
    EXPECT_EQ(d.motor.Jm, table_i.Jm);
    EXPECT_EQ(d.motor.Bm, table_i.Bm);
    EXPECT_EQ(d.motor.Km, table_i.Km);
    EXPECT_EQ(d.motor.Kb, table_i.Kb);
    EXPECT_EQ(d.motor.r, table_i.r);
  }
  EXPECT_EQ(file.description.voltage_limit, 24.0);
}

TEST_F(TwoLinkFixture, MassCoriolisGravityTorqueMatchTheHandWrittenArm) {
  Eigen::MatrixXd m(2, 2);
  Eigen::VectorXd c(2), g(2), tau(2), b(2);
  double worst = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vector2 q = random2(), qd = random2(), qdd = random2();
    dyn.mass_matrix(q, m);
    dyn.coriolis(q, qd, c);
    dyn.gravity(q, g);
    dyn.bias(q, qd, b);
    dyn.inverse_dynamics(q, qd, qdd, tau);
    worst = std::max({worst, (m - arm.mass_matrix(q)).cwiseAbs().maxCoeff(), (c - arm.coriolis(q, qd)).cwiseAbs().maxCoeff(),
                      (g - arm.gravity(q)).cwiseAbs().maxCoeff(),
                      (b - arm.coriolis(q, qd) - arm.gravity(q)).cwiseAbs().maxCoeff(),
                      (tau - arm.inverse_dynamics(q, qd, qdd)).cwiseAbs().maxCoeff()});
  }
  EXPECT_LT(worst, 1e-10);
  std::printf("two-link chain vs hand-written M, C qd, G, tau: max abs difference %.3g over 500 states\n", worst);
}

TEST_F(TwoLinkFixture, ForwardDynamicsMatchesWithAndWithoutRotorInertia) {
  Eigen::VectorXd qdd(2);
  const Vector2 rotor(0.25, 0.25);  // Table I: Jm / r² = 1e-4 / 4e-4
  double worst = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vector2 q = random2(), qd = random2(), tau = 20.0 * random2();
    for (const Vector2& armature : {Vector2(Vector2::Zero()), rotor}) {
      dyn.forward_dynamics(q, qd, tau, armature, qdd);
      const Vector2 ref = arm.forward_dynamics(q, qd, tau, armature);
      worst = std::max(worst, (qdd - ref).cwiseAbs().maxCoeff() / std::max(1.0, ref.cwiseAbs().maxCoeff()));
    }
  }
  EXPECT_LT(worst, 1e-10);
}

TEST_F(TwoLinkFixture, TorqueRateMatchesTheAnalyticDerivative) {
  Eigen::VectorXd rate(2);
  double worst = 0.0;
  for (int n = 0; n < 500; ++n) {
    const Vector2 q = random2(), qd = random2(), qdd = random2(), qddd = 10.0 * random2();
    dyn.inverse_dynamics_rate(q, qd, qdd, qddd, rate);
    const Vector2 ref = arm.inverse_dynamics_derivative(q, qd, qdd, qddd);
    worst = std::max(worst, (rate - ref).cwiseAbs().maxCoeff() / std::max(1.0, ref.cwiseAbs().maxCoeff()));
  }
  // The stated bound: truncation ~(h |q̇|)⁴/30 with h |q̇| <= 1e-3, rounding ~1.5 ε/h.
  EXPECT_LT(worst, 1e-10);
  std::printf("two-link dtau/dt by 4th-order central difference vs analytic: max relative error %.3g\n", worst);
}

TEST_F(TwoLinkFixture, ForwardKinematicsIsTheClosedForm) {
  chain::ChainKinematics kin(model);
  for (int n = 0; n < 100; ++n) {
    const Vector2 q = random2(), qd = random2();
    const chain::TipState& tip = kin.forward(q, qd);
    const double q12 = q(0) + q(1), w = qd(0) + qd(1);
    // Plane x-z, angles from +x towards +z: the tip at (c1 + c12, 0, s1 + s12), pitched by -(q1 + q2).
    EXPECT_NEAR(tip.position.x(), std::cos(q(0)) + std::cos(q12), 1e-12);
    EXPECT_NEAR(tip.position.y(), 0.0, 1e-12);
    EXPECT_NEAR(tip.position.z(), std::sin(q(0)) + std::sin(q12), 1e-12);
    EXPECT_NEAR(tip.twist(0), -std::sin(q(0)) * qd(0) - std::sin(q12) * w, 1e-12);
    EXPECT_NEAR(tip.twist(2), std::cos(q(0)) * qd(0) + std::cos(q12) * w, 1e-12);
    EXPECT_NEAR(tip.twist(4), -w, 1e-12);  // ω about y
    if (!tip.euler_singular) {
      EXPECT_NEAR(tip.pose_rate.tail<3>().norm(), std::abs(w), 1e-9);
    }
  }
}

// The plant: the chain plant with the robot file's drives against TwoLinkPlant with Table I.
struct TwoLinkPlants : TwoLinkFixture {
  plants::TwoLinkPlant ref{plants::TwoLinkPlantConfig{}};
  chain::ChainPlant plant{model, drives, chain::ChainPlantConfig{}};
  chain::ChainPlant::State s = plant.make_state();
  chain::ChainPlant::State ds = plant.make_state();
  chain::ChainPlant::Outputs out = plant.make_outputs();
  static plants::TwoLinkPlantState to_ref(const chain::ChainPlant::State& x) {
    plants::TwoLinkPlantState r;
    r.q = x.q;
    r.qd = x.qd;
    r.i = x.i;
    return r;
  }
};

TEST_F(TwoLinkPlants, DerivativeOutputsAndTorqueRateMatch) {
  Eigen::VectorXd rate(2);
  double worst = 0.0, worst_rate = 0.0;
  for (int n = 0; n < 300; ++n) {
    s.q = random2();
    s.qd = random2();
    s.i = 50.0 * random2();
    const Vector2 v = 8.0 * random2();
    plant.derivative(s, v, ds, &out);
    plants::TwoLinkPlantOutputs ro;
    const plants::TwoLinkPlantState rd = ref.derivative(to_ref(s), v, &ro);
    worst = std::max({worst, (ds.qd - rd.qd).cwiseAbs().maxCoeff() / std::max(1.0, rd.qd.cwiseAbs().maxCoeff()),
                      (ds.i - rd.i).cwiseAbs().maxCoeff() / std::max(1.0, rd.i.cwiseAbs().maxCoeff()),
                      (out.tau - ro.tau).cwiseAbs().maxCoeff() / std::max(1.0, ro.tau.cwiseAbs().maxCoeff())});
    plant.load_torque_rate(s, v, rate);
    const Vector2 rr = ref.load_torque_rate(to_ref(s), v);
    worst_rate = std::max(worst_rate, (rate - rr).cwiseAbs().maxCoeff() / std::max(1.0, rr.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_LT(worst_rate, 1e-9);
}

TEST_F(TwoLinkPlants, ConsistentAndRestStatesMatch) {
  for (int n = 0; n < 50; ++n) {
    const Vector2 q = random2(), qd = random2(), qdd = random2();
    plant.consistent_state(q, qd, qdd, s);
    const plants::TwoLinkPlantState r = ref.consistent_state(q, qd, qdd);
    EXPECT_LT((s.i - r.i).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, r.i.cwiseAbs().maxCoeff()));
    plant.outputs(s, out);
    EXPECT_LT((out.qdd - qdd).cwiseAbs().maxCoeff(), 1e-10);
    plant.rest_state(q, s);
    plant.outputs(s, out);
    EXPECT_LT(out.qdd.cwiseAbs().maxCoeff(), 1e-10);
  }
}

// Open loop, 0.2 s of RK4 at 1e-5 s under a varying voltage: the two integrations stay together.
TEST_F(TwoLinkPlants, Rk4TrajectoryMatches) {
  const Vector2 q0(0.3, -0.5);
  plant.rest_state(q0, s);
  plants::TwoLinkPlantState r = ref.rest_state(q0);
  const Vector2 hold(r.i * 0.1);  // R i at rest
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double t = k * 1e-5;
    const Vector2 v = hold + Vector2(3.0 * std::sin(7.0 * t), -2.0 * std::cos(5.0 * t));
    plant.step(s, v, 1e-5);
    ref.step(r, v, 1e-5);
    worst = std::max(worst, (s.q - r.q).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT((s.q - q0).cwiseAbs().maxCoeff(), 0.05);  // it did move
}

// The paper's closed loop (hybrid law at 10 kHz, ZOH, ten RK4 steps of 10 µs per period, 2 s,
// θd = 0.5 - 0.5 cos(π t) held after 1 s, k = [100, 16, 0] V): chain components and the
// N-joint controller against the hand-written plant and the scalar controller per joint.
TEST_F(TwoLinkPlants, HybridClosedLoopMatchesTheHandWrittenOne) {
  control::HybridControllerConfig c;
  c.k_units = control::GainUnits::kVolts;
  const control::HybridController scalar(c);
  control::HybridChainControllerConfig cc;
  cc.motors = {drives[0].motor, drives[1].motor};
  cc.k = {c.k, c.k};
  cc.k_units = c.k_units;
  const control::HybridChainController chain_ctrl(cc);
  control::HybridChainInput in = chain_ctrl.make_input();
  control::HybridChainOutput o = chain_ctrl.make_output();

  plant.rest_state(Vector2::Zero(), s);
  plants::TwoLinkPlantState r = ref.rest_state(Vector2::Zero());
  Eigen::VectorXd tau(2), tau_dot(2);
  Vector2 v_chain = Vector2::Zero(), v_ref = Vector2::Zero();
  double err_chain = 0.0, err_ref = 0.0, worst_v = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * 1e-4;
    if (k > 0) {
      for (int n = 0; n < 10; ++n) {
        plant.step(s, v_chain, 1e-5);
        ref.step(r, v_ref, 1e-5);
      }
    }
    const double w = M_PI;
    const bool held = t > 1.0;
    const double p = held ? 1.0 : 0.5 - 0.5 * std::cos(w * t), vel = held ? 0.0 : 0.5 * w * std::sin(w * t),
                 acc = held ? 0.0 : 0.5 * w * w * std::cos(w * t), jerk = held ? 0.0 : -0.5 * w * w * w * std::sin(w * t);
    const Vector2 qd(p, p), qdd(vel, vel), qddd(acc, acc), q4(jerk, jerk);
    dyn.inverse_dynamics(qd, qdd, qddd, tau);
    dyn.inverse_dynamics_rate(qd, qdd, qddd, q4, tau_dot);
    const Vector2 tau_ref = arm.inverse_dynamics(qd, qdd, qddd);
    const Vector2 tau_dot_ref = arm.inverse_dynamics_derivative(qd, qdd, qddd, q4);
    plant.outputs(s, out);
    const plants::TwoLinkPlantOutputs ro = ref.outputs(r);
    for (int j = 0; j < 2; ++j) {
      in.x.row(j) << s.q(j), s.qd(j), out.qdd(j);
      in.x_d.row(j) << p, vel, acc;
      in.jerk_d(j) = jerk;
      control::HybridControllerInput si;
      si.x = ref.motor_state(r, ro, j);
      si.x_d << p, vel, acc;
      si.x_d_dot << vel, acc, jerk;
      si.tau = tau_ref(j);
      si.tau_dot = tau_dot_ref(j);
      v_ref(j) = scalar.compute(si).volts;
    }
    in.tau = tau;
    in.tau_dot = tau_dot;
    chain_ctrl.step(in, o);
    v_chain = o.volts;
    worst_v = std::max(worst_v, (v_chain - v_ref).cwiseAbs().maxCoeff());
    err_chain = std::max(err_chain, std::abs(s.q(0) - p));
    err_ref = std::max(err_ref, std::abs(r.q(0) - p));
  }
  std::printf("hybrid closed loop, max joint-1 error: chain %.9g rad, hand-written %.9g rad (volts differ by <= %.3g V)\n",
              err_chain, err_ref, worst_v);
  EXPECT_NEAR(err_ref, 0.00175, 0.15 * 0.00175);  // tests/plugins/test_two_link_graph.cpp's figure
  EXPECT_NEAR(err_chain, err_ref, 1e-9);
  EXPECT_LT(worst_v, 1e-6);
}

}  // namespace
