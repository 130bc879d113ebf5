#pragma once
// The sources' common part: one signal per channel evaluated at the tick's time t (or drawn once
// per tick and channel, for noise), published on `out` as an ActuatorCommand's value or as one
// field of a JointState (`field`; the other fields are 0), in `unit`. A source has no input.

#include <string>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/block.hpp"

namespace servoflow {

enum class SourceField { kPosition, kVelocity, kAcceleration, kEffort };

class SourceBlock : public Block {
 public:
  Status step(const StepContext& ctx) override {
    if (message_ == SignalMessage::kJointState) {
      JointState& y = joint_out_.value();
      ChannelVector& v = field_ == SourceField::kPosition       ? y.position
                         : field_ == SourceField::kVelocity     ? y.velocity
                         : field_ == SourceField::kAcceleration ? y.acceleration
                                                                : y.effort;
      for (int i = 0; i < channels_; ++i) v[i] = value(i, ctx.t);
    } else {
      ActuatorCommand& y = command_out_.value();
      for (int i = 0; i < channels_; ++i) y.value[i] = value(i, ctx.t);
    }
    return Status::ok();
  }

 protected:
  // The signal of channel i at time t [s]; called once per tick and channel, in channel order.
  virtual double value(int channel, double t) = 0;

  void add_source_params(ParamSchema& s) {
    s.add("channels", &channels_, "number of channels (each gets the same signal unless said otherwise)")
        .range(1, kMaxChannels);
    add_message_param(s, &message_);
    s.add_enum("field", &field_,
               {{"position", SourceField::kPosition},
                {"velocity", SourceField::kVelocity},
                {"acceleration", SourceField::kAcceleration},
                {"effort", SourceField::kEffort}},
               "joint_state only: the field that carries the signal (the others are 0)");
    s.add("unit", &unit_, "unit of the signal (and of its amplitude-like parameters)").non_empty();
  }
  void declare_output(ConfigureContext& ctx, const std::string& description) {
    if (message_ == SignalMessage::kJointState) ctx.output("out", joint_out_, channels_, unit_, description);
    else ctx.output("out", command_out_, channels_, unit_, description);
  }

  int channels_ = 1;
  SignalMessage message_ = SignalMessage::kActuatorCommand;
  SourceField field_ = SourceField::kPosition;
  std::string unit_ = "1";

 private:
  Output<ActuatorCommand> command_out_;
  Output<JointState> joint_out_;
};

}  // namespace servoflow
