// filters.lead_lag: gain (1 + s/wz)/(1 + s/wp), a lead for zero < pole (most phase at
// sqrt(fz fp), where Tustin is prewarped by default), a lag for zero > pole; DC gain = gain
// (dimensionless: input and output share `unit`). See filter_block.hpp.

#include <cmath>

#include "filter_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class LeadLagBlock : public FilterBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_filter_params(s);
    s.add("gain", &gain_, "DC gain (non-zero)", "1").finite();
    s.add("zero", &zero_hz_, "fz = wz / 2 pi", "Hz").positive().finite();
    s.add("pole", &pole_hz_, "fp = wp / 2 pi", "Hz").positive().finite();
  }

 protected:
  filters::AnalogFilter design() const override { return filters::lead_lag(gain_, zero_hz_, pole_hz_); }
  double design_frequency() const override { return std::sqrt(zero_hz_ * pole_hz_); }

 private:
  double gain_ = 1.0;
  double zero_hz_ = 5.0;
  double pole_hz_ = 50.0;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::LeadLagBlock, "filters.lead_lag", "lead or lag compensator (Tustin)")
