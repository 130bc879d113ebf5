// math.joint_state: a JointState assembled from ActuatorCommand signals, one optional input per
// field (position, velocity, acceleration, effort; an unconnected or silent one gives 0), e.g. a
// filtered velocity put back beside its position for a PID. Input units follow `unit`:
// position in unit, velocity in unit/s, acceleration in unit/s^2, effort in effort_unit.
//   inputs: position, velocity, acceleration, effort (ActuatorCommand[channels], optional)
//   output: out (JointState[channels], unit)

#include <string>

#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class JointStateBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of channels").range(1, kMaxChannels);
    s.add("unit", &unit_, "unit of the position field (velocity is unit/s)").non_empty();
    s.add("effort_unit", &effort_unit_, "unit of the effort field").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    ctx.input("position", in_[0], channels_, unit_, "position field").optional();
    ctx.input("velocity", in_[1], channels_, unit_ + "/s", "velocity field").optional();
    ctx.input("acceleration", in_[2], channels_, unit_ + "/s^2", "acceleration field").optional();
    ctx.input("effort", in_[3], channels_, effort_unit_, "effort field").optional();
    ctx.output("out", out_, channels_, unit_, "assembled joint state");
  }
  Status step(const StepContext&) override {
    JointState& y = out_.value();
    int k = 0;
    for_each_field(y, [&](const char*, ChannelVector& v, FieldSize) {
      const Input<ActuatorCommand>& in = in_[k++];
      if (in.has_data()) v = in.get().value;
      else v.setZero(channels_);
    });
    return Status::ok();
  }

 private:
  int channels_ = 1;
  std::string unit_ = "rad";
  std::string effort_unit_ = "N*m";
  Input<ActuatorCommand> in_[4];
  Output<JointState> out_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::JointStateBlock, "math.joint_state",
                         "a JointState from up to four ActuatorCommand fields")
