// filters.low_pass: first order wc/(s + wc) or second order wn^2/(s^2 + 2 zeta wn s + wn^2)
// (`order`), discretised by Tustin prewarped at the cutoff (see filter_block.hpp). On a
// JointState every field is filtered (e.g. a smoother estimate for a PID).

#include "filter_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class LowPassBlock : public OrderTwoFilterBlock {
 protected:
  filters::AnalogFilter design() const override {
    return order_ == 1 ? filters::first_order_low_pass(cutoff_hz_) : filters::second_order_low_pass(cutoff_hz_, damping_);
  }
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::LowPassBlock, "filters.low_pass", "first- or second-order low-pass (Tustin)")
