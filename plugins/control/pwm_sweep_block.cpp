// control.pwm_sweep; see pwm_sweep_block.hpp. Registered in pid_block.cpp's SERVOFLOW_PLUGIN.

#include "pwm_sweep_block.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace servoflow {

void PwmSweepBlock::declare_params(ParamSchema& s) {
  s.add("channels", &channels_, "number of outputs (every channel gets the same duty)");
  s.add("up.from", &up_from_, "first upward (winding) level, duty fraction");
  s.add("up.to", &up_to_, "last upward level (inclusive), duty fraction");
  s.add("up.increment", &up_increment_, "step between upward levels, duty fraction");
  s.add("down.from", &down_from_, "first downward (paying-out) level, duty magnitude");
  s.add("down.to", &down_to_, "last downward level (inclusive), duty magnitude");
  s.add("down.increment", &down_increment_, "step between downward levels, duty magnitude");
  s.add("directions", &directions_, "which directions to sweep").one_of({"both", "up", "down"});
  s.add("order", &order_,
        "interleaved: level k up then level k down (the load wanders less than with all up first); up_then_down: all up, then all down")
      .one_of({"interleaved", "up_then_down"});
  s.add("step_duration", &step_duration_, "time each level is held", "s");
  s.add("rest_duration", &rest_duration_, "zero duty after each step, so the next starts from rest", "s");
  s.add("start_delay", &start_delay_, "zero duty before the first step", "s");
  s.add("unit", &unit_, "unit of the command: 1 for a duty fraction, % for percent").one_of({"1", "%"});
  s.add("load_mass", &load_mass_, "the mass hanging on each drum (recorded for servoflow fit: tau = r m g)", "kg");
  s.add("drum_radius", &drum_radius_, "drum radius (recorded for servoflow fit)", "m");
  s.add("gravity", &gravity_, "gravitational acceleration (recorded for servoflow fit)", "m/s^2");
}

void PwmSweepBlock::configure(ConfigureContext& ctx) {
  if (channels_ < 1 || channels_ > kMaxChannels) throw ConfigError("channels must be 1.." + std::to_string(kMaxChannels));
  if (!(load_mass_ > 0.0) || !(drum_radius_ > 0.0) || !(gravity_ > 0.0))
    throw ConfigError("load_mass, drum_radius and gravity must be > 0 (kg, m, m/s^2)");
  control::PwmSweepConfig c;
  try {
    if (directions_ != "down") c.up_levels = control::pwm_levels(up_from_, up_to_, up_increment_, "up");
    if (directions_ != "up") c.down_levels = control::pwm_levels(down_from_, down_to_, down_increment_, "down");
    c.order = order_ == "interleaved" ? control::SweepOrder::kInterleaved : control::SweepOrder::kUpThenDown;
    c.step_duration = step_duration_;
    c.rest_duration = rest_duration_;
    c.start_delay = start_delay_;
    sweep_.emplace(c);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(e.what());
  }
  scale_ = unit_ == "%" ? 100.0 : 1.0;
  char msg[200];
  std::snprintf(msg, sizeof msg, "%zu steps (%zu up, %zu down), %.6g s; load %.6g kg (tau = r m g = %.6g N*m)",
                sweep_->step_count(), c.up_levels.size(), c.down_levels.size(), sweep_->duration(), load_mass_,
                drum_radius_ * load_mass_ * gravity_);
  ctx.log().info(msg);
  ctx.output("command", command_, channels_, unit_, "sweep duty, the same on every channel");
}

Status PwmSweepBlock::step(const StepContext& ctx) {
  // Half a period of tolerance so a step of k periods holds exactly k ticks despite rounding.
  const double duty = scale_ * sweep_->duty_at(ctx.t, 0.5 * ctx.dt);
  ActuatorCommand& out = command_.value();
  for (int i = 0; i < channels_; ++i) out.value[i] = duty;
  return Status::ok();
}

}  // namespace servoflow
