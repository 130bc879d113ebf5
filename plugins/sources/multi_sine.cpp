// sources.multi_sine: offset + sum_k A_k sin(2 pi f_k t + phi_k) (components/sources/
// multi_sine.hpp), the excitation of a frequency-response measurement: `phases: schroeder` gives
// Schroeder's low-crest-factor phases, `phases: zero` all 0, or per-line phases in `phase_list`.
// Output `out` (see source_block.hpp).

#include <optional>
#include <vector>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/multi_sine.hpp"

namespace servoflow {
namespace {

enum class Phases { kZero, kSchroeder, kList };

class MultiSineBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("frequencies", &frequencies_, "f_k of the lines", "Hz").non_empty().non_negative().finite().required();
    s.add("amplitudes", &amplitudes_, "A_k, one per line; empty = `amplitude` on every line", "<unit>").finite();
    s.add("amplitude", &amplitude_, "amplitude of every line when amplitudes is empty", "<unit>").finite();
    s.add_enum("phases", &phases_, {{"zero", Phases::kZero}, {"schroeder", Phases::kSchroeder}, {"list", Phases::kList}},
               "zero, Schroeder's (low crest factor, for harmonic lines) or phase_list");
    s.add("phase_list", &phase_list_, "phi_k, one per line (phases: list)", "rad").finite();
    s.add("offset", &offset_, "added to the sum", "<unit>").finite();
  }
  void configure(ConfigureContext& ctx) override {
    sources::MultiSineConfig c;
    c.frequencies_hz = frequencies_;
    c.amplitudes = amplitudes_.empty() ? std::vector<double>(frequencies_.size(), amplitude_) : amplitudes_;
    if (phases_ == Phases::kSchroeder) c.phases = sources::schroeder_phases(c.amplitudes);
    if (phases_ == Phases::kList) c.phases = phase_list_;
    c.offset = offset_;
    sum_.emplace(c);  // throws on mismatched sizes, naming them
    declare_output(ctx, "sum of sines");
  }

 private:
  double value(int, double t) override { return sum_->value(t); }
  std::vector<double> frequencies_;
  std::vector<double> amplitudes_;
  double amplitude_ = 1.0;
  Phases phases_ = Phases::kSchroeder;
  std::vector<double> phase_list_;
  double offset_ = 0.0;
  std::optional<sources::MultiSine> sum_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::MultiSineBlock, "sources.multi_sine",
                         "sum of sines (Schroeder phases) for frequency-response measurement")
