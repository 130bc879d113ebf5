// The chain dynamics on the six-joint arm (graphs/arm6), where no closed form exists: the
// algorithms against each other (RNE against CRBA + bias), dτ/dt and the Jacobian against
// numerical derivatives in time, inverse dynamics against forward simulation, and the plant's
// motors, friction, torque rate and joint stops.
#include <chain/chain_dynamics.hpp>
#include <chain/chain_kinematics.hpp>
#include <chain/chain_model.hpp>
#include <chain/chain_plant.hpp>
#include <chain/robot_description.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <random>

#include "robot_file.hpp"

namespace {

using namespace servoflow;
using Eigen::VectorXd;

const std::string kRobotFile = SERVOFLOW_SOURCE_DIR "/graphs/arm6/robot.yaml";

// A smooth joint trajectory q_i(t) = a_i sin(w_i t + p_i) + b_i with its four derivatives.
struct Trajectory {
  VectorXd a, w, p, b;
  explicit Trajectory(int n) : a(n), w(n), p(n), b(n) {
    for (int i = 0; i < n; ++i) {
      a(i) = 0.4 + 0.1 * i;
      w(i) = 1.3 + 0.7 * i;
      p(i) = 0.5 * i;
      b(i) = 0.2 * (i % 3) - 0.3;
    }
  }
  VectorXd d(int order, double t) const {
    VectorXd x(a.size());
    for (int i = 0; i < a.size(); ++i) {
      const double ph = w(i) * t + p(i) + order * M_PI / 2;  // d/dt sin = sin(· + π/2)
      x(i) = a(i) * std::pow(w(i), order) * std::sin(ph) + (order == 0 ? b(i) : 0.0);
    }
    return x;
  }
};

struct Arm6Dynamics : ::testing::Test {
  servoflow_test::RobotFile file = servoflow_test::read_robot_file(kRobotFile);
  chain::ChainModel model = servoflow_test::load_chain(file);
  chain::ChainDynamics dyn{model, Eigen::Vector3d(0.0, 0.0, -9.81)};
  std::mt19937 rng{314};
  std::uniform_real_distribution<double> u{-2.0, 2.0};
  VectorXd random6() {
    VectorXd x(6);
    for (int i = 0; i < 6; ++i) x(i) = u(rng);
    return x;
  }
};

TEST_F(Arm6Dynamics, RneEqualsMassMatrixTimesAccelerationPlusBias) {
  Eigen::MatrixXd m(6, 6);
  VectorXd tau(6), b(6), c(6), g(6), col(6);
  for (int n = 0; n < 100; ++n) {
    const VectorXd q = random6(), qd = random6(), qdd = random6();
    dyn.mass_matrix(q, m);
    dyn.bias(q, qd, b);
    dyn.coriolis(q, qd, c);
    dyn.gravity(q, g);
    dyn.inverse_dynamics(q, qd, qdd, tau);
    EXPECT_LT((tau - (m * qdd + b)).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((b - (c + g)).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues().minCoeff(), 0.0);
    // Column j of M by RNE: τ(q, 0, e_j) - G(q).
    for (int j = 0; j < 6; ++j) {
      dyn.inverse_dynamics(q, VectorXd::Zero(6), VectorXd::Unit(6, j), col);
      EXPECT_LT((col - g - m.col(j)).cwiseAbs().maxCoeff(), 1e-11);
    }
  }
}

TEST_F(Arm6Dynamics, GravityIsConfigurable) {
  chain::ChainDynamics off(model, Eigen::Vector3d::Zero());
  chain::ChainDynamics twice(model, Eigen::Vector3d(0.0, 0.0, -19.62));
  VectorXd g0(6), g1(6), g2(6);
  const VectorXd q = random6();
  off.gravity(q, g0);
  dyn.gravity(q, g1);
  twice.gravity(q, g2);
  EXPECT_EQ(g0.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(g1.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((g2 - 2.0 * g1).cwiseAbs().maxCoeff(), 1e-12);
}

// dτ/dt along the trajectory against the time derivative of τ(q(t), q̇(t), q̈(t)) by a
// Richardson-extrapolated central difference in t (error ~dt⁴).
TEST_F(Arm6Dynamics, TorqueRateMatchesTheTimeDerivative) {
  const Trajectory tr(6);
  VectorXd rate(6), tp(6), tm(6), tp2(6), tm2(6);
  double worst = 0.0;
  for (double t : {0.0, 0.37, 1.1, 2.9}) {
    const double dt = 1e-3;
    auto tau_at = [&](double s, VectorXd& out) { dyn.inverse_dynamics(tr.d(0, s), tr.d(1, s), tr.d(2, s), out); };
    tau_at(t + dt, tp);
    tau_at(t - dt, tm);
    tau_at(t + 2 * dt, tp2);
    tau_at(t - 2 * dt, tm2);
    const VectorXd numeric = (8.0 * (tp - tm) - (tp2 - tm2)) / (12.0 * dt);
    dyn.inverse_dynamics_rate(tr.d(0, t), tr.d(1, t), tr.d(2, t), tr.d(3, t), rate);
    worst = std::max(worst, (rate - numeric).cwiseAbs().maxCoeff() / std::max(1.0, numeric.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-8);
}

TEST_F(Arm6Dynamics, JacobianMatchesNumericalDerivativeOfTheTip) {
  chain::ChainKinematics kin(model);
  for (int n = 0; n < 20; ++n) {
    const VectorXd q = random6();
    const chain::Jacobian j = kin.jacobian(q);
    const Eigen::Vector3d p0 = kin.forward(q).position;
    const Eigen::Matrix3d r0 = kin.forward(q).rotation;
    for (int c = 0; c < 6; ++c) {
      const double h = 1e-6;
      const VectorXd qp = q + h * VectorXd::Unit(6, c), qm = q - h * VectorXd::Unit(6, c);
      const Eigen::Vector3d pp = kin.forward(qp).position;
      const Eigen::Matrix3d rp = kin.forward(qp).rotation;
      const Eigen::Vector3d pm = kin.forward(qm).position;
      const Eigen::Matrix3d rm = kin.forward(qm).rotation;
      const Eigen::Vector3d v = (pp - pm) / (2 * h);
      // ω̂ = dR/dq Rᵀ (skew), central difference.
      const Eigen::Matrix3d w = (rp - rm) / (2 * h) * r0.transpose();
      const Eigen::Vector3d omega(w(2, 1), w(0, 2), w(1, 0));
      EXPECT_LT((j.col(c).head<3>() - v).norm(), 1e-8) << "n=" << n << " column " << c;
      EXPECT_LT((j.col(c).tail<3>() - omega).norm(), 1e-8) << "n=" << n << " column " << c;
    }
    (void)p0;
  }
}

// Drive the bare arm with τ(t) = RNE of a trajectory: forward dynamics integrated by RK4 must
// follow the trajectory (the two directions of the same dynamics agree).
TEST_F(Arm6Dynamics, InverseDynamicsAgainstForwardSimulation) {
  const Trajectory tr(6);
  const VectorXd zero = VectorXd::Zero(6);
  VectorXd q = tr.d(0, 0.0), qd = tr.d(1, 0.0), tau(6), k1q, k1v(6), k2q, k2v(6), k3q, k3v(6), k4q, k4v(6);
  auto accel = [&](double t, const VectorXd& x, const VectorXd& v, VectorXd& a) {
    dyn.inverse_dynamics(tr.d(0, t), tr.d(1, t), tr.d(2, t), tau);
    dyn.forward_dynamics(x, v, tau, zero, a);
  };
  const double h = 1e-3;
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * h;
    k1q = qd;
    accel(t, q, qd, k1v);
    k2q = qd + 0.5 * h * k1v;
    accel(t + 0.5 * h, q + 0.5 * h * k1q, k2q, k2v);
    k3q = qd + 0.5 * h * k2v;
    accel(t + 0.5 * h, q + 0.5 * h * k2q, k3q, k3v);
    k4q = qd + h * k3v;
    accel(t + h, q + h * k3q, k4q, k4v);
    q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    worst = std::max(worst, (q - tr.d(0, t + h)).cwiseAbs().maxCoeff());
  }
  std::printf("arm6: RNE torques through forward dynamics (RK4, 1 ms, 1 s): max joint error %.3g rad\n", worst);
  EXPECT_LT(worst, 1e-7);
}

struct Arm6Plant : Arm6Dynamics {
  std::vector<chain::JointDrive> drives = chain::match_drives(model, file.description);
  chain::ChainPlant plant{model, drives, chain::ChainPlantConfig{}};
  chain::ChainPlant::State s = plant.make_state();
  chain::ChainPlant::Outputs out = plant.make_outputs();
};

TEST_F(Arm6Plant, ConsistentStateGivesTheRequestedAccelerationWithFriction) {
  for (int n = 0; n < 20; ++n) {
    const VectorXd q = random6(), qd = random6(), qdd = random6();
    plant.consistent_state(q, qd, qdd, s);
    plant.outputs(s, out);
    EXPECT_LT((out.qdd - qdd).cwiseAbs().maxCoeff(), 1e-10);
    // τ = RNE + friction.
    VectorXd rne(6), f(6);
    dyn.inverse_dynamics(q, qd, qdd, rne);
    plant.friction(qd, f);
    EXPECT_LT((out.tau - rne - f).cwiseAbs().maxCoeff(), 1e-9);
    plant.rest_state(q, s);
    plant.outputs(s, out);
    EXPECT_LT(out.qdd.cwiseAbs().maxCoeff(), 1e-10);
  }
}

// The plant's dτ/dt under a held voltage against a central difference of its own τ along its
// own motion (RK4 steps of ±dt and ±2dt from the same state).
TEST_F(Arm6Plant, LoadTorqueRateMatchesTheSimulatedTorque) {
  VectorXd rate(6), jerk(6);
  chain::ChainPlant::State x = plant.make_state();
  double worst = 0.0;
  for (int n = 0; n < 10; ++n) {
    plant.consistent_state(random6(), random6(), random6(), s);
    const VectorXd v = 10.0 * random6();
    plant.load_torque_rate(s, v, rate, &jerk);
    const double dt = 1e-5;
    VectorXd tau[4];
    const double steps[4] = {dt, -dt, 2 * dt, -2 * dt};
    for (int k = 0; k < 4; ++k) {
      x = s;
      plant.step(x, v, steps[k]);
      plant.outputs(x, out);
      tau[k] = out.tau;
    }
    const VectorXd numeric = (8.0 * (tau[0] - tau[1]) - (tau[2] - tau[3])) / (12.0 * dt);
    worst = std::max(worst, (rate - numeric).cwiseAbs().maxCoeff() / std::max(1.0, numeric.cwiseAbs().maxCoeff()));
  }
  EXPECT_LT(worst, 1e-6);
}

TEST_F(Arm6Plant, JointStopsAtItsLimit) {
  plant.rest_state(VectorXd::Zero(6), s);
  s.q(0) = 2.0 * M_PI - 1e-4;
  s.qd(0) = 2.0;  // rad/s towards the upper limit
  bool stopped = false;
  for (int k = 0; k < 100; ++k) stopped = plant.step(s, VectorXd::Zero(6)) || stopped;
  EXPECT_TRUE(stopped);
  EXPECT_LE(s.q(0), 2.0 * M_PI);
  EXPECT_LE(s.qd(0), 0.0 + 1e-12);

  chain::ChainPlantConfig free;
  free.joint_limits = false;
  chain::ChainPlant unlimited(model, drives, free);
  unlimited.rest_state(VectorXd::Zero(6), s);
  s.q(0) = 2.0 * M_PI - 1e-4;
  s.qd(0) = 2.0;
  for (int k = 0; k < 100; ++k) EXPECT_FALSE(unlimited.step(s, VectorXd::Zero(6)));
  EXPECT_GT(s.q(0), 2.0 * M_PI);
}

// Held at rest by the consistent currents and the voltage R i, the arm stays put (the friction
// does not make it creep) to integration accuracy.
TEST_F(Arm6Plant, RestStateStaysAtRest) {
  const VectorXd q0 = random6();
  plant.rest_state(q0, s);
  const VectorXd v = s.i.cwiseProduct(VectorXd::NullaryExpr(6, [&](Eigen::Index j) { return drives[static_cast<std::size_t>(j)].motor.R; }));
  for (int k = 0; k < 1000; ++k) plant.step(s, v);
  EXPECT_LT((s.q - q0).cwiseAbs().maxCoeff(), 1e-9);
}

}  // namespace
