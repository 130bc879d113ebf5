// plant.drum_load: the calibration rig of Section 4.1, one ICaSbot drum motor per channel lifting
// or lowering a mass that hangs on its cable (components/motor/hanging_load_drum.hpp: the drum
// motor of the robot with load torque r m g and inertia m r^2 of the mass). motor_model:
// table_inverse (default) is consistent with Tables 2 and 3 by construction; physical is the DC
// motor identified from them (drum_motors_physical, the robot file's rows).
//   input:   pwm        (ActuatorCommand[n], 1: signed duty, + winds: lifts the mass; held over each period)
//   outputs: drum_state (JointState[n], rad: true beta, beta_dot, beta_ddot; effort = cable tension, N)
//            sensors    (SensorFrame[n] + n load cells: encoder counts floor(beta cpr / 2 pi), tension in N)
// Motor i uses row i of the robot file's motor tables. No direct feedthrough: each tick first
// integrates the duty it held since the last tick, then publishes.
// step() never allocates.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../common/drum_motor_params.hpp"
#include "estimation/encoder.hpp"
#include "motor/hanging_load_drum.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class DrumLoadPlantBlock : public Block {
 public:
  Role role() const override { return Role::plant; }
  bool direct_feedthrough() const override { return false; }
  void declare_params(ParamSchema& s) override;
  void configure(ConfigureContext& ctx) override;
  void activate() override;
  Status step(const StepContext& ctx) override;

 private:
  void publish();

  int channels_ = 6;
  template <class Drums>
  void publish_from(const Drums& drums);

  DrumMotorTablesBinding motors_;  // motors.*, plant_mismatch, motor_model, drum_motors_physical.*
  double mass_ = 0.2, drum_radius_ = 0.015, gravity_ = 9.81;
  double substep_ = 1.0e-4;
  int counts_per_rev_ = 2400;
  std::vector<motor::HangingLoadDrum> drums_;             // motor_model: table_inverse
  std::vector<motor::PhysicalHangingLoadDrum> physical_;  // motor_model: physical
  std::optional<estimation::Encoder> encoder_;
  Input<ActuatorCommand> pwm_;
  Output<JointState> state_;
  Output<SensorFrame> sensors_;
};

void DrumLoadPlantBlock::declare_params(ParamSchema& s) {
  s.add("channels", &channels_, "number of drum motors, each with its own hanging mass").range(1, kMaxChannels);
  motors_.declare(s);
  s.add("mass", &mass_, "mass hanging on each drum's cable", "kg").positive().finite();
  s.add("drum_radius", &drum_radius_, "radius the cable winds on", "m").positive().finite();
  s.add("gravity", &gravity_, "gravitational acceleration", "m/s^2").positive().finite();
  s.add("substep", &substep_, "largest integration step inside a tick", "s").positive().finite();
  s.add("counts_per_rev", &counts_per_rev_, "drum encoder counts per revolution (600 lines x 4)").positive();
}

void DrumLoadPlantBlock::configure(ConfigureContext& ctx) {
  drums_.clear();
  physical_.clear();
  const motor::HangingLoad load{mass_, drum_radius_, gravity_};
  const auto n = static_cast<std::size_t>(channels_);
  if (motors_.model == motor::DrumMotorModel::physical)
    for (const auto& p : motors_.build_physical(n, substep_)) physical_.emplace_back(p, load);
  else
    for (const auto& p : motors_.build(n, substep_)) drums_.emplace_back(p, load);
  encoder_.emplace(estimation::EncoderConfig{counts_per_rev_, false});
  ctx.input("pwm", pwm_, channels_, "1", "signed duty per drum (fraction, + winds: lifts the mass)");
  ctx.output("drum_state", state_, channels_, "rad", "true drum angle, speed, acceleration; effort = cable tension (N)");
  ctx.output("sensors", sensors_, channels_, "1", "encoder counts and load-cell tensions (N)")
      .load_cells(channels_);
}

void DrumLoadPlantBlock::activate() {
  for (auto& d : drums_) d.reset();
  for (auto& d : physical_) d.reset();
}

void DrumLoadPlantBlock::publish() {
  if (physical_.empty()) publish_from(drums_);
  else publish_from(physical_);
}

template <class Drums>
void DrumLoadPlantBlock::publish_from(const Drums& drums) {
  JointState& s = state_.value();
  SensorFrame& f = sensors_.value();
  for (int i = 0; i < channels_; ++i) {
    const auto& d = drums[static_cast<std::size_t>(i)];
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
    for (int i = 0; i < channels_; ++i) {
      const double duty = pwm_.has_data() ? pwm_->value[i] : 0.0;
      if (physical_.empty()) drums_[static_cast<std::size_t>(i)].step(duty, ctx.dt);
      else physical_[static_cast<std::size_t>(i)].step(duty, ctx.dt);
    }
  publish();
  return std::isfinite(state_.value().position[0]) ? Status::ok() : Status::fault("drum state is not finite");
}

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::DrumLoadPlantBlock, "plant.drum_load",
                         "calibration rig: ICaSbot drum motors (Tables 2-3 or physical) each lifting a hanging mass; drums, encoders, load cells")
