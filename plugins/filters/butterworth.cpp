// filters.butterworth: Butterworth low- or high-pass of order 1..16, |H|^2 = 1/(1 + (w/wc)^2N),
// as a cascade of sections discretised by Tustin prewarped at the cutoff (see filter_block.hpp).

#include "filter_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

enum class Kind { kLowPass, kHighPass };

class ButterworthBlock : public FilterBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_filter_params(s);
    s.add("order", &order_, "N", "1").range(1, 16);
    s.add("cutoff", &cutoff_hz_, "-3 dB frequency", "Hz").positive().finite();
    s.add_enum("type", &kind_, {{"low_pass", Kind::kLowPass}, {"high_pass", Kind::kHighPass}}, "low_pass or high_pass");
  }

 protected:
  filters::AnalogFilter design() const override {
    return kind_ == Kind::kLowPass ? filters::butterworth_low_pass(order_, cutoff_hz_)
                                   : filters::butterworth_high_pass(order_, cutoff_hz_);
  }
  double design_frequency() const override { return cutoff_hz_; }

 private:
  int order_ = 2;
  double cutoff_hz_ = 10.0;
  Kind kind_ = Kind::kLowPass;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ButterworthBlock, "filters.butterworth", "Butterworth low/high-pass of order N (Tustin)")
