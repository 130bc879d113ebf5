// The plant family: plant.dc_motor's steady state against the motor's closed form, plant.two_link
// holding its rest pose with the gravity torque of the closed-form arm, plant.cable_robot's rest
// tensions against the platform's force and moment balance, plant.drum_load's steady speed against
// the inverse of the paper's Table 3 (its construction), and every plant's one-tick delay.
// motor_model: physical: both ICaSbot plants against the components driven the same way, the
// drum's steady speed against the physical motor's closed form, and the errors for missing rows.

#include <cmath>

#include <yaml-cpp/yaml.h>

#include "block_test.hpp"
#include "kinematics/cable_robot.hpp"
#include "motor/hanging_load_drum.hpp"
#include "plants/cable_robot_plant.hpp"
#include "pwm_map/pwm_tables.hpp"

namespace servoflow::test {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TEST(DcMotorPlant, SteadySpeedIsKmVOverRBPlusKmKb) {
  const double R = 1.0, L = 1e-3, Km = 0.05, Kb = 0.05, Jm = 1e-5, Bm = 1e-5, r = 0.1, V = 10.0;
  auto h = plugin_block("plant.dc_motor");
  h.configure("{motor: {R: 1.0, L: 1e-3, Km: 0.05, Kb: 0.05, Jm: 1e-5, Bm: 1e-5, gear_ratio: 0.1}, counts_per_rev: 4096}");
  EXPECT_FALSE(h.block().direct_feedthrough());
  h.activate();
  ActuatorCommand v = h.message<ActuatorCommand>("voltage");
  v.value[0] = V;
  h.set_input("voltage", v);
  ASSERT_TRUE(h.step().is_ok());
  EXPECT_EQ(h.output<JointState>("truth").position[0], 0.0);  // tick 0 publishes the initial state
  for (int k = 1; k <= 300; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  (void)Jm;
  const double w = Km * V / (R * Bm + Km * Kb);  // motor side, rad/s
  const double i = (V - Kb * w) / R;
  const JointState& s = h.output<JointState>("truth");
  EXPECT_NEAR(s.velocity[0], r * w, 1e-9 * r * w);
  EXPECT_NEAR(s.effort[0], Km * i / r, 1e-9);
  EXPECT_NEAR(s.acceleration[0], 0.0, 1e-6);
  (void)L;
  const SensorFrame& f = h.output<SensorFrame>("sensors");
  EXPECT_EQ(f.encoder_counts[0], static_cast<std::int32_t>(std::floor(s.position[0] * 4096 / kTwoPi)));
}

TEST(TwoLinkPlant, RestHoldsThePoseAgainstGravity) {
  const double q1 = 0.3, q2 = -0.5, g = 9.81;  // default arm: l = 1 m, m = 1 kg, point masses
  auto h = plugin_block("plant.two_link");
  h.configure("{initial_position: [0.3, -0.5]}", 1e-3);
  EXPECT_FALSE(h.block().direct_feedthrough());
  h.activate();
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  const JointState& s = h.output<JointState>("truth");
  EXPECT_NEAR(s.position[0], q1, 1e-9);
  EXPECT_NEAR(s.position[1], q2, 1e-9);
  EXPECT_NEAR(s.velocity.head<2>().norm(), 0.0, 1e-9);
  const JointState& tau = h.output<JointState>("load_torque");
  EXPECT_NEAR(tau.effort[0], 2 * g * std::cos(q1) + g * std::cos(q1 + q2), 1e-6);
  EXPECT_NEAR(tau.effort[1], g * std::cos(q1 + q2), 1e-6);
  EXPECT_NE(h.configure_error("{initial_velocity: [1, 0]}").find("need initial: state"), std::string::npos);
  EXPECT_NE(h.configure_error("{initial: moving}").find("valid: rest, state"), std::string::npos);
}

TEST(CableRobotPlant, RestTensionsBalanceTheWeight) {
  const kinematics::CableRobotGeometry geo = kinematics::make_icasbot_geometry();
  const kinematics::Vector6d home = kinematics::icasbot_home_pose();
  ASSERT_EQ(home.tail<3>().norm(), 0.0);
  auto h = plugin_block("plant.cable_robot");
  h.configure("{platform: {mass: 1.0269, gravity: 9.81}}", 1e-3);
  EXPECT_EQ(h.output_spec("sensors").aux_size, 6);
  h.activate();
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  const JointState& d = h.output<JointState>("drum_state");
  Eigen::Vector3d force(0, 0, 1.0269 * 9.81), moment = Eigen::Vector3d::Zero();
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d b = geo.platform_points[static_cast<std::size_t>(i)];
    const Eigen::Vector3d u = (geo.anchors[static_cast<std::size_t>(i)] - (home.head<3>() + b)).normalized();
    force += d.effort[i] * u;
    moment += b.cross(d.effort[i] * u);
    EXPECT_EQ(h.output<SensorFrame>("sensors").encoder_counts[i], 0) << "drums held at rest";
    EXPECT_DOUBLE_EQ(h.output<SensorFrame>("sensors").load_cells[i], d.effort[i]);  // no noise
  }
  EXPECT_LT(force.norm(), 1e-6);
  EXPECT_LT(moment.norm(), 1e-6);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(h.output<TaskState>("pose").pose[j], home[j], 1e-9);
}

// n (rpm) with table(n, tau) = duty (%), by bisection on the increasing part of the curve.
double table3_speed(const pwm_map::PwmPolynomial& p, double tau, double duty_percent) {
  double lo = 0.0, hi = 50.0;  // the fitted range
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (p(mid, tau) < duty_percent ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(DrumLoadPlant, SteadySpeedIsTable3sInverseAndRestHoldsTheMass) {
  const double m = 0.2, r = 0.015, g = 9.81;
  auto h = plugin_block("plant.drum_load");
  h.configure("{channels: 2, mass: 0.2, drum_radius: 0.015, gravity: 9.81}", 1e-3);
  h.activate();
  ASSERT_TRUE(h.step().is_ok());
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(h.output<JointState>("drum_state").effort[i], m * g, 1e-12);
  ActuatorCommand u = h.message<ActuatorCommand>("pwm");
  fill(u.value, {0.20, 0.15});
  h.set_input("pwm", u);
  for (int k = 0; k < 4000; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
  }
  const JointState& s = h.output<JointState>("drum_state");
  const double tau = r * m * g;
  for (int i = 0; i < 2; ++i) {
    const double want = table3_speed(pwm_map::kIcasbotTable3[static_cast<std::size_t>(i)].up, tau, 100 * u.value[i]);
    EXPECT_NEAR(s.velocity[i] * 60 / kTwoPi, want, 1e-3) << "motor " << i;
    EXPECT_NEAR(s.effort[i], m * g, 1e-9);  // lifting at constant speed: tension = weight
  }
}

const std::string kRobotFile = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/icasbot/robot.yaml";

// The robot file's physical motors, read independently of the plants' binding.
std::vector<motor::PhysicalDrumMotorParams> robot_file_physical_motors(double max_substep) {
  const YAML::Node n = YAML::LoadFile(kRobotFile)["drum_motors_physical"];
  motor::PhysicalDrumMotorParams common;
  common.supply_voltage = n["supply_voltage"].as<double>();
  common.gear_ratio = n["gear_ratio"].as<double>();
  common.inductance = n["inductance"].as<double>();
  common.efficiency_drive = n["efficiency_drive"].as<double>();
  common.efficiency_back = n["efficiency_back"].as<double>();
  common.dead_band = n["dead_band"].as<double>();
  common.max_substep = max_substep;
  using Rows = std::vector<std::vector<double>>;
  return motor::physical_drum_motors_from_rows(common, n["motor"].as<Rows>(), n["up"].as<Rows>(), n["down"].as<Rows>(),
                                               "robot.yaml");
}

// Steady duty of the physical model at drum speed w >= 0 in direction dir, written out from its
// equations (bridge, armature at di/dt = 0, gearbox, friction), not through the component.
double physical_steady_duty(const motor::PhysicalDrumMotorParams& p, double w, int dir, double load) {
  const motor::DrumFriction& f = dir > 0 ? p.up : p.down;
  const double friction = f.coulomb + f.stribeck * std::exp(-(w / f.stribeck_speed) * (w / f.stribeck_speed)) +
                          f.viscous * w + p.load_friction * std::abs(load);
  const double t_gear = load + dir * friction;  // what the gearbox must put on the drum
  const double ke = p.gear_ratio * p.torque_constant;
  const double ideal = t_gear * dir >= 0.0 ? t_gear / p.efficiency_drive : t_gear * p.efficiency_back;
  const double v = p.resistance * ideal / ke + ke * dir * w;
  return v / p.supply_voltage;  // dead_band 0 in the robot file
}

TEST(DrumLoadPlant, PhysicalModelIsTheComponentAndTurnsAtItsClosedFormSpeed) {
  const double m = 0.2, r = 0.015, g = 9.81, dt = 1e-3;
  const auto motors = robot_file_physical_motors(1e-4);
  ASSERT_EQ(motors[0].dead_band, 0.0);
  auto h = plugin_block("plant.drum_load");
  h.configure("{channels: 2, mass: 0.2, drum_radius: 0.015, gravity: 9.81, motor_model: physical, "
              "drum_motors_physical: \"${drum_motors_physical}\"}",
              dt, kRobotFile);
  h.activate();
  ASSERT_TRUE(h.step().is_ok());
  std::vector<motor::PhysicalHangingLoadDrum> ref;
  for (int i = 0; i < 2; ++i) ref.emplace_back(motors[static_cast<std::size_t>(i)], motor::HangingLoad{m, r, g});
  const double duty[2] = {0.20, -0.12};  // motor 1 lifts, motor 2 lowers (Table 3 down needs ~ 6 % at rest)
  h.set_input("pwm", actuator(h, "pwm", {duty[0], duty[1]}));
  for (int k = 1; k <= 8000; ++k) {
    ASSERT_TRUE(h.step().is_ok());
    ASSERT_EQ(h.allocations(), 0);
    const JointState& s = h.output<JointState>("drum_state");
    for (int i = 0; i < 2; ++i) {
      auto& d = ref[static_cast<std::size_t>(i)];
      d.step(duty[i], dt);
      ASSERT_NEAR(s.position[i], d.state().angle, 1e-12) << "motor " << i << " tick " << k;
      ASSERT_NEAR(s.velocity[i], d.state().speed, 1e-12);
      ASSERT_NEAR(s.acceleration[i], d.state().acceleration, 1e-12);
      ASSERT_NEAR(s.effort[i], d.tension(), 1e-12);
    }
  }
  const JointState& s = h.output<JointState>("drum_state");
  const double tau = r * m * g;
  for (int i = 0; i < 2; ++i) {
    const int dir = duty[i] > 0 ? 1 : -1;
    const auto& p = motors[static_cast<std::size_t>(i)];
    ASSERT_EQ(dir * s.velocity[i] > 0.0, true) << "motor " << i << " turns the way it is driven";
    // The speed where the closed form needs exactly the applied duty, by bisection.
    double lo = 0.0, hi = 20.0;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (dir * physical_steady_duty(p, mid, dir, tau) < std::abs(duty[i]) ? lo : hi) = mid;
    }
    EXPECT_NEAR(s.velocity[i], dir * 0.5 * (lo + hi), 1e-9) << "motor " << i;
    EXPECT_NEAR(s.effort[i], m * g, 1e-9);  // constant speed: tension = weight
  }
}

TEST(DrumLoadPlant, PhysicalModelNeedsTheRobotFilesRows) {
  auto h = plugin_block("plant.drum_load");
  std::string e = h.configure_error("{channels: 2, motor_model: physical}");
  EXPECT_NE(e.find("motor_model: physical needs drum_motors_physical"), std::string::npos) << e;
  e = h.configure_error("{motor_model: physics}");
  EXPECT_NE(e.find("table_inverse"), std::string::npos) << e;
  EXPECT_NE(e.find("physical"), std::string::npos) << e;
  e = h.configure_error("{channels: 1, motor_model: physical, drum_motors_physical: {motor: [[2.1, 0.0018, 0.003]], "
                        "up: [[0, 0.08, 3.7, 0.01, 0.1, 0.3]], down: [[0.03, 0.07, 4.2, 0, 0.11, 0.4]]}}");
  EXPECT_NE(e.find("drum_motors_physical.motor"), std::string::npos) << e;
  e = h.configure_error("{channels: 1, motor_model: physical, drum_motors_physical: {motor: [[2.1, 0.0018, 0.003, 0.2]], "
                        "up: [[0, 0.08, 3.7, 0.01, 0.1, 0.3]], down: []}}");
  EXPECT_NE(e.find("one row per motor"), std::string::npos) << e;
  e = h.configure_error("{channels: 1, motor_model: physical, drum_motors_physical: {motor: [[-2.1, 0.0018, 0.003, 0.2]], "
                        "up: [[0, 0.08, 3.7, 0.01, 0.1, 0.3]], down: [[0.03, 0.07, 4.2, 0, 0.11, 0.4]]}}");
  EXPECT_NE(e.find("motor 1: PhysicalDrumMotor: resistance must be finite and > 0"), std::string::npos) << e;
  e = h.configure_error("{channels: 3, motor_model: physical, drum_motors_physical: \"${drum_motors_physical}\"}", 1e-3,
                        kRobotFile);
  EXPECT_EQ(e, "");
  e = h.configure_error("{channels: 7, motor_model: physical, drum_motors_physical: \"${drum_motors_physical}\"}", 1e-3,
                        kRobotFile);
  EXPECT_NE(e.find("7 drums need as many motor rows, got 6"), std::string::npos) << e;
}

TEST(CableRobotPlant, PhysicalModelIsTheComponentAndRestsBalancingTheWeight) {
  const double dt = 1e-3;
  auto h = plugin_block("plant.cable_robot");
  h.configure("{motor_model: physical, drum_motors_physical: \"${drum_motors_physical}\", substep: 5.0e-4}",
              dt, kRobotFile);
  h.activate();
  plants::CableRobotPlantParams p;  // both: the default geometry and platform (the robot file's)
  p.motor_model = motor::DrumMotorModel::physical;
  const auto motors = robot_file_physical_motors(motor::PhysicalDrumMotorParams{}.max_substep);
  for (std::size_t i = 0; i < 6; ++i) p.physical_motors[i] = motors[i];
  p.substep = 5.0e-4;
  plants::CableRobotPlant ref(p);
  // At rest under zero duty every drum is held by its static friction: the weight is balanced.
  for (int k = 0; k < 5; ++k) ASSERT_TRUE(h.step().is_ok());
  const kinematics::Vector6d home = kinematics::icasbot_home_pose();
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(h.output<TaskState>("pose").pose[j], home[j], 1e-12);
  EXPECT_NEAR(h.output<JointState>("drum_state").effort.head<6>().sum(), 6 * 1.962, 0.05);
  EXPECT_NEAR(h.output<JointState>("drum_state").effort.head<6>().sum(), ref.state().tension.sum(), 1e-9);
  // Lifting the platform: every drum winds at 20 % duty; block and component stay together.
  const kinematics::Vector6d duty = kinematics::Vector6d::Constant(0.2);
  h.set_input("pwm", actuator(h, "pwm", {0.2, 0.2, 0.2, 0.2, 0.2, 0.2}));
  for (int k = 1; k < 5; ++k) ref.step(kinematics::Vector6d::Zero(), dt);  // the block's ticks 1-4
  for (int k = 0; k < 600; ++k) {
    ASSERT_TRUE(h.step().is_ok()) << "tick " << k;
    ASSERT_EQ(h.allocations(), 0);
    ref.step(duty, dt);
    const TaskState& x = h.output<TaskState>("pose");
    const JointState& d = h.output<JointState>("drum_state");
    for (int j = 0; j < 6; ++j) {
      ASSERT_NEAR(x.pose[j], ref.state().pose[j], 1e-12) << "tick " << k;
      ASSERT_NEAR(d.velocity[j], ref.state().drum_speed[j], 1e-12);
      ASSERT_NEAR(d.effort[j], ref.state().tension[j], 1e-9);
    }
  }
  EXPECT_GT(ref.state().drum_speed.minCoeff(), 0.5) << "every drum winds";
  EXPECT_FALSE(ref.state().slack);
}

}  // namespace
}  // namespace servoflow::test
