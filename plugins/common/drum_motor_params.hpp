#pragma once
// The robot file's `motors:` map (graphs/icasbot/robot.yaml: Tables 3 and 2 as rows [d, e, f, a, b]
// per motor and direction, the drum inertia) and the plant_mismatch factors, declared the same way
// by every block that simulates ICaSbot drum motors (plant.cable_robot through
// cable_robot_plant_params.hpp, plant.drum_load) and turned into motor::DrumMotorParams.
// `motor_model: physical` selects the physical motors of the robot file's `drum_motors_physical`
// (components/motor/physical_drum_motor.hpp) instead. Header-only; build() and build_physical()
// throw std::invalid_argument. Defaults: the paper's tables.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "motor/drum_motor.hpp"
#include "motor/physical_drum_motor.hpp"
#include "pwm_map/pwm_regime.hpp"
#include "servoflow/sdk/block.hpp"

namespace servoflow {

struct DrumMotorTablesBinding {
  std::vector<std::vector<double>> ss_up = rows(pwm_map::kIcasbotTable3, true);
  std::vector<std::vector<double>> ss_down = rows(pwm_map::kIcasbotTable3, false);
  std::vector<std::vector<double>> su_up = rows(pwm_map::kIcasbotTable2, true);
  std::vector<std::vector<double>> su_down = rows(pwm_map::kIcasbotTable2, false);
  double inertia = 3.0e-3;
  double plant_mismatch = 1.0;
  std::vector<double> motor_mismatch;  // per motor, times plant_mismatch; empty: 1 for every motor
  motor::DrumMotorModel model = motor::DrumMotorModel::table_inverse;
  motor::PhysicalDrumMotorParams physical_common;  // drum_motors_physical's scalars
  std::vector<std::vector<double>> physical_motor, physical_up, physical_down;  // its rows; empty: not given

  void declare(ParamSchema& s) {
    s.add("motors.steady_state.up", &ss_up, "Table 3 upward rows [d, e, f, a, b] per motor: the torque-speed curves")
        .columns(5);
    s.add("motors.steady_state.down", &ss_down, "Table 3 downward rows per motor").columns(5);
    s.add("motors.start_up.up", &su_up, "Table 2 upward rows per motor: a tau + b is the breakaway duty").columns(5);
    s.add("motors.start_up.down", &su_down, "Table 2 downward rows per motor").columns(5);
    s.add("motors.inertia", &inertia, "drum + reflected motor inertia at the drum", "kg*m^2").positive().finite();
    s.add("plant_mismatch", &plant_mismatch, "the motors need this factor times the tables' PWM (1 = as calibrated)")
        .positive()
        .finite();
    s.add("motor_mismatch", &motor_mismatch,
          "per motor, a further factor on plant_mismatch (a study's motor-to-motor spread); empty: 1 for each");
    s.add_enum("motor_model", &model,
               {{"table_inverse", motor::DrumMotorModel::table_inverse}, {"physical", motor::DrumMotorModel::physical}},
               "drum motor: the inverse of Table 3 (motors.*) or the DC motor identified from Tables 2-3 "
               "(drum_motors_physical.*)");
    motor::PhysicalDrumMotorParams& c = physical_common;
    s.add("drum_motors_physical.supply_voltage", &c.supply_voltage, "H-bridge supply (motor_model: physical)", "V")
        .positive()
        .finite();
    s.add("drum_motors_physical.gear_ratio", &c.gear_ratio, "motor turns per drum turn").positive().finite();
    s.add("drum_motors_physical.inductance", &c.inductance, "armature inductance", "H").non_negative().finite();
    s.add("drum_motors_physical.efficiency_drive", &c.efficiency_drive, "gearbox efficiency, motor driving").range(0.0, 1.0);
    s.add("drum_motors_physical.efficiency_back", &c.efficiency_back, "gearbox efficiency, back-driven").range(0.0, 1.0);
    s.add("drum_motors_physical.dead_band", &c.dead_band, "bridge dead band (duty fraction)").range(0.0, 0.99);
    s.add("drum_motors_physical.motor", &physical_motor,
          "per motor [resistance ohm, torque_constant N*m/A, inertia kg*m^2 at the drum, load_friction]")
        .columns(4);
    s.add("drum_motors_physical.up", &physical_up,
          "per motor, winding: [coulomb, stribeck N*m, stribeck_speed rad/s, viscous N*m*s/rad, breakaway N*m, "
          "static_load_friction]")
        .columns(6);
    s.add("drum_motors_physical.down", &physical_down, "per motor, paying out: as drum_motors_physical.up").columns(6);
  }

  // motor_model: physical: the first `count` physical motors, each with max_substep; plant_mismatch
  // and motor_mismatch scale the supply voltage down (the motor needs that factor times the duty).
  std::vector<motor::PhysicalDrumMotorParams> build_physical(std::size_t count, double max_substep) const {
    if (physical_motor.empty())
      throw std::invalid_argument(
          "motor_model: physical needs drum_motors_physical (rows motor, up, down: the robot file's "
          "drum_motors_physical, e.g. drum_motors_physical: ${drum_motors_physical}); valid models: table_inverse, physical");
    auto all = motor::physical_drum_motors_from_rows(physical_common, physical_motor, physical_up, physical_down,
                                                     "drum_motors_physical");
    if (all.size() < count)
      throw std::invalid_argument("drum_motors_physical: " + std::to_string(count) + " drums need as many motor rows, got " +
                                  std::to_string(all.size()));
    check_mismatch(count);
    all.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      all[i].supply_voltage /= plant_mismatch * (motor_mismatch.empty() ? 1.0 : motor_mismatch[i]);
      all[i].max_substep = max_substep;
    }
    return all;
  }

  // The first `count` motors (the tables may list more), each with max_substep.
  std::vector<motor::DrumMotorParams> build(std::size_t count, double max_substep) const {
    const auto ss = pwm_map::pwm_tables_from_rows(ss_up, ss_down, "motors.steady_state");
    const auto su = pwm_map::pwm_tables_from_rows(su_up, su_down, "motors.start_up");
    if (ss.size() < count || su.size() < count)
      throw std::invalid_argument("motors: " + std::to_string(count) + " drums need as many rows per table, got " +
                                  std::to_string(ss.size()) + " (steady_state) and " + std::to_string(su.size()) +
                                  " (start_up)");
    check_mismatch(count);
    std::vector<motor::DrumMotorParams> out(count);
    for (std::size_t i = 0; i < count; ++i) {
      out[i].steady_state = ss[i];
      out[i].start_up = su[i];
      out[i].inertia = inertia;
      out[i].plant_mismatch = plant_mismatch * (motor_mismatch.empty() ? 1.0 : motor_mismatch[i]);
      out[i].max_substep = max_substep;
    }
    return out;
  }

 private:
  void check_mismatch(std::size_t count) const {
    if (!motor_mismatch.empty() && motor_mismatch.size() != count)
      throw std::invalid_argument("motor_mismatch: " + std::to_string(count) + " drums need " + std::to_string(count) +
                                  " factors (or none), got " + std::to_string(motor_mismatch.size()));
  }
  static std::vector<std::vector<double>> rows(
      const std::array<pwm_map::MotorPwmTable, pwm_map::kIcasbotMotorCount>& t, bool up) {
    std::vector<std::vector<double>> out;
    for (const auto& m : t) {
      const auto& r = up ? m.up : m.down;
      out.push_back({r.d, r.e, r.f, r.a, r.b});
    }
    return out;
  }
};

}  // namespace servoflow
