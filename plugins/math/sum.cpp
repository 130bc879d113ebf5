// math.sum: y = sum_j s_j u_j over any number of inputs, the signs given as a string of + and -
// (`signs: "+-"` is in0 - in1, a feedback junction). Every input has the same type, channel count
// and unit (checked on every edge by the graph's validator).
//   inputs: in0, in1, ... (ActuatorCommand or JointState [channels], unit), one per sign
//   output: out (the same type); published once every input has data, 0 before

#include <string>
#include <vector>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class SumBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of channels of every input").range(1, kMaxChannels);
    add_message_param(s, &message_);
    s.add("signs", &signs_, "one + or - per input, in input order (in0, in1, ...)").non_empty();
    s.add("unit", &unit_, "unit of every input and of the sum").non_empty();
  }

  void configure(ConfigureContext& ctx) override {
    if (signs_.size() > static_cast<std::size_t>(kMaxChannels) || signs_.find_first_not_of("+-") != std::string::npos)
      throw ConfigError("signs '" + signs_ + "': expected 1..16 characters, each + or -");
    weights_.clear();
    std::vector<std::string> what;
    for (char c : signs_) {
      weights_.push_back(c == '+' ? 1.0 : -1.0);
      what.push_back(c == '+' ? "added" : "subtracted");
    }
    ports_.declare(ctx, message_, std::vector<int>(signs_.size(), channels_), channels_, unit_, what, "signed sum");
  }

  Status step(const StepContext&) override {
    ports_.each_input([&](std::size_t j, int, const ChannelVector& x, ChannelVector& y) {
      if (j == 0) y = weights_[0] * x;
      else y += weights_[j] * x;
    });
    return Status::ok();
  }

 private:
  int channels_ = 1;
  SignalMessage message_ = SignalMessage::kActuatorCommand;
  std::string signs_ = "++";
  std::string unit_ = "1";
  std::vector<double> weights_;
  SignalInputs ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::SumBlock, "math.sum", "signed sum of any number of inputs (signs: \"+-+\")")
