// math.abs: y_i = |u_i| (NaN stays NaN). On a JointState every field alike. Ports `in`, `out`
// (see signal_block.hpp), unit `unit`.

#include <string>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class AbsBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s);
    s.add("unit", &unit_, "unit of the signal").non_empty();
  }
  void configure(ConfigureContext& ctx) override { declare_signal_ports(ctx, unit_, "signal", "absolute value"); }
  Status step(const StepContext&) override {
    each_field([](int, const ChannelVector& x, ChannelVector& y) { y = x.cwiseAbs(); });
    return Status::ok();
  }

 private:
  std::string unit_ = "1";
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::AbsBlock, "math.abs", "absolute value per channel")
