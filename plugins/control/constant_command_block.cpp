#include "constant_command_block.hpp"

#include <cmath>

namespace servoflow {

void ConstantCommandBlock::declare_params(ParamSchema& s) {
  s.add("channels", &channels_, "number of outputs");
  s.add("channel", &channel_, "the channel that gets `value` (0-based); -1 = every channel");
  s.add("value", &value_, "command inside the window (in unit)");
  s.add("values", &values_, "per-channel commands inside the window (replaces channel/value)");
  s.add("start_time", &start_, "the window opens here", "s");
  s.add("duration", &duration_, "length of the window; 0 = until the end of the run", "s");
  s.add("unit", &unit_, "unit of the command: 1 for a PWM fraction, V, ...");
}

void ConstantCommandBlock::configure(ConfigureContext& ctx) {
  if (channels_ < 1 || channels_ > kMaxChannels) throw ConfigError("channels must be 1.." + std::to_string(kMaxChannels));
  if (channel_ < -1 || channel_ >= channels_)
    throw ConfigError("channel " + std::to_string(channel_) + " does not exist: valid 0.." + std::to_string(channels_ - 1) +
                      " or -1 for all");
  if (!values_.empty() && static_cast<int>(values_.size()) != channels_)
    throw ConfigError("values has " + std::to_string(values_.size()) + " entries for " + std::to_string(channels_) +
                      " channels");
  if (!(start_ >= 0) || !(duration_ >= 0)) throw ConfigError("start_time and duration must be >= 0");
  on_.assign(static_cast<std::size_t>(channels_), 0.0);
  for (int i = 0; i < channels_; ++i)
    on_[static_cast<std::size_t>(i)] = !values_.empty() ? values_[static_cast<std::size_t>(i)]
                                       : (channel_ < 0 || channel_ == i) ? value_ : 0.0;
  for (double v : on_)
    if (!std::isfinite(v)) throw ConfigError("command values must be finite");
  ctx.output("command", command_, channels_, unit_, "open-loop command");
}

Status ConstantCommandBlock::step(const StepContext& ctx) {
  // Half a period of tolerance so a window of k periods holds exactly k ticks despite rounding.
  const double eps = 0.5 * ctx.dt;
  const bool inside = ctx.t >= start_ - eps && (duration_ <= 0 || ctx.t < start_ + duration_ - eps);
  ActuatorCommand& out = command_.value();
  for (int i = 0; i < channels_; ++i) out.value[i] = inside ? on_[static_cast<std::size_t>(i)] : 0.0;
  return Status::ok();
}

}  // namespace servoflow
