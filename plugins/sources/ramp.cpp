// sources.ramp: `initial` up to start_time, then initial + slope (t - start_time), per channel
// (components/sources/ramp.hpp). Output `out` (see source_block.hpp).

#include <optional>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/ramp.hpp"

namespace servoflow {
namespace {

class RampBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("start_time", &config_.start_time, "t0: the ramp starts here", "s").non_negative().finite();
    s.add("slope", &config_.slope, "rate after t0", "<unit>/s").finite();
    s.add("initial", &config_.initial, "value up to t0", "<unit>").finite();
  }
  void configure(ConfigureContext& ctx) override {
    ramp_.emplace(config_);
    declare_output(ctx, "ramp");
  }

 private:
  double value(int, double t) override { return ramp_->value(t); }
  sources::RampConfig config_;
  std::optional<sources::Ramp> ramp_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::RampBlock, "sources.ramp", "ramp of a given slope from start_time")
