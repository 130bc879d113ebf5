// math.rate_limiter: y_k = y_{k-1} + clamp(u_k - y_{k-1}, -falling dt, rising dt) per channel
// (components/math/rate_limiter.hpp); the first sample after activate() passes. On a JointState
// every field has its own limiter. Ports `in`, `out` (see signal_block.hpp), unit `unit`.

#include <limits>
#include <vector>

#include "../common/signal_block.hpp"
#include "math/rate_limiter.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class RateLimiterBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s);
    s.add("rising", &rising_, "largest rate of increase (inf: none)", "<unit>/s").positive();
    s.add("falling", &falling_, "largest rate of decrease, > 0 (inf: none)", "<unit>/s").positive();
    s.add("unit", &unit_, "unit of the signal").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    const Eigen::VectorXd r = Eigen::VectorXd::Constant(channels_, rising_);
    const Eigen::VectorXd f = Eigen::VectorXd::Constant(channels_, falling_);
    limiters_.assign(static_cast<std::size_t>(fields()), math::RateLimiter(r, f));
    declare_signal_ports(ctx, unit_, "signal", "rate-limited signal");
  }
  void activate() override {
    for (auto& l : limiters_) l.reset();
  }
  Status step(const StepContext& ctx) override {
    bool ok = true;
    each_field([&](int k, const ChannelVector& x, ChannelVector& y) {
      ok = limiters_[static_cast<std::size_t>(k)].step(x, ctx.dt, y) && ok;
    });
    return ok ? Status::ok() : Status::fault("rate limiter: non-positive dt");
  }

 private:
  double rising_ = 1.0, falling_ = 1.0;
  std::string unit_ = "1";
  std::vector<math::RateLimiter> limiters_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::RateLimiterBlock, "math.rate_limiter", "slew-rate limit per channel")
