// math.concat: channel routing, out = [in0; in1; ...], input j having sizes[j] channels (the
// graph's validator checks each against its writer). On a JointState every field alike.
//   inputs: in0, in1, ... (ActuatorCommand or JointState [sizes[j]], unit)
//   output: out (the same type [sum of sizes], unit); published once every input has data

#include <string>
#include <vector>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class ConcatBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("sizes", &sizes_, "channels of each input, in input order (in0, in1, ...)", "1")
        .non_empty()
        .range(1, kMaxChannels);
    add_message_param(s, &message_);
    s.add("unit", &unit_, "unit of every input and of the output").non_empty();
  }
  void configure(ConfigureContext& ctx) override {
    int total = 0;
    counts_.clear();
    starts_.clear();
    for (double x : sizes_) {
      if (x != static_cast<int>(x)) throw ConfigError("sizes: " + std::to_string(x) + " is not a whole number");
      starts_.push_back(total);
      counts_.push_back(static_cast<int>(x));
      total += counts_.back();
    }
    if (total > kMaxChannels) throw ConfigError("sizes add up to " + std::to_string(total) + " channels, more than 16");
    ports_.declare(ctx, message_, counts_, total, unit_, std::vector<std::string>(counts_.size(), "channels to append"),
                   "the inputs, stacked");
  }
  Status step(const StepContext&) override {
    ports_.each_input([&](std::size_t j, int, const ChannelVector& x, ChannelVector& y) {
      y.segment(starts_[j], counts_[j]) = x;
    });
    return Status::ok();
  }

 private:
  std::vector<double> sizes_ = {1, 1};
  std::vector<int> counts_, starts_;
  SignalMessage message_ = SignalMessage::kActuatorCommand;
  std::string unit_ = "1";
  SignalInputs ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ConcatBlock, "math.concat", "stack the channels of several inputs")
