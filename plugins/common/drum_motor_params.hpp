#pragma once
// The robot file's `motors:` map (graphs/icasbot/robot.yaml: Tables 3 and 2 as rows [d, e, f, a, b]
// per motor and direction, the drum inertia) and the plant_mismatch factors, declared the same way
// by every block that simulates ICaSbot drum motors (plant.cable_robot through
// cable_robot_plant_params.hpp, plant.drum_load) and turned into motor::DrumMotorParams.
// Header-only; build() throws ConfigError. Defaults: the paper's tables.

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "motor/drum_motor.hpp"
#include "pwm_map/pwm_regime.hpp"
#include "servoflow/block.hpp"

namespace servoflow {

struct DrumMotorTablesBinding {
  std::vector<std::vector<double>> ss_up = rows(pwm_map::kIcasbotTable3, true);
  std::vector<std::vector<double>> ss_down = rows(pwm_map::kIcasbotTable3, false);
  std::vector<std::vector<double>> su_up = rows(pwm_map::kIcasbotTable2, true);
  std::vector<std::vector<double>> su_down = rows(pwm_map::kIcasbotTable2, false);
  double inertia = 3.0e-3;
  double plant_mismatch = 1.0;
  std::vector<double> motor_mismatch;  // per motor, times plant_mismatch; empty: 1 for every motor

  void declare(ParamSchema& s) {
    s.add("motors.steady_state.up", &ss_up, "Table 3 upward rows [d, e, f, a, b] per motor: the torque-speed curves");
    s.add("motors.steady_state.down", &ss_down, "Table 3 downward rows per motor");
    s.add("motors.start_up.up", &su_up, "Table 2 upward rows per motor: a tau + b is the breakaway duty");
    s.add("motors.start_up.down", &su_down, "Table 2 downward rows per motor");
    s.add("motors.inertia", &inertia, "drum + reflected motor inertia at the drum", "kg*m^2");
    s.add("plant_mismatch", &plant_mismatch, "the motors need this factor times the tables' PWM (1 = as calibrated)");
    s.add("motor_mismatch", &motor_mismatch,
          "per motor, a further factor on plant_mismatch (a study's motor-to-motor spread); empty: 1 for each");
  }

  // The first `count` motors (the tables may list more), each with max_substep.
  std::vector<motor::DrumMotorParams> build(std::size_t count, double max_substep) const {
    try {
      const auto ss = pwm_map::pwm_tables_from_rows(ss_up, ss_down, "motors.steady_state");
      const auto su = pwm_map::pwm_tables_from_rows(su_up, su_down, "motors.start_up");
      if (ss.size() < count || su.size() < count)
        throw std::invalid_argument("motors: " + std::to_string(count) + " drums need as many rows per table, got " +
                                    std::to_string(ss.size()) + " (steady_state) and " + std::to_string(su.size()) +
                                    " (start_up)");
      if (!motor_mismatch.empty() && motor_mismatch.size() != count)
        throw std::invalid_argument("motor_mismatch: " + std::to_string(count) + " drums need " + std::to_string(count) +
                                    " factors (or none), got " + std::to_string(motor_mismatch.size()));
      std::vector<motor::DrumMotorParams> out(count);
      for (std::size_t i = 0; i < count; ++i) {
        out[i].steady_state = ss[i];
        out[i].start_up = su[i];
        out[i].inertia = inertia;
        out[i].plant_mismatch = plant_mismatch * (motor_mismatch.empty() ? 1.0 : motor_mismatch[i]);
        out[i].max_substep = max_substep;
      }
      return out;
    } catch (const std::invalid_argument& e) {
      throw ConfigError(e.what());
    }
  }

 private:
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
