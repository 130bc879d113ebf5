// "No allocation per call", checked: every per-call member of the chain components runs under a
// malloc counter that also sees KDL's shared library (malloc_counter.hpp).
#include <chain/chain_dynamics.hpp>
#include <chain/chain_ik.hpp>
#include <chain/chain_kinematics.hpp>
#include <chain/chain_model.hpp>
#include <chain/chain_plant.hpp>
#include <chain/robot_description.hpp>
#include <control/hybrid_chain_controller.hpp>

#include <gtest/gtest.h>

#include <vector>

#include "malloc_counter.hpp"
#include "robot_file.hpp"

namespace {

using namespace servoflow;
using Eigen::VectorXd;
using servoflow_test::MallocCounter;

const std::string kRobotFile = SERVOFLOW_SOURCE_DIR "/graphs/arm6/robot.yaml";

struct Allocation : ::testing::Test {
  servoflow_test::RobotFile file = servoflow_test::read_robot_file(kRobotFile);
  chain::ChainModel model = servoflow_test::load_chain(file);
  VectorXd q = (VectorXd(6) << 0.1, -1.2, 1.4, -1.6, -1.5, 0.2).finished();
  VectorXd qd = (VectorXd(6) << 0.3, -0.2, 0.5, 0.1, -0.4, 0.6).finished();
  VectorXd qdd = (VectorXd(6) << 1.0, -2.0, 0.5, 0.3, -0.1, 2.0).finished();
  VectorXd qddd = (VectorXd(6) << 5.0, 1.0, -3.0, 2.0, 0.5, -1.0).finished();
};

TEST_F(Allocation, KinematicsAndIk) {
  chain::ChainKinematics kin(model);
  chain::ChainIk ik(model);
  const chain::Vector6d target = kin.forward(q + VectorXd::Constant(6, 0.05)).pose;
  VectorXd seed = q;
  kin.forward(q, qd);  // first calls may touch lazily initialised state; measure the steady ones
  long count = 0;
  chain::IkResult r;
  {
    MallocCounter c;
    kin.forward(q);
    kin.forward(q, qd);
    kin.jacobian(q);
    r = ik.solve(target, seed);
    ik.joint_rates(q, target, seed);
    count = c.count();
  }
  EXPECT_EQ(r.status, chain::IkStatus::kConverged);
  EXPECT_EQ(count, 0);
}

TEST_F(Allocation, DynamicsAndPlant) {
  chain::ChainDynamics dyn(model, Eigen::Vector3d(0.0, 0.0, -9.81));
  const std::vector<chain::JointDrive> drives = chain::match_drives(model, file.description);
  chain::ChainPlant plant(model, drives, chain::ChainPlantConfig{});
  chain::ChainPlant::State s = plant.make_state();
  chain::ChainPlant::Outputs o = plant.make_outputs();
  VectorXd tau(6), rate(6), v = VectorXd::Constant(6, 3.0), zero = VectorXd::Zero(6);
  Eigen::MatrixXd m(6, 6);
  plant.consistent_state(q, qd, qdd, s);
  long count = 0;
  {
    MallocCounter c;
    dyn.inverse_dynamics(q, qd, qdd, tau);
    dyn.inverse_dynamics_rate(q, qd, qdd, qddd, rate);
    dyn.mass_matrix(q, m);
    dyn.coriolis(q, qd, tau);
    dyn.gravity(q, tau);
    dyn.bias(q, qd, tau);
    dyn.forward_dynamics(q, qd, tau, zero, rate);
    plant.consistent_state(q, qd, qdd, s);
    plant.rest_state(q, s);
    for (int k = 0; k < 10; ++k) plant.step(s, v);
    plant.outputs(s, o);
    plant.load_torque_rate(s, v, rate);
    count = c.count();
  }
  EXPECT_EQ(count, 0);
}

TEST_F(Allocation, HybridChainController) {
  control::HybridChainControllerConfig cc;
  cc.motors.assign(6, motor::ThirdOrderMotorParams{});
  cc.k.assign(6, Eigen::Vector3d(100.0, 16.0, 0.0));
  const control::HybridChainController ctrl(cc);
  control::HybridChainInput in = ctrl.make_input();
  control::HybridChainOutput out = ctrl.make_output();
  in.x.col(0) = q;
  in.tau = qdd;
  long count = 0;
  {
    MallocCounter c;
    ctrl.step(in, out);
    count = c.count();
  }
  EXPECT_EQ(count, 0);
  EXPECT_TRUE(out.volts.allFinite());
}

}  // namespace
