// sources.step: `initial` before start_time, `final` from start_time on (the step belongs to its
// own tick), per channel (components/sources/step.hpp). Output `out` (see source_block.hpp).

#include <optional>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/step.hpp"

namespace servoflow {
namespace {

class StepBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("start_time", &config_.start_time, "t0: the step happens here", "s").non_negative().finite();
    s.add("initial", &config_.initial, "value before t0", "<unit>").finite();
    s.add("final", &config_.final_value, "value from t0 on", "<unit>").finite();
  }
  void configure(ConfigureContext& ctx) override {
    step_.emplace(config_);
    declare_output(ctx, "step");
  }

 private:
  double value(int, double t) override { return step_->value(t); }
  sources::StepConfig config_;
  std::optional<sources::Step> step_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::StepBlock, "sources.step", "step from initial to final at start_time")
