// plant.drum_load; see drum_load_plant_block.hpp.

#include "drum_load_plant_block.hpp"

#include <cmath>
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

DrumLoadPlantBlock::DrumLoadPlantBlock()
    : ss_up_(rows(pwm_map::kIcasbotTable3, true)),
      ss_down_(rows(pwm_map::kIcasbotTable3, false)),
      su_up_(rows(pwm_map::kIcasbotTable2, true)),
      su_down_(rows(pwm_map::kIcasbotTable2, false)) {}

void DrumLoadPlantBlock::declare_params(ParamSchema& s) {
  s.add("channels", &channels_, "number of drum motors, each with its own hanging mass");
  s.add("motors.steady_state.up", &ss_up_, "Table 3 upward rows [d, e, f, a, b] per motor: the torque-speed curves");
  s.add("motors.steady_state.down", &ss_down_, "Table 3 downward rows per motor");
  s.add("motors.start_up.up", &su_up_, "Table 2 upward rows per motor: a tau + b is the breakaway duty");
  s.add("motors.start_up.down", &su_down_, "Table 2 downward rows per motor");
  s.add("motors.inertia", &inertia_, "drum + reflected motor inertia at the drum", "kg*m^2");
  s.add("plant_mismatch", &plant_mismatch_, "the motors need this factor times the tables' PWM (1 = as calibrated)");
  s.add("mass", &mass_, "mass hanging on each drum's cable", "kg");
  s.add("drum_radius", &drum_radius_, "radius the cable winds on", "m");
  s.add("gravity", &gravity_, "gravitational acceleration", "m/s^2");
  s.add("substep", &substep_, "largest integration step inside a tick", "s");
  s.add("counts_per_rev", &counts_per_rev_, "drum encoder counts per revolution (600 lines x 4)");
}

void DrumLoadPlantBlock::configure(ConfigureContext& ctx) {
  if (channels_ < 1 || channels_ > kMaxChannels) throw ConfigError("channels must be 1.." + std::to_string(kMaxChannels));
  drums_.clear();
  try {
    const auto ss = pwm_map::pwm_tables_from_rows(ss_up_, ss_down_, "motors.steady_state");
    const auto su = pwm_map::pwm_tables_from_rows(su_up_, su_down_, "motors.start_up");
    if (ss.size() < static_cast<std::size_t>(channels_) || su.size() < static_cast<std::size_t>(channels_))
      throw std::invalid_argument("motors: " + std::to_string(channels_) + " channels need as many rows per table, got " +
                                  std::to_string(ss.size()) + " (steady_state) and " + std::to_string(su.size()) +
                                  " (start_up)");
    for (int i = 0; i < channels_; ++i) {
      motor::DrumMotorParams p;
      p.steady_state = ss[static_cast<std::size_t>(i)];
      p.start_up = su[static_cast<std::size_t>(i)];
      p.inertia = inertia_;
      p.plant_mismatch = plant_mismatch_;
      p.max_substep = substep_;
      drums_.emplace_back(p, motor::HangingLoad{mass_, drum_radius_, gravity_});
    }
    encoder_.emplace(estimation::EncoderConfig{counts_per_rev_, false});
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  ctx.input("pwm", pwm_, channels_, "1", "signed duty per drum (fraction, + winds: lifts the mass)");
  ctx.output("drum_state", state_, channels_, "rad", "true drum angle, speed, acceleration; effort = cable tension (N)");
  ctx.output("sensors", sensors_, channels_, "1", "encoder counts and load-cell tensions (N)", channels_);
}

void DrumLoadPlantBlock::activate() {
  for (auto& d : drums_) d.reset();
}

void DrumLoadPlantBlock::publish() {
  JointState& s = state_.value();
  SensorFrame& f = sensors_.value();
  for (int i = 0; i < channels_; ++i) {
    const motor::HangingLoadDrum& d = drums_[static_cast<std::size_t>(i)];
    s.position[i] = d.state().angle;
    s.velocity[i] = d.state().speed;
    s.acceleration[i] = d.state().acceleration;
    s.effort[i] = d.tension();
    f.encoder_counts[i] = static_cast<std::int32_t>(encoder_->quantise(d.state().angle));
    f.load_cells[i] = d.tension();
  }
}

Status DrumLoadPlantBlock::step(const StepContext& ctx) {
  if (ctx.tick > 0)
    for (int i = 0; i < channels_; ++i)
      drums_[static_cast<std::size_t>(i)].step(pwm_.has_data() ? pwm_->value[i] : 0.0, ctx.dt);
  publish();
  return std::isfinite(state_.value().position[0]) ? Status::ok() : Status::fault("drum state is not finite");
}

}  // namespace servoflow
