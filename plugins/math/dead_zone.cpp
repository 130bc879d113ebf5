// math.dead_zone: 0 inside [lower, upper], u - upper above, u - lower below: continuous at the
// band's edges (components/math/dead_zone.hpp). On a JointState every field alike. Ports `in`,
// `out` (see signal_block.hpp), unit `unit`.

#include <optional>

#include "../common/signal_block.hpp"
#include "limits.hpp"
#include "math/dead_zone.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class DeadZoneBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s);
    bounds_.lower = -0.1;
    bounds_.upper = 0.1;
    bounds_.declare(s, "edge of the band", false);
    s.add("unit", &unit_, "unit of the signal and of the band").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    Eigen::VectorXd lo, hi;
    bounds_.bounds(channels_, lo, hi);
    zone_.emplace(lo, hi);
    declare_signal_ports(ctx, unit_, "signal", "signal with the band removed");
  }
  Status step(const StepContext&) override {
    each_field([&](int, const ChannelVector& x, ChannelVector& y) { zone_->apply(x, y); });
    return Status::ok();
  }

 private:
  ChannelBounds bounds_;
  std::string unit_ = "1";
  std::optional<math::DeadZone> zone_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::DeadZoneBlock, "math.dead_zone", "continuous dead zone per channel")
