#pragma once
// The primitive blocks' common shape (math, filters): a signal of `channels` channels carried by
// an ActuatorCommand (its value) or a JointState (every field: position, velocity, acceleration,
// effort, each processed alike), chosen by the `message` parameter, on input `in` and output
// `out` of the same type. Header-only; a block derives from SignalBlock, adds its own parameters
// and calls each_field() in step(), which never allocates.

#include <string>
#include <vector>

#include "servoflow/sdk/block.hpp"

namespace servoflow {

enum class SignalMessage { kActuatorCommand, kJointState };

// The number of fields of a message type: 1 for ActuatorCommand, 4 for JointState.
inline int signal_fields(SignalMessage m) { return m == SignalMessage::kJointState ? 4 : 1; }

// The `message` parameter, the same for every primitive.
inline ParamEntry& add_message_param(ParamSchema& s, SignalMessage* m) {
  return s.add_enum("message", m,
                    {{"actuator_command", SignalMessage::kActuatorCommand}, {"joint_state", SignalMessage::kJointState}},
                    "type of the signal ports: actuator_command (value) or joint_state (every field alike)");
}

// Calls f(field, x_field, y_field) for every field of x and the same field of y (field counted
// from 0 in wire order). Both messages are of type M; y keeps its size (the port's).
template <class M, class F> void zip_fields(const M& x, M& y, F&& f) {
  const ChannelVector* xs[4] = {nullptr, nullptr, nullptr, nullptr};
  int n = 0;
  for_each_field(x, [&](const char*, const ChannelVector& v, FieldSize) { xs[n++] = &v; });
  n = 0;
  for_each_field(y, [&](const char*, ChannelVector& v, FieldSize) {
    f(n, *xs[n], v);
    ++n;
  });
}

class SignalBlock : public Block {
 protected:
  // channels and message; a block with its own channel rules adds them itself.
  void add_signal_params(ParamSchema& s, const char* channels_description = "number of channels") {
    s.add("channels", &channels_, channels_description).range(1, kMaxChannels);
    add_message_param(s, &message_);
  }

  // `in` of `in_channels` and `out` of `out_channels` channels, of the chosen message type.
  void declare_signal_ports(ConfigureContext& ctx, int in_channels, const std::string& in_unit,
                            const std::string& in_description, int out_channels, const std::string& out_unit,
                            const std::string& out_description) {
    if (message_ == SignalMessage::kJointState) {
      ctx.input("in", joint_in_, in_channels, in_unit, in_description);
      ctx.output("out", joint_out_, out_channels, out_unit, out_description);
    } else {
      ctx.input("in", command_in_, in_channels, in_unit, in_description);
      ctx.output("out", command_out_, out_channels, out_unit, out_description);
    }
  }
  void declare_signal_ports(ConfigureContext& ctx, const std::string& unit, const std::string& in_description,
                            const std::string& out_description) {
    declare_signal_ports(ctx, channels_, unit, in_description, channels_, unit, out_description);
  }

  // f(field, in_field, out_field) for every field once `in` has data; false (out untouched) before.
  template <class F> bool each_field(F&& f) {
    if (message_ == SignalMessage::kJointState) return apply(joint_in_, joint_out_, f);
    return apply(command_in_, command_out_, f);
  }

  int fields() const { return signal_fields(message_); }

  int channels_ = 1;
  SignalMessage message_ = SignalMessage::kActuatorCommand;

 private:
  template <class M, class F> static bool apply(Input<M>& in, Output<M>& out, F& f) {
    if (!in.has_data()) return false;
    zip_fields(in.get(), out.value(), f);
    return true;
  }

  Input<ActuatorCommand> command_in_;
  Output<ActuatorCommand> command_out_;
  Input<JointState> joint_in_;
  Output<JointState> joint_out_;
};

// Inputs in0, in1, ... of sizes[j] channels and an output `out`, all of one message type: the
// ports of math.sum, math.product and math.concat.
class SignalInputs {
 public:
  void declare(ConfigureContext& ctx, SignalMessage message, const std::vector<int>& sizes, int out_size,
               const std::string& unit, const std::vector<std::string>& descriptions, const std::string& out_description) {
    declare(ctx, message, sizes, out_size, unit, descriptions, unit, out_description);
  }
  void declare(ConfigureContext& ctx, SignalMessage message, const std::vector<int>& sizes, int out_size,
               const std::string& unit, const std::vector<std::string>& descriptions, const std::string& out_unit,
               const std::string& out_description) {
    message_ = message;
    const std::size_t n = sizes.size();
    command_in_ = std::vector<Input<ActuatorCommand>>(n);  // sized once: the runtime keeps pointers
    joint_in_ = std::vector<Input<JointState>>(n);
    for (std::size_t j = 0; j < n; ++j) {
      const std::string name = "in" + std::to_string(j);
      if (message_ == SignalMessage::kJointState) ctx.input(name, joint_in_[j], sizes[j], unit, descriptions[j]);
      else ctx.input(name, command_in_[j], sizes[j], unit, descriptions[j]);
    }
    if (message_ == SignalMessage::kJointState) ctx.output("out", joint_out_, out_size, out_unit, out_description);
    else ctx.output("out", command_out_, out_size, out_unit, out_description);
  }
  // f(input, field, in_field, out_field) for every input in order and every field, once every
  // input has data; false (out untouched) before.
  template <class F> bool each_input(F&& f) {
    if (message_ == SignalMessage::kJointState) return apply(joint_in_, joint_out_, f);
    return apply(command_in_, command_out_, f);
  }

 private:
  template <class M, class F> static bool apply(std::vector<Input<M>>& in, Output<M>& out, F& f) {
    for (auto& i : in)
      if (!i.has_data()) return false;
    for (std::size_t j = 0; j < in.size(); ++j)
      zip_fields(in[j].get(), out.value(), [&](int field, const ChannelVector& x, ChannelVector& y) { f(j, field, x, y); });
    return true;
  }

  SignalMessage message_ = SignalMessage::kActuatorCommand;
  std::vector<Input<ActuatorCommand>> command_in_;
  std::vector<Input<JointState>> joint_in_;
  Output<ActuatorCommand> command_out_;
  Output<JointState> joint_out_;
};

}  // namespace servoflow
