// filters.notch: (s^2 + 2 d zeta w0 s + w0^2)/(s^2 + 2 zeta w0 s + w0^2), zeta = 1/(2Q): gain
// `depth` at the centre (0: a full notch), 1 far from it; discretised by Tustin prewarped at the
// centre, so the discrete notch sits exactly there (see filter_block.hpp).

#include "filter_block.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class NotchBlock : public FilterBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_filter_params(s);
    s.add("centre", &centre_hz_, "f0: the rejected frequency", "Hz").positive().finite();
    s.add("quality", &quality_, "Q = f0 / bandwidth (-3 dB width of a full notch)", "1").positive().finite();
    s.add("depth", &depth_, "|H| at f0, in [0, 1)", "1").range(0, 0.999999);
  }

 protected:
  filters::AnalogFilter design() const override { return filters::notch(centre_hz_, quality_, depth_); }
  double design_frequency() const override { return centre_hz_; }

 private:
  double centre_hz_ = 50.0;
  double quality_ = 2.0;
  double depth_ = 0.0;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::NotchBlock, "filters.notch", "notch (band-stop) of a given depth (Tustin)")
