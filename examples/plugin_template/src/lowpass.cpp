// mylib.lowpass: a first-order low-pass on every field of a message, per channel
// (mylib/filters.hpp): an ActuatorCommand's value, or a JointState's position, velocity,
// acceleration and effort (`message`). E.g. a reference prefilter, or a smoother view of a signal.
//   input:  in  (ActuatorCommand or JointState [channels], unit)
//   output: out (the same type and unit); held at its start value before the input has data
#include <vector>

#include "mylib/filters.hpp"
#include "servoflow/sdk.hpp"

namespace mylib {
namespace {

using namespace servoflow;

enum class Message { kActuatorCommand, kJointState };
enum class Start { kZero, kInput };

class LowPassBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of channels").range(1, kMaxChannels);
    s.add("cutoff_hz", &cutoff_hz_, "corner frequency 1 / (2 pi tau)", "Hz").positive().finite();
    s.add_enum("message", &message_,
               {{"actuator_command", Message::kActuatorCommand}, {"joint_state", Message::kJointState}},
               "type of in and out");
    s.add_enum("initial", &start_, {{"zero", Start::kZero}, {"input", Start::kInput}},
               "zero: start from 0; input: start at the first sample (no start transient)");
    s.add("unit", &unit_, "unit of the filtered field(s)");
  }

  void configure(ConfigureContext& ctx) override {
    const std::size_t fields = message_ == Message::kJointState ? 4 : 1;
    filters_.assign(fields * static_cast<std::size_t>(channels_), LowPass(cutoff_hz_, ctx.period()));
    if (message_ == Message::kJointState) {
      ctx.input("in", joint_in_, channels_, unit_, "joint state to smooth");
      ctx.output("out", joint_out_, channels_, unit_, "every field low-passed");
    } else {
      ctx.input("in", command_in_, channels_, unit_, "command to smooth");
      ctx.output("out", command_out_, channels_, unit_, "low-passed command");
    }
  }

  void activate() override {
    for (auto& f : filters_) f.reset();
    started_ = false;
  }

  Status step(const StepContext&) override {
    if (message_ == Message::kJointState) filter(joint_in_, joint_out_);
    else filter(command_in_, command_out_);
    return Status::ok();
  }

 private:
  // Every field of the message, channel by channel, through its own filter.
  template <class M> void filter(Input<M>& in, Output<M>& out) {
    if (!in.has_data()) return;
    M& y = out.value();
    y = in.get();
    std::size_t k = 0;
    const bool first = !started_;
    for_each_field(y, [&](const char*, auto& v, FieldSize) {
      for (int i = 0; i < channels_; ++i, ++k) {
        if (first && start_ == Start::kInput) filters_[k].reset(v[i]);
        v[i] = filters_[k].step(v[i]);
      }
    });
    started_ = true;
  }

  int channels_ = 1;
  double cutoff_hz_ = 10.0;
  Message message_ = Message::kActuatorCommand;
  Start start_ = Start::kZero;
  std::string unit_ = "V";
  bool started_ = false;
  std::vector<LowPass> filters_;
  Input<ActuatorCommand> command_in_;
  Output<ActuatorCommand> command_out_;
  Input<JointState> joint_in_;
  Output<JointState> joint_out_;
};

}  // namespace
}  // namespace mylib

SERVOFLOW_REGISTER_BLOCK(mylib::LowPassBlock, "mylib.lowpass",
                         "first-order low-pass of every field of an ActuatorCommand or JointState")
