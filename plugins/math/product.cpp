// math.product: y = u0 op1 u1 op2 u2 ... channel by channel, each op * or / (`operations: "*/"`
// is in0 / in1), Simulink's Product. Inputs share input_unit; the output's unit is output_unit
// (V times A is W: the block cannot derive it, the graph says it). A division by 0 gives +-inf
// or NaN, which the runtime's guard reports at a driver.
//   inputs: in0, in1, ... (ActuatorCommand or JointState [channels], input_unit), one per operation
//   output: out (the same type, output_unit); published once every input has data

#include <string>
#include <vector>

#include "../common/signal_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class ProductBlock : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of channels of every input").range(1, kMaxChannels);
    add_message_param(s, &message_);
    s.add("operations", &operations_, "one * or / per input, in input order (the first: * or / of 1)").non_empty();
    s.add("input_unit", &input_unit_, "unit of every input").non_empty();
    s.add("output_unit", &output_unit_, "unit of the product").non_empty();
  }

  void configure(ConfigureContext& ctx) override {
    if (operations_.size() > static_cast<std::size_t>(kMaxChannels) ||
        operations_.find_first_not_of("*/") != std::string::npos)
      throw ConfigError("operations '" + operations_ + "': expected 1..16 characters, each * or /");
    divide_.clear();
    std::vector<std::string> what;
    for (char c : operations_) {
      divide_.push_back(c == '/');
      what.push_back(c == '/' ? "divisor" : "factor");
    }
    ports_.declare(ctx, message_, std::vector<int>(operations_.size(), channels_), channels_, input_unit_, what,
                   output_unit_, "product");
  }

  Status step(const StepContext&) override {
    ports_.each_input([&](std::size_t j, int, const ChannelVector& x, ChannelVector& y) {
      if (j == 0) y.setOnes();
      if (divide_[j]) y = y.cwiseQuotient(x);
      else y = y.cwiseProduct(x);
    });
    return Status::ok();
  }

 private:
  int channels_ = 1;
  SignalMessage message_ = SignalMessage::kActuatorCommand;
  std::string operations_ = "**";
  std::string input_unit_ = "1";
  std::string output_unit_ = "1";
  std::vector<bool> divide_;
  SignalInputs ports_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ProductBlock, "math.product", "product and quotient of any number of inputs (\"*/\")")
