// systems.transfer_function: num/den in s or z (descending powers, MATLAB's tf), one SISO system
// per channel; a continuous one is discretised at the block's period by zero-order hold (exact
// for the held input) or Tustin (components/systems/transfer_function.hpp). Strictly proper
// after discretisation (D = 0): no direct feedthrough (see linear_system_block.hpp).
//   input:  in  (ActuatorCommand[channels], input_unit)
//   output: out (ActuatorCommand[channels], output_unit)

#include <vector>

#include "linear_system_block.hpp"
#include "servoflow/sdk/plugin.hpp"
#include "systems/transfer_function.hpp"

namespace servoflow {
namespace {

class TransferFunctionBlock : public LinearSystemBlock {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &channels_, "number of channels, each through the same transfer function").range(1, kMaxChannels);
    s.add("numerator", &tf_.numerator, "coefficients in descending powers", "<output_unit>/<input_unit>")
        .non_empty()
        .finite()
        .required();
    s.add("denominator", &tf_.denominator, "coefficients in descending powers", "1").non_empty().finite().required();
    s.add_enum("domain", &tf_.domain, {{"s", systems::Domain::kContinuous}, {"z", systems::Domain::kDiscrete}},
               "s (continuous, rad/s) or z (one sample per tick)");
    add_common_params(s, "s");
  }

  void configure(ConfigureContext& ctx) override {
    lanes_.assign(systems::discretise(tf_, ctx.period(), method_, prewarp_hz_), channels_);
    declare_ports(ctx, "y = H u");
  }

 private:
  int channels_ = 1;
  systems::TransferFunction tf_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::TransferFunctionBlock, "systems.transfer_function",
                         "transfer function num/den in s (ZOH or Tustin) or z, per channel")
