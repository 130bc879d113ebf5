// math.field: one field of a JointState as an ActuatorCommand signal (position, velocity,
// acceleration or effort), e.g. an estimate's velocity into a filter or a Kalman filter's
// measurement. The output's unit follows the field: unit, unit/s, unit/s^2, or effort_unit.
//   input:  in  (JointState[channels], unit)
//   output: out (ActuatorCommand[channels])

#include <string>

#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

enum class Field { kPosition, kVelocity, kAcceleration, kEffort };

class FieldBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of channels").range(1, kMaxChannels);
    s.add_enum("field", &field_,
               {{"position", Field::kPosition},
                {"velocity", Field::kVelocity},
                {"acceleration", Field::kAcceleration},
                {"effort", Field::kEffort}},
               "the field taken");
    s.add("unit", &unit_, "unit of the joint state's position (velocity is unit/s)").non_empty();
    s.add("effort_unit", &effort_unit_, "unit of the effort field").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    const std::string out_unit = field_ == Field::kPosition       ? unit_
                                 : field_ == Field::kVelocity     ? unit_ + "/s"
                                 : field_ == Field::kAcceleration ? unit_ + "/s^2"
                                                                  : effort_unit_;
    ctx.input("in", in_, channels_, unit_, "joint state");
    ctx.output("out", out_, channels_, out_unit, "the chosen field");
  }
  Status step(const StepContext&) override {
    if (!in_.has_data()) return Status::ok();
    const JointState& x = in_.get();
    out_.value().value = field_ == Field::kPosition       ? x.position
                         : field_ == Field::kVelocity     ? x.velocity
                         : field_ == Field::kAcceleration ? x.acceleration
                                                          : x.effort;
    return Status::ok();
  }

 private:
  int channels_ = 1;
  Field field_ = Field::kPosition;
  std::string unit_ = "rad";
  std::string effort_unit_ = "N*m";
  Input<JointState> in_;
  Output<ActuatorCommand> out_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::FieldBlock, "math.field", "one field of a JointState as an ActuatorCommand")
