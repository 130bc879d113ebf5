// mylib.lead_lag: a discrete lead-lag compensator per channel (mylib/filters.hpp), e.g. after a
// PID to add phase lead around its crossover.
//   input:  in  (ActuatorCommand[channels], unit)
//   output: out (ActuatorCommand[channels], unit): gain (1 + s/wz) / (1 + s/wp), Tustin at the
//           node's period; 0 before the input has data
#include <vector>

#include "mylib/filters.hpp"
#include "servoflow/sdk.hpp"

namespace mylib {
namespace {

using namespace servoflow;

class LeadLagBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of signals").range(1, kMaxChannels);
    s.add("gain", &gain_, "DC gain").finite();
    s.add("zero_hz", &zero_hz_, "zero wz / 2 pi (below the pole: a lead)", "Hz").positive().finite();
    s.add("pole_hz", &pole_hz_, "pole wp / 2 pi", "Hz").positive().finite();
    s.add("unit", &unit_, "unit of in and out (V, 1, ...)");
  }

  void configure(ConfigureContext& ctx) override {
    filters_.assign(static_cast<std::size_t>(channels_), LeadLag(gain_, zero_hz_, pole_hz_, ctx.period()));
    ctx.input("in", in_, channels_, unit_, "signal to compensate");
    ctx.output("out", out_, channels_, unit_, "compensated signal");
  }

  void activate() override {
    for (auto& f : filters_) f.reset();
  }

  Status step(const StepContext&) override {
    ActuatorCommand& out = out_.value();
    if (!in_.has_data()) {
      out.value.setZero();
      return Status::ok();
    }
    for (int i = 0; i < channels_; ++i) out.value[i] = filters_[static_cast<std::size_t>(i)].step(in_->value[i]);
    return Status::ok();
  }

 private:
  int channels_ = 1;
  double gain_ = 1.0, zero_hz_ = 5.0, pole_hz_ = 50.0;
  std::string unit_ = "V";
  std::vector<LeadLag> filters_;
  Input<ActuatorCommand> in_;
  Output<ActuatorCommand> out_;
};

}  // namespace
}  // namespace mylib

SERVOFLOW_REGISTER_BLOCK(mylib::LeadLagBlock, "mylib.lead_lag", "discrete lead-lag compensator (Tustin), per channel")
