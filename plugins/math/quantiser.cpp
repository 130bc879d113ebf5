// math.quantiser: y = offset + interval R((u - offset)/interval) with R the rounding (nearest,
// ties away or to even; floor, an encoder's count; toward zero), components/math/quantiser.hpp.
// On a JointState every field alike. Ports `in`, `out` (see signal_block.hpp), unit `unit`.

#include <optional>

#include "../common/signal_block.hpp"
#include "math/quantiser.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class QuantiserBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s);
    s.add("interval", &config_.interval, "q: distance between levels", "<unit>").positive().finite();
    s.add("offset", &config_.offset, "o: the levels are o + n q", "<unit>").finite();
    s.add_enum("rounding", &config_.rounding,
               {{"nearest", math::Rounding::kNearestTiesAway},
                {"nearest_even", math::Rounding::kNearestTiesEven},
                {"floor", math::Rounding::kFloor},
                {"toward_zero", math::Rounding::kTowardZero}},
               "nearest (ties away from 0), nearest_even (ties to even), floor, toward_zero");
    s.add("unit", &unit_, "unit of the signal").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    q_.emplace(config_);
    declare_signal_ports(ctx, unit_, "signal", "quantised signal");
  }
  Status step(const StepContext&) override {
    each_field([&](int, const ChannelVector& x, ChannelVector& y) {
      for (Eigen::Index i = 0; i < x.size(); ++i) y[i] = q_->quantise(x[i]);
    });
    return Status::ok();
  }

 private:
  math::QuantiserConfig config_;
  std::string unit_ = "1";
  std::optional<math::Quantiser> q_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::QuantiserBlock, "math.quantiser", "uniform quantiser with a choice of rounding")
