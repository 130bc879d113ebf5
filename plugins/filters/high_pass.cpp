// filters.high_pass: first order s/(s + wc) or second order s^2/(s^2 + 2 zeta wn s + wn^2)
// (`order`), discretised by Tustin prewarped at the cutoff (see filter_block.hpp).

#include "filter_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class HighPassBlock : public OrderTwoFilterBlock {
 protected:
  filters::AnalogFilter design() const override {
    return order_ == 1 ? filters::first_order_high_pass(cutoff_hz_)
                       : filters::second_order_high_pass(cutoff_hz_, damping_);
  }
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::HighPassBlock, "filters.high_pass", "first- or second-order high-pass (Tustin)")
