// plant.cable_robot; see cable_robot_plant_block.hpp.

#include "cable_robot_plant_block.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include "pwm_map/pwm_regime.hpp"

namespace servoflow {

namespace {
std::vector<std::vector<double>> rows(const std::array<pwm_map::MotorPwmTable, pwm_map::kIcasbotMotorCount>& t, bool up) {
  std::vector<std::vector<double>> out;
  for (const auto& m : t) {
    const auto& p = up ? m.up : m.down;
    out.push_back({p.d, p.e, p.f, p.a, p.b});
  }
  return out;
}
}  // namespace

CableRobotPlantBlock::CableRobotPlantBlock()
    : ss_up_(rows(pwm_map::kIcasbotTable3, true)),
      ss_down_(rows(pwm_map::kIcasbotTable3, false)),
      su_up_(rows(pwm_map::kIcasbotTable2, true)),
      su_down_(rows(pwm_map::kIcasbotTable2, false)) {}

void CableRobotPlantBlock::declare_params(ParamSchema& s) {
  robot_params_.declare(s);
  platform_params_.declare(s);
  s.add("motors.steady_state.up", &ss_up_, "Table 3 upward rows [d, e, f, a, b] per motor: the torque-speed curves");
  s.add("motors.steady_state.down", &ss_down_, "Table 3 downward rows per motor");
  s.add("motors.start_up.up", &su_up_, "Table 2 upward rows per motor: a tau + b is the breakaway duty");
  s.add("motors.start_up.down", &su_down_, "Table 2 downward rows per motor");
  s.add("motors.inertia", &inertia_, "drum + reflected motor inertia at the drum", "kg*m^2");
  s.add("plant_mismatch", &plant_mismatch_, "the motors need this factor times the tables' PWM (1 = as calibrated)");
  s.add("substep", &substep_, "largest integration step inside a tick", "s");
  s.add("counts_per_rev", &counts_per_rev_, "drum encoder counts per revolution (600 lines x 4)");
  s.add("load_cell_noise_std", &noise_std_, "std of the Gaussian load-cell noise", "N");
  s.add("seed", &seed_, "seed of the load-cell noise (std::mt19937_64)");
  s.add("initial_pose", &initial_pose_, "pose at t = 0, at rest; empty = geometry.reference_pose", "m, rad");
}

void CableRobotPlantBlock::configure(ConfigureContext& ctx) {
  plants::CableRobotPlantParams p;
  p.geometry = robot_params_.geometry();
  if (p.geometry.cable_count() != 6)
    throw ConfigError("geometry: plant.cable_robot models exactly 6 cables, got " + std::to_string(p.geometry.cable_count()));
  p.reference_pose = robot_params_.reference();
  p.platform = platform_params_.build(robot_params_.axis());
  try {
    const auto ss = pwm_map::pwm_tables_from_rows(ss_up_, ss_down_, "motors.steady_state");
    const auto su = pwm_map::pwm_tables_from_rows(su_up_, su_down_, "motors.start_up");
    if (ss.size() != 6 || su.size() != 6)
      throw std::invalid_argument("motors: need 6 rows per table (one per drum), got " + std::to_string(ss.size()) +
                                  " and " + std::to_string(su.size()));
    for (std::size_t i = 0; i < 6; ++i) {
      p.motors[i].steady_state = ss[i];
      p.motors[i].start_up = su[i];
      p.motors[i].inertia = inertia_;
      p.motors[i].plant_mismatch = plant_mismatch_;
    }
    p.substep = substep_;
    p.encoder_counts_per_rev = counts_per_rev_;
    p.load_cell_noise_std = noise_std_;
    p.seed = static_cast<std::uint64_t>(seed_);
    initial_ = initial_pose_.empty() ? p.reference_pose : kinematics::pose_from_list(initial_pose_, "initial_pose");
    plant_.emplace(p);
    plant_->reset(initial_);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  if (plant_->state().slack)
    throw ConfigError("initial_pose: some cable would be slack at rest there (min tension " +
                      std::to_string(plant_->state().tension.minCoeff()) + " N)");
  ctx.input("pwm", pwm_, 6, "1", "signed duty per drum (fraction, + winds)");
  ctx.output("pose", pose_, 6, "m,rad", "true platform pose, twist, acceleration");
  ctx.output("drum_state", drums_, 6, "rad", "true drum angle, speed, acceleration; effort = cable tension (N)");
  ctx.output("sensors", sensors_, 6, "1", "encoder counts and load-cell tensions (N)", 6);
}

void CableRobotPlantBlock::activate() { plant_->reset(initial_); }

void CableRobotPlantBlock::publish() {
  const plants::CableRobotPlantState& s = plant_->state();
  TaskState& x = pose_.value();
  x.pose = s.pose;
  x.twist = s.pose_rate;
  x.acceleration = s.pose_accel;
  JointState& d = drums_.value();
  d.position.head<6>() = s.drum_angle;
  d.velocity.head<6>() = s.drum_speed;
  d.acceleration.head<6>() = s.drum_accel;
  d.effort.head<6>() = s.tension;
  SensorFrame& f = sensors_.value();
  const plants::CableRobotSensors& m = plant_->sensors();
  for (int i = 0; i < 6; ++i) f.encoder_counts[i] = static_cast<std::int32_t>(m.encoder_counts[static_cast<std::size_t>(i)]);
  f.load_cells.head<6>() = m.load_cell_tension;
}

Status CableRobotPlantBlock::step(const StepContext& ctx) {
  if (ctx.tick > 0) {
    kinematics::Vector6d duty = kinematics::Vector6d::Zero();
    if (pwm_.has_data()) duty = pwm_->value.head<6>();
    plant_->step(duty, ctx.dt);
  }
  publish();
  const plants::CableRobotPlantState& s = plant_->state();
  if (s.slack) {
    unsigned mask = 0;
    for (int i = 0; i < 6; ++i)
      if (!(s.tension[i] > 0.0)) mask |= 1u << i;
    std::snprintf(fault_message_, sizeof fault_message_,
                  "slack cable (mask 0x%02x, min tension %.4f N): the rigid-cable model does not hold", mask,
                  s.tension.minCoeff());
    return Status::fault(fault_message_);
  }
  if (s.fk_failed) {
    std::snprintf(fault_message_, sizeof fault_message_, "forward kinematics failed (residual %.3g m)", s.fk_residual);
    return Status::fault(fault_message_);
  }
  return Status::ok();
}

}  // namespace servoflow
