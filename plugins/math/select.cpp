// math.select: channel routing, out_j = in_{indices_j} (any order, repeats allowed), e.g. two
// joints of six. On a JointState every field alike. Ports `in` [channels], `out` [len(indices)]
// (see signal_block.hpp), unit `unit`.

#include <cmath>
#include <string>
#include <vector>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class SelectBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s, "number of input channels");
    s.add("indices", &indices_, "input channel of each output channel, from 0", "1")
        .non_empty()
        .range(0, kMaxChannels - 1)
        .required();
    s.add("unit", &unit_, "unit of the signal").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    if (indices_.size() > static_cast<std::size_t>(kMaxChannels))
      throw ConfigError("indices has " + std::to_string(indices_.size()) + " entries, expected 1..16");
    picks_.clear();
    for (double x : indices_) {
      if (x != std::floor(x) || x >= channels_)
        throw ConfigError("indices: " + std::to_string(x) + " is not a channel of the input, valid 0.." +
                          std::to_string(channels_ - 1));
      picks_.push_back(static_cast<int>(x));
    }
    const int n = static_cast<int>(picks_.size());
    declare_signal_ports(ctx, channels_, unit_, "signal to route", n, unit_, "the selected channels");
  }
  Status step(const StepContext&) override {
    each_field([&](int, const ChannelVector& x, ChannelVector& y) {
      y.resize(static_cast<Eigen::Index>(picks_.size()));
      for (std::size_t j = 0; j < picks_.size(); ++j) y[static_cast<Eigen::Index>(j)] = x[picks_[j]];
    });
    return Status::ok();
  }

 private:
  std::vector<double> indices_;
  std::vector<int> picks_;
  std::string unit_ = "1";
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::SelectBlock, "math.select", "route chosen channels of a signal, in any order")
