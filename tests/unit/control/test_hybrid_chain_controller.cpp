// The N-joint hybrid law is the scalar law per joint, bit for bit, for every variant and both
// gain units, with each joint's own motor.
#include <control/hybrid_chain_controller.hpp>
#include <control/hybrid_controller.hpp>

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

namespace {

using namespace servoflow::control;
using servoflow::motor::ThirdOrderMotorParams;

ThirdOrderMotorParams motor_for(int j) {
  ThirdOrderMotorParams m;  // Table I, then spread per joint
  m.R *= 1.0 + 0.3 * j;
  m.L *= 1.0 + 0.1 * j;
  m.Jm *= 1.0 + 0.5 * j;
  m.Km *= 1.0 + 0.05 * j;
  m.Kb = m.Km;
  m.r /= 1.0 + j;
  return m;
}

TEST(HybridChainController, EqualsTheScalarLawPerJointBitForBit) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (HybridVariant variant : {HybridVariant::kHybrid, HybridVariant::kHybridMeasured, HybridVariant::kNoComputedTorque,
                                HybridVariant::kNoFeedforward, HybridVariant::kStateFeedbackOnly}) {
    for (GainUnits units : {GainUnits::kInput, GainUnits::kVolts}) {
      for (int n : {1, 2, 6}) {
        HybridChainControllerConfig cc;
        cc.variant = variant;
        cc.k_units = units;
        cc.voltage_limit = 24.0;
        for (int j = 0; j < n; ++j) {
          cc.motors.push_back(motor_for(j));
          cc.k.emplace_back(100.0 + j, 16.0 - j, 0.01 * j);
        }
        const HybridChainController chain(cc);
        HybridChainInput in = chain.make_input();
        HybridChainOutput out = chain.make_output();
        for (int trial = 0; trial < 50; ++trial) {
          in.x = Eigen::MatrixX3d::NullaryExpr(n, 3, [&] { return u(rng); });
          in.x_d = Eigen::MatrixX3d::NullaryExpr(n, 3, [&] { return u(rng); });
          in.jerk_d = Eigen::VectorXd::NullaryExpr(n, [&] { return 10.0 * u(rng); });
          in.tau = Eigen::VectorXd::NullaryExpr(n, [&] { return 50.0 * u(rng); });
          in.tau_dot = Eigen::VectorXd::NullaryExpr(n, [&] { return 200.0 * u(rng); });
          chain.step(in, out);
          int saturated = 0;
          for (int j = 0; j < n; ++j) {
            HybridControllerConfig c;
            c.motor = cc.motors[static_cast<std::size_t>(j)];
            c.k = cc.k[static_cast<std::size_t>(j)];
            c.k_units = units;
            c.variant = variant;
            c.voltage_limit = 24.0;
            HybridControllerInput si;
            si.x = in.x.row(j).transpose();
            si.x_d = in.x_d.row(j).transpose();
            si.x_d_dot << in.x_d(j, 1), in.x_d(j, 2), in.jerk_d(j);
            si.tau = in.tau(j);
            si.tau_dot = in.tau_dot(j);
            const HybridControllerOutput so = HybridController(c).compute(si);
            EXPECT_EQ(out.volts(j), so.volts);
            EXPECT_EQ(out.volts_unsaturated(j), so.volts_unsaturated);
            EXPECT_EQ(out.feedback(j), so.feedback);
            EXPECT_EQ(out.feedforward(j), so.feedforward);
            EXPECT_EQ(out.cancellation(j), so.cancellation);
            saturated += so.saturated ? 1 : 0;
          }
          EXPECT_EQ(out.saturated, saturated);
        }
      }
    }
  }
}

TEST(HybridChainController, ChecksItsConfiguration) {
  HybridChainControllerConfig cc;
  EXPECT_THROW(HybridChainController{cc}, std::invalid_argument);  // no joints
  cc.motors = {ThirdOrderMotorParams{}, ThirdOrderMotorParams{}};
  cc.k = {Eigen::Vector3d(100, 16, 0)};
  EXPECT_THROW(HybridChainController{cc}, std::invalid_argument);  // one gain vector for two joints
  cc.k.push_back(Eigen::Vector3d(100, 16, 0));
  cc.motors[1].L = -1.0;
  try {
    HybridChainController c(cc);
    FAIL() << "a bad motor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 1: ThirdOrderMotorParams: L must be"), std::string::npos) << e.what();
  }
}

}  // namespace
