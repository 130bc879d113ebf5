// sources.square: offset + amplitude while the fractional cycle is below `duty`, offset -
// amplitude after (components/sources/square.hpp). Output `out` (see source_block.hpp).

#include <optional>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/square.hpp"

namespace servoflow {
namespace {

class SquareBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("amplitude", &config_.amplitude, "A: the wave is offset +- A", "<unit>").finite();
    s.add("frequency", &config_.frequency_hz, "f", "Hz").positive().finite();
    s.add("duty", &config_.duty, "fraction of each period spent high, in (0, 1)", "1").range(1e-9, 1 - 1e-9);
    s.add("phase", &config_.phase, "shifts the wave left by phase / (2 pi f)", "rad").finite();
    s.add("offset", &config_.offset, "centre level", "<unit>").finite();
  }
  void configure(ConfigureContext& ctx) override {
    square_.emplace(config_);
    declare_output(ctx, "square wave");
  }

 private:
  double value(int, double t) override { return square_->value(t); }
  sources::SquareConfig config_;
  std::optional<sources::Square> square_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::SquareBlock, "sources.square", "square wave with a duty cycle")
