// sources.gaussian_noise: discrete white Gaussian noise mean + stddev n, one draw per tick and
// channel (stddev is per sample, not a spectral density); channel i uses seed + i, so a lockstep
// run reproduces (components/sources/noise.hpp). activate() restarts every stream. Output `out`.

#include <vector>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/noise.hpp"

namespace servoflow {
namespace {

class GaussianNoiseBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("mean", &mean_, "mean", "<unit>").finite();
    s.add("stddev", &stddev_, "standard deviation of each sample", "<unit>").non_negative().finite();
    s.add("seed", &seed_, "seed of channel 0; channel i uses seed + i", "1").range(0, 2147483647);
  }
  void configure(ConfigureContext& ctx) override {
    noise_.clear();
    for (int i = 0; i < channels_; ++i)
      noise_.emplace_back(sources::GaussianNoiseConfig{mean_, stddev_, static_cast<std::uint64_t>(seed_) + i});
    declare_output(ctx, "Gaussian noise");
  }
  void activate() override {
    for (auto& n : noise_) n.reset();
  }

 private:
  double value(int i, double) override { return noise_[static_cast<std::size_t>(i)].next(); }
  double mean_ = 0.0, stddev_ = 1.0;
  int seed_ = 1;
  std::vector<sources::GaussianNoise> noise_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::GaussianNoiseBlock, "sources.gaussian_noise", "seeded Gaussian white noise")
