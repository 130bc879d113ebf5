// sources.sine: offset + amplitude sin(2 pi f t + phase), per channel; `phases` gives each
// channel its own phase (components/sources/sine.hpp). Output `out` (see source_block.hpp).

#include <vector>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/sine.hpp"

namespace servoflow {
namespace {

class SineBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("amplitude", &config_.amplitude, "A", "<unit>").finite();
    s.add("frequency", &config_.frequency_hz, "f", "Hz").non_negative().finite();
    s.add("phase", &config_.phase, "phase at t = 0", "rad").finite();
    s.add("phases", &phases_, "per-channel phases (replace phase)", "rad").size_of("channels").finite().or_empty();
    s.add("offset", &config_.offset, "added to the sine", "<unit>").finite();
  }
  void configure(ConfigureContext& ctx) override {
    sines_.clear();
    for (int i = 0; i < channels_; ++i) {
      sources::SineConfig c = config_;
      if (!phases_.empty()) c.phase = phases_[static_cast<std::size_t>(i)];
      sines_.emplace_back(c);
    }
    declare_output(ctx, "sine");
  }

 private:
  double value(int i, double t) override { return sines_[static_cast<std::size_t>(i)].value(t); }
  sources::SineConfig config_;
  std::vector<double> phases_;
  std::vector<sources::Sine> sines_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::SineBlock, "sources.sine", "sine wave with offset and per-channel phases")
