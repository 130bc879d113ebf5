// sources.chirp: a swept sine from start_frequency to end_frequency over `duration`, linear or
// logarithmic, with the exact phase integral (components/sources/chirp.hpp): holds its start
// value before start_time and continues at end_frequency after the sweep. Output `out`.

#include <optional>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/chirp.hpp"

namespace servoflow {
namespace {

class ChirpBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("amplitude", &config_.amplitude, "A", "<unit>").finite();
    s.add("start_frequency", &config_.start_hz, "f0 (> 0 for a logarithmic sweep)", "Hz").non_negative().finite();
    s.add("end_frequency", &config_.end_hz, "f1 (below f0 sweeps down)", "Hz").non_negative().finite();
    s.add("duration", &config_.duration, "T: length of the sweep", "s").positive().finite();
    s.add("start_time", &config_.start_time, "the sweep starts here", "s").non_negative().finite();
    s.add("phase", &config_.phase, "phase at the start of the sweep", "rad").finite();
    s.add("offset", &config_.offset, "added to the sweep", "<unit>").finite();
    s.add_enum("sweep", &config_.sweep,
               {{"linear", sources::ChirpSweep::kLinear}, {"logarithmic", sources::ChirpSweep::kLogarithmic}},
               "linear: f grows linearly in time; logarithmic: equal time per decade");
  }
  void configure(ConfigureContext& ctx) override {
    if (config_.sweep == sources::ChirpSweep::kLogarithmic && !(config_.start_hz > 0 && config_.end_hz > 0))
      throw ConfigError("a logarithmic sweep needs start_frequency > 0 and end_frequency > 0");
    chirp_.emplace(config_);
    declare_output(ctx, "swept sine");
  }

 private:
  double value(int, double t) override { return chirp_->value(t); }
  sources::ChirpConfig config_;
  std::optional<sources::Chirp> chirp_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::ChirpBlock, "sources.chirp", "swept sine, linear or logarithmic")
