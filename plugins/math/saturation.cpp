// math.saturation: y_i = min(max(u_i, lower_i), upper_i) (components/math/saturation.hpp); +-inf
// leaves a side open, NaN passes (the runtime's NaN guard still sees it). On a JointState every
// field is limited alike. Ports `in`, `out` (see signal_block.hpp), unit `unit`.

#include <optional>

#include "../common/signal_block.hpp"
#include "limits.hpp"
#include "math/saturation.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class SaturationBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s);
    bounds_.declare(s, "limit (inf: none)", true);
    s.add("unit", &unit_, "unit of the signal and of the limits").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    Eigen::VectorXd lo, hi;
    bounds_.bounds(channels_, lo, hi);
    sat_.emplace(lo, hi);
    declare_signal_ports(ctx, unit_, "signal to limit", "limited signal");
  }
  Status step(const StepContext&) override {
    each_field([&](int, const ChannelVector& x, ChannelVector& y) { sat_->apply(x, y); });
    return Status::ok();
  }

 private:
  ChannelBounds bounds_;
  std::string unit_ = "1";
  std::optional<math::Saturation> sat_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::SaturationBlock, "math.saturation", "per-channel lower and upper limits")
