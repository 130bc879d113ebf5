// The chain blocks (a serial arm from a URDF and a robot file) bound against the hand-written
// two-link blocks on the same arm (graphs/two_link/robot_chain.yaml is graphs/two_link/robot.yaml
// as a URDF): dynamics.chain_inverse against dynamics.two_link_inverse, plant.chain against
// plant.two_link, control.hybrid_chain against control.hybrid, on random states (1e-10);
// kinematics.chain_fk against the arm's closed-form forward kinematics; kinematics.chain_ik
// round trips along a path, and its failures held and counted; the robot file's errors.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "block_test.hpp"

namespace servoflow::test {
namespace {

namespace fs = std::filesystem;

const std::string kSource = SERVOFLOW_SOURCE_DIR;
const std::string kRobotYaml = kSource + "/graphs/two_link/robot.yaml";       // the hand-written blocks'
const std::string kChainYaml = kSource + "/graphs/two_link/robot_chain.yaml";  // the chain blocks'
const std::string kArm6Yaml = kSource + "/graphs/arm6/robot.yaml";
const std::string kChain = "robot: " + kChainYaml;

// |a - b| relative to the larger magnitude (at least 1).
double rel(double a, double b) { return std::abs(a - b) / std::max({1.0, std::abs(a), std::abs(b)}); }

TEST(ChainInverse, BindsTheTwoLinkInverseDynamicsOnRandomStates) {
  for (const char* mode : {"desired", "measured"}) {
    auto chain = plugin_block("dynamics.chain_inverse");
    chain.configure("{" + kChain + ", mode: " + mode + "}");
    auto hand = plugin_block("dynamics.two_link_inverse");
    hand.configure(std::string("arm: ${arm}\nmode: ") + mode + "\n", 1e-3, kRobotYaml);
    EXPECT_EQ(chain.output_spec("load_torque").size, 2);
    const std::string in = std::string(mode) == "desired" ? "reference" : "measured";
    std::mt19937 rng(14);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_tau = 0, worst_rate = 0;
    for (int k = 0; k < 500; ++k) {
      JointState x = chain.message<JointState>(in);
      JointState rate = chain.message<JointState>("reference_rate");
      fill(x.position, {3 * u(rng), 3 * u(rng)});
      fill(x.velocity, {4 * u(rng), 4 * u(rng)});
      fill(x.acceleration, {20 * u(rng), 20 * u(rng)});
      fill(rate.acceleration, {100 * u(rng), 100 * u(rng)});
      for (BlockHarness* h : {&chain, &hand}) {
        h->set_input(in, x);
        h->set_input("reference_rate", rate);
        ASSERT_TRUE(h->step(k * 1e-3, 1e-3).is_ok());
        ASSERT_EQ(h->allocations(), 0);
      }
      const JointState& a = chain.output<JointState>("load_torque");
      const JointState& b = hand.output<JointState>("load_torque");
      for (int j = 0; j < 2; ++j) {
        worst_tau = std::max(worst_tau, rel(a.effort[j], b.effort[j]));
        worst_rate = std::max(worst_rate, rel(a.velocity[j], b.velocity[j]));
      }
    }
    std::printf("[ chain    ] chain_inverse (%s) vs two_link_inverse: tau %.2e, dtau/dt %.2e relative\n", mode,
                worst_tau, worst_rate);
    EXPECT_LT(worst_tau, 1e-13);
    // dτ/dt is a difference stencil of RNE: its rounding is ~ε|τ|/h, h = 1e-3 s/|q̇|∞ = 2.5e-4 s
    // here, of dτ/dt's own size when τ dominates it (measured 1.3e-10).
    EXPECT_LT(worst_rate, 5e-10);
  }
}

// With friction: true the load torque is the one plant.chain's gear delivers: the plant, started
// on a moving state of the six-joint arm (whose robot file has friction), publishes τ = M q̈ +
// C q̇ + G + f(q̇) from its forward dynamics; RNE on that state plus f must give it back. dτ/dt
// gains exactly f'(q̇) q̈, from the robot file's viscous and tanh Coulomb terms.
TEST(ChainInverse, WithFrictionGivesThePlantsGearTorque) {
  auto plant = plugin_block("plant.chain");
  plant.configure("{robot: " + kArm6Yaml + ", initial: state, initial_position: [0.3, -1.2, 1.0, -0.5, 0.8, 0.2], "
                  "initial_velocity: [0.5, -0.4, 0.7, 0.005, -1.0, 0.9], initial_acceleration: [2, -1, 3, 1, -2, 4]}");
  plant.activate();
  ASSERT_TRUE(plant.step().is_ok());
  const JointState truth = plant.output<JointState>("truth");
  JointState rate = plant.message<JointState>("truth");
  fill(rate.acceleration, {5, -3, 2, 1, 0, -4});
  auto with = plugin_block("dynamics.chain_inverse");
  with.configure("{robot: " + kArm6Yaml + ", mode: measured, friction: true}");
  auto without = plugin_block("dynamics.chain_inverse");
  without.configure("{robot: " + kArm6Yaml + ", mode: measured}");
  for (BlockHarness* h : {&with, &without}) {
    h->set_input("measured", truth);
    h->set_input("reference_rate", rate);
    ASSERT_TRUE(h->step().is_ok());
    ASSERT_EQ(h->allocations(), 0);
  }
  const JointState& a = with.output<JointState>("load_torque");
  const JointState& b = without.output<JointState>("load_torque");
  for (int j = 0; j < 6; ++j) {
    EXPECT_NEAR(a.effort[j], truth.effort[j], 1e-9 * std::max(1.0, std::abs(truth.effort[j]))) << j;
    const double viscous = j < 3 ? 0.95493 : 0.178254, coulomb = j < 3 ? 3.0 : 0.56, w = truth.velocity[j];
    const double c = std::cosh(w / 0.01);
    EXPECT_NEAR(a.effort[j] - b.effort[j], viscous * w + coulomb * std::tanh(w / 0.01), 1e-12) << j;
    EXPECT_NEAR(a.velocity[j] - b.velocity[j], (viscous + coulomb / (0.01 * c * c)) * truth.acceleration[j], 1e-10)
        << j;
  }
}

// The same random voltages into both plants for 0.3 s at a 1 ms tick (ten 0.1 ms RK4 steps each).
void expect_plants_agree(const std::string& chain_extra, const std::string& hand_extra) {
  auto chain = plugin_block("plant.chain");
  chain.configure("{" + kChain + ", integration_step: 1e-4" + chain_extra + "}", 1e-3);
  auto hand = plugin_block("plant.two_link");
  // Block style: a ${ref} is not a plain scalar inside a YAML flow map.
  hand.configure("arm: ${arm}\nmotor1: ${motors.joint1}\nmotor2: ${motors.joint2}\nintegration_step: 1e-4\n"
                 "counts_per_rev: ${encoders.counts_per_rev}\n" + hand_extra,
                 1e-3, kRobotYaml);
  EXPECT_FALSE(chain.block().direct_feedthrough());
  chain.activate();
  hand.activate();
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  double worst_q = 0, worst_rest = 0;
  int count_differences = 0;
  for (int k = 0; k <= 300; ++k) {
    ActuatorCommand v = chain.message<ActuatorCommand>("voltage");
    fill(v.value, {u(rng), u(rng)});
    for (BlockHarness* h : {&chain, &hand}) {
      if (k > 0) h->set_input("voltage", v);
      ASSERT_TRUE(h->step().is_ok());
      ASSERT_EQ(h->allocations(), 0);
    }
    const JointState& a = chain.output<JointState>("truth");
    const JointState& b = hand.output<JointState>("truth");
    const JointState& ta = chain.output<JointState>("load_torque");
    const JointState& tb = hand.output<JointState>("load_torque");
    for (int j = 0; j < 2; ++j) {
      worst_q = std::max({worst_q, std::abs(a.position[j] - b.position[j]), std::abs(a.velocity[j] - b.velocity[j])});
      worst_rest = std::max({worst_rest, rel(a.acceleration[j], b.acceleration[j]), rel(a.effort[j], b.effort[j]),
                             rel(ta.effort[j], tb.effort[j]), rel(ta.velocity[j], tb.velocity[j])});
      count_differences += chain.output<SensorFrame>("sensors").encoder_counts[j] !=
                           hand.output<SensorFrame>("sensors").encoder_counts[j];
    }
  }
  std::printf("[ chain    ] plant.chain vs plant.two_link over 0.3 s: q, qd %.2e; qdd, tau, dtau/dt %.2e relative\n",
              worst_q, worst_rest);
  // The same arithmetic but for the order of a few sums (measured 2.4e-16 and 2.8e-12: dτ/dt
  // is analytic in plant.two_link, a difference stencil of RNE in plant.chain).
  EXPECT_LT(worst_q, 1e-14);
  EXPECT_LT(worst_rest, 1e-11);
  EXPECT_EQ(count_differences, 0);
  // The run went somewhere: the voltages moved the arm by more than a few encoder counts.
  EXPECT_GT(std::abs(chain.output<JointState>("truth").position[0] - 0.3), 0.01);
}

TEST(ChainPlant, BindsTheTwoLinkPlantUnderRandomVoltages) {
  expect_plants_agree(", initial_position: [0.3, -0.5]", "initial_position: [0.3, -0.5]\n");
  expect_plants_agree(", initial: state, initial_position: [0.3, -0.5], initial_velocity: [1, -2], "
                      "initial_acceleration: [5, 3]",
                      "initial: state\ninitial_position: [0.3, -0.5]\ninitial_velocity: [1, -2]\n"
                      "initial_acceleration: [5, 3]\n");
}

TEST(ChainPlant, RefusesInitialStatesOfTheWrongSizeOrOutsideTheLimits) {
  auto h = plugin_block("plant.chain");
  EXPECT_NE(h.configure_error("{" + kChain + ", initial_position: [0, 0, 0]}")
                .find("initial_position: 3 values for a chain of 2 joints"),
            std::string::npos);
  EXPECT_NE(h.configure_error("{" + kChain + ", initial_position: [4, 0]}")
                .find("joint 'joint1' at 4.000000 is outside its URDF limits"),
            std::string::npos);
  EXPECT_NE(h.configure_error("{" + kChain + ", initial_velocity: [1, 0]}").find("need initial: state"),
            std::string::npos);
}

TEST(ChainPlant, StopsAJointAtItsUrdfLimitAndSaysSo) {
  auto h = plugin_block("plant.chain");
  // Joint 2 starts just below its +π limit and is driven into it at full supply.
  h.configure("{" + kChain + ", gravity: [0, 0, 0], initial_position: [0, 3.1]}", 1e-3);
  h.activate();
  ActuatorCommand v = h.message<ActuatorCommand>("voltage");
  fill(v.value, {0.0, 24.0});
  h.set_input("voltage", v);
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(h.step().is_ok());
  EXPECT_DOUBLE_EQ(h.output<JointState>("truth").position[1], M_PI);
  EXPECT_EQ(h.output<JointState>("truth").velocity[1], 0.0);
  h.deactivate();
  ASSERT_FALSE(h.log().empty());
  EXPECT_NE(h.log().back().find("RK4 steps ended with a joint on its URDF position limit"), std::string::npos);
}

TEST(HybridChain, BindsControlHybridOnRandomInputsInEveryVariant) {
  for (const char* variant : {"hybrid", "hybrid_measured", "no_computed_torque", "no_feedforward", "state_feedback_only"}) {
    for (const char* units : {"volts", "u"}) {
      auto chain = plugin_block("control.hybrid_chain");
      chain.configure("{" + kChain + ", k: [100, 16, 0.5], k_units: " + units + ", variant: " + variant + "}", 1e-4);
      auto hand = plugin_block("control.hybrid");
      hand.configure(std::string("channels: 2\nk: [100, 16, 0.5]\nk_units: ") + units + "\nvariant: " + variant +
                         "\nvoltage_limit: ${supply.voltage_limit}\nmotor: ${motors.joint1}\n",
                     1e-4, kRobotYaml);
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      int saturated = 0;
      for (int k = 0; k < 200; ++k) {
        JointState r = chain.message<JointState>("reference"), m = r, rate = r, tau = r;
        fill(r.position, {u(rng), u(rng)});
        fill(r.velocity, {3 * u(rng), 3 * u(rng)});
        fill(r.acceleration, {10 * u(rng), 10 * u(rng)});
        fill(rate.position, {r.velocity[0], r.velocity[1]});
        fill(rate.velocity, {r.acceleration[0], r.acceleration[1]});
        fill(rate.acceleration, {50 * u(rng), 50 * u(rng)});
        fill(m.position, {r.position[0] + 0.01 * u(rng), r.position[1] + 0.01 * u(rng)});
        fill(m.velocity, {r.velocity[0] + 0.1 * u(rng), r.velocity[1] + 0.1 * u(rng)});
        fill(m.acceleration, {r.acceleration[0] + u(rng), r.acceleration[1] + u(rng)});
        fill(tau.effort, {20 * u(rng), 20 * u(rng)});
        fill(tau.velocity, {200 * u(rng), 200 * u(rng)});
        for (BlockHarness* h : {&chain, &hand}) {
          h->set_input("reference", r);
          h->set_input("reference_rate", rate);
          h->set_input("measured", m);
          h->set_input("load_torque", tau);
          ASSERT_TRUE(h->step().is_ok());
          ASSERT_EQ(h->allocations(), 0);
        }
        for (int j = 0; j < 2; ++j) {
          const double a = chain.output<ActuatorCommand>("command").value[j];
          ASSERT_EQ(a, hand.output<ActuatorCommand>("command").value[j]) << variant << " " << units << " joint " << j;
          saturated += std::abs(a) == 24.0;
        }
      }
      EXPECT_LT(saturated, 400) << "some commands inside the supply: " << variant << " " << units;
    }
  }
}

// On the six-joint arm each joint runs the scalar law with its own motor (two sizes) and the
// robot file's 48 V supply: joint j equals a one-channel control.hybrid with motor j.
TEST(HybridChain, EveryJointOfTheSixJointArmRunsItsOwnMotor) {
  auto chain = plugin_block("control.hybrid_chain");
  chain.configure("{robot: " + kArm6Yaml + ", k: [100, 16, 0], k_units: volts}", 1e-3);
  ASSERT_EQ(chain.output_spec("command").size, 6);
  const char* motors[2] = {"{R: 2.44462, L: 0.00122231, Km: 0.075638, Kb: 0.075638, Jm: 1.17014e-05, Bm: 2.34028e-05, "
                           "gear_ratio: 0.00990099}",
                           "{R: 13.0962, L: 0.00654809, Km: 0.075638, Kb: 0.075638, Jm: 2.18427e-06, Bm: 4.36853e-06, "
                           "gear_ratio: 0.00990099}"};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  JointState r = chain.message<JointState>("reference"), m = r, rate = r, tau = r;
  for (int j = 0; j < 6; ++j) {
    r.position[j] = u(rng);
    r.velocity[j] = u(rng);
    rate.position[j] = r.velocity[j];
    rate.acceleration[j] = 5 * u(rng);
    m.position[j] = r.position[j] + 0.01 * u(rng);
    tau.effort[j] = 10 * u(rng);
    tau.velocity[j] = 50 * u(rng);
  }
  chain.set_input("reference", r);
  chain.set_input("reference_rate", rate);
  chain.set_input("measured", m);
  chain.set_input("load_torque", tau);
  ASSERT_TRUE(chain.step().is_ok());
  for (int j = 0; j < 6; ++j) {
    auto one = plugin_block("control.hybrid");
    one.configure(std::string("{channels: 1, k: [100, 16, 0], k_units: volts, voltage_limit: 48, motor: ") +
                      motors[j < 3 ? 0 : 1] + "}",
                  1e-3);
    JointState r1 = one.message<JointState>("reference"), m1 = r1, rate1 = r1, tau1 = r1;
    r1.position[0] = r.position[j];
    r1.velocity[0] = r.velocity[j];
    rate1.position[0] = rate.position[j];
    rate1.acceleration[0] = rate.acceleration[j];
    m1.position[0] = m.position[j];
    tau1.effort[0] = tau.effort[j];
    tau1.velocity[0] = tau.velocity[j];
    one.set_input("reference", r1);
    one.set_input("reference_rate", rate1);
    one.set_input("measured", m1);
    one.set_input("load_torque", tau1);
    ASSERT_TRUE(one.step().is_ok());
    EXPECT_EQ(chain.output<ActuatorCommand>("command").value[j], one.output<ActuatorCommand>("command").value[0])
        << "joint " << j;
  }
  EXPECT_NE(chain.configure_error("{robot: " + kArm6Yaml + ", gains: [[1, 2, 3]]}").find("gains: 1 rows for a chain of 6"),
            std::string::npos);
}

// The two-link arm in the URDF's x-z plane, both joints about -y (l1 = l2 = 1 m).
struct TwoLinkTip {
  double x, z, theta, xd, zd, thetad, xdd, zdd, thetadd;
};
TwoLinkTip two_link_tip(double q1, double q2, double w1, double w2, double a1, double a2) {
  const double q12 = q1 + q2, w12 = w1 + w2, a12 = a1 + a2;
  const double c1 = std::cos(q1), s1 = std::sin(q1), c12 = std::cos(q12), s12 = std::sin(q12);
  return {c1 + c12,
          s1 + s12,
          -q12,
          -s1 * w1 - s12 * w12,
          c1 * w1 + c12 * w12,
          -w12,
          -s1 * a1 - c1 * w1 * w1 - s12 * a12 - c12 * w12 * w12,
          c1 * a1 - s1 * w1 * w1 + c12 * a12 - s12 * w12 * w12,
          -a12};
}

TEST(ChainFk, GivesTheTwoLinkArmsClosedFormPoseRateAndAcceleration) {
  auto h = plugin_block("kinematics.chain_fk");
  h.configure("{" + kChain + "}");
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst_pose = 0, worst_rate = 0, worst_acc = 0;
  for (int k = 0; k < 500; ++k) {
    const double q1 = 0.7 * u(rng), q2 = 0.7 * u(rng);  // |q1 + q2| < π/2: θ = -(q1 + q2), no wrap
    JointState j = h.message<JointState>("joints");
    fill(j.position, {q1, q2});
    fill(j.velocity, {3 * u(rng), 3 * u(rng)});
    fill(j.acceleration, {20 * u(rng), 20 * u(rng)});
    h.set_input("joints", j);
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    const TwoLinkTip t = two_link_tip(q1, q2, j.velocity[0], j.velocity[1], j.acceleration[0], j.acceleration[1]);
    const TaskState& p = h.output<TaskState>("pose");
    const double pose[6] = {t.x, 0, t.z, 0, t.theta, 0}, rate[6] = {t.xd, 0, t.zd, 0, t.thetad, 0},
                 acc[6] = {t.xdd, 0, t.zdd, 0, t.thetadd, 0};
    for (int i = 0; i < 6; ++i) {
      worst_pose = std::max(worst_pose, std::abs(p.pose[i] - pose[i]));
      worst_rate = std::max(worst_rate, std::abs(p.twist[i] - rate[i]));
      worst_acc = std::max(worst_acc, rel(p.acceleration[i], acc[i]));
    }
  }
  std::printf("[ chain    ] chain_fk vs closed form: pose %.2e, rate %.2e, acceleration %.2e relative\n", worst_pose,
              worst_rate, worst_acc);
  EXPECT_LT(worst_pose, 1e-14);
  EXPECT_LT(worst_rate, 1e-13);
  EXPECT_LT(worst_acc, 1e-10);  // a fourth-order difference of the rate: measured 3e-11 (rounding)
}

// A path through the two-link arm's workspace, given as the tip's closed form; the IK must give
// back the joint motion it came from.
TEST(ChainIk, RecoversTheJointMotionAlongAPathWarmStarted) {
  auto h = plugin_block("kinematics.chain_ik");
  h.configure("{" + kChain + ", seed: [0.5, 1.0], weights: [1, 0, 1, 0, 0, 0], position_tolerance: 1e-12, "
              "initial_damping: 1e-6}", 1e-3);
  EXPECT_EQ(h.output_spec("joint_reference").size, 2);
  h.activate();
  double worst_q = 0, worst_qd = 0, worst_qdd = 0;
  int most_iterations = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 1e-3;
    // q(t) = q0 + a sin(ω t): elbow stays bent (q2 in [0.4, 1.6]), away from the singularity.
    const double w = 2.0;
    const double q1 = 0.3 + 0.5 * std::sin(w * t), q2 = 1.0 + 0.6 * std::sin(1.5 * w * t);
    const double w1 = 0.5 * w * std::cos(w * t), w2 = 0.6 * 1.5 * w * std::cos(1.5 * w * t);
    const double a1 = -0.5 * w * w * std::sin(w * t), a2 = -0.6 * 2.25 * w * w * std::sin(1.5 * w * t);
    const TwoLinkTip tip = two_link_tip(q1, q2, w1, w2, a1, a2);
    TaskState r = h.message<TaskState>("reference");
    fill(r.pose, {tip.x, 0, tip.z, 0, tip.theta, 0});
    fill(r.twist, {tip.xd, 0, tip.zd, 0, tip.thetad, 0});
    fill(r.acceleration, {tip.xdd, 0, tip.zdd, 0, tip.thetadd, 0});
    h.set_input("reference", r);
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    const JointState& j = h.output<JointState>("joint_reference");
    if (k > 0) {  // the first solve starts from the seed, 0.5 rad away
      worst_q = std::max({worst_q, std::abs(j.position[0] - q1), std::abs(j.position[1] - q2)});
      worst_qd = std::max({worst_qd, std::abs(j.velocity[0] - w1), std::abs(j.velocity[1] - w2)});
      worst_qdd = std::max({worst_qdd, std::abs(j.acceleration[0] - a1), std::abs(j.acceleration[1] - a2)});
      most_iterations = std::max(most_iterations, static_cast<int>(h.output<ActuatorCommand>("ik_status").value[1]));
    }
    ASSERT_EQ(h.output<ActuatorCommand>("ik_status").value[0], 0) << "no failure at t = " << t;
  }
  std::printf("[ chain    ] chain_ik round trip over 2 s: q %.2e rad, qd %.2e rad/s, qdd %.2e rad/s^2, at most %d "
              "iterations\n", worst_q, worst_qd, worst_qdd, most_iterations);
  EXPECT_LT(worst_q, 1e-11);
  // The rates' damped least squares, λ = initial_damping² = 1e-12, biases q̇ by λ/σ²_min < 1e-10
  // of it (σ²_min >= 0.03 on this path); q̈ adds the difference stencil's rounding (measured
  // 2.4e-11 and 4.5e-10).
  EXPECT_LT(worst_qd, 1e-10);
  EXPECT_LT(worst_qdd, 2e-9);
  EXPECT_LE(most_iterations, 3);
}

TEST(ChainIk, AFailedSolveHoldsTheJointsAndIsCounted) {
  auto h = plugin_block("kinematics.chain_ik");
  h.configure("{" + kChain + ", seed: [0.3, 0.8], weights: [1, 0, 1, 0, 0, 0]}", 1e-3);
  h.activate();
  TaskState r = h.message<TaskState>("reference");
  const TwoLinkTip a = two_link_tip(0.3, 0.8, 0, 0, 0, 0);
  fill(r.pose, {a.x, 0, a.z, 0, 0, 0});
  h.set_input("reference", r);
  ASSERT_TRUE(h.step().is_ok());
  const JointState held = h.output<JointState>("joint_reference");
  EXPECT_NEAR(held.position[0], 0.3, 1e-6);
  // Out of reach (2.5 m > l1 + l2): not converged, joints held at rest.
  fill(r.pose, {2.5, 0, 0, 0, 0, 0});
  h.set_input("reference", r);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.output<ActuatorCommand>("ik_status").value[0], 1);
  EXPECT_EQ(h.output<ActuatorCommand>("ik_status").value[2], 1);
  EXPECT_EQ(h.output<JointState>("joint_reference").position[0], held.position[0]);
  EXPECT_EQ(h.output<JointState>("joint_reference").position[1], held.position[1]);
  EXPECT_EQ(h.output<JointState>("joint_reference").velocity[0], 0.0);
  // Reachable, but 0.7 rad away on joint 1: more than max_joint_step (0.1 rad), refused.
  const TwoLinkTip b = two_link_tip(1.0, 0.8, 0, 0, 0, 0);
  fill(r.pose, {b.x, 0, b.z, 0, 0, 0});
  h.set_input("reference", r);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.output<ActuatorCommand>("ik_status").value[0], 2);
  EXPECT_EQ(h.output<ActuatorCommand>("ik_status").value[2], 2);
  EXPECT_EQ(h.output<JointState>("joint_reference").position[0], held.position[0]);
  h.deactivate();
  EXPECT_NE(h.log().back().find("2 failed inverse-kinematics solves"), std::string::npos);
  // on_failure: fault stops the run instead.
  auto f = plugin_block("kinematics.chain_ik");
  f.configure("{" + kChain + ", seed: [0.3, 0.8], weights: [1, 0, 1, 0, 0, 0], on_failure: fault}", 1e-3);
  f.activate();
  fill(r.pose, {2.5, 0, 0, 0, 0, 0});
  f.set_input("reference", r);
  EXPECT_FALSE(f.step().is_ok());
  EXPECT_NE(f.configure_error("{" + kChain + ", seed: [0, 0, 0]}").find("seed: 3 values for a chain of 2 joints"),
            std::string::npos);
}

// A robot file written to the test's folder, with the two-link URDF beside it.
std::string write_robot(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "servoflow_test_chain";
  fs::create_directories(dir);
  fs::copy_file(kSource + "/graphs/two_link/robot.urdf", dir / "robot.urdf", fs::copy_options::overwrite_existing);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

TEST(ChainRobotFile, ErrorsNameTheFileTheLineAndWhatIsValid) {
  const std::string drive =
      "    motor: {R: 0.1, L: 0.001, Km: 0.02, Kb: 0.02, Jm: 0.0001, Bm: 0.001, gear_ratio: 0.02}\n"
      "    counts_per_rev: 4096\n";
  const std::string head = "urdf: robot.urdf\nbase_link: base\ntip_link: tool\nsupply: {voltage_limit: 24}\ndrives:\n";
  const std::string good = head + "  joint1:\n" + drive + "  joint2:\n" + drive;
  auto h = plugin_block("dynamics.chain_inverse");
  EXPECT_EQ(h.configure_error("{robot: " + write_robot("good.yaml", good) + "}"), "");
  struct Case {
    const char* name;
    std::string text;
    std::string expected;
  } cases[] = {
      {"unknown_key.yaml", good + "gravity: 9.81\n", "unknown_key.yaml:12:1: robot file: unknown key 'gravity'; valid: urdf, "
                                                      "base_link, tip_link, supply, drives"},
      {"missing_r.yaml", head + "  joint1:\n    motor: {L: 0.001, Km: 0.02, Kb: 0.02, Jm: 0.0001, Bm: 0.001, gear_ratio: 0.02}\n",
       "missing_r.yaml:7:12: drives.joint1.motor: missing key 'R' (armature resistance, Ohm)"},
      {"bad_number.yaml", head + "  joint1:\n    motor: {R: fast, L: 0.001, Km: 0.02, Kb: 0.02, Jm: 0.0001, Bm: 0.001, "
                                 "gear_ratio: 0.02}\n    counts_per_rev: 4096\n",
       "bad_number.yaml:7:16: drives.joint1.motor.R: expected a number (armature resistance, Ohm), found 'fast'"},
      {"no_joint.yaml", good + "  joint3:\n" + drive,
       "has no joint of that name (the chain's joints: joint1, joint2)"},
      {"missing_drive.yaml", head + "  joint1:\n" + drive, "joint 'joint2' of the chain from 'base' to 'tool'"},
      {"fixed_joint.yaml", good + "  tool_joint:\n" + drive, "motor for joint 'tool_joint': the joint is in"},
      {"bad_link.yaml", "urdf: robot.urdf\nbase_link: base\ntip_link: hand\nsupply: {voltage_limit: 24}\ndrives:\n  joint1:\n" +
                            drive, "hand"},
      {"bad_motor.yaml", head + "  joint1:\n    motor: {R: -1, L: 0.001, Km: 0.02, Kb: 0.02, Jm: 0.0001, Bm: 0.001, "
                                "gear_ratio: 0.02}\n    counts_per_rev: 4096\n  joint2:\n" + drive,
       "bad_motor.yaml:6:3: motor for joint 'joint1'"},
  };
  for (const Case& c : cases) {
    const std::string e = h.configure_error("{robot: " + write_robot(c.name, c.text) + "}");
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ":\n" << e;
  }
  EXPECT_NE(h.configure_error("{robot: /nonexistent/robot.yaml}").find("/nonexistent/robot.yaml: no such robot file"),
            std::string::npos);
  EXPECT_NE(h.configure_error("{}").find("required parameter is missing"), std::string::npos);
}

}  // namespace
}  // namespace servoflow::test
