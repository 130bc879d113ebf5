// sources.uniform_noise: white noise uniform on [lower, upper], one draw per tick and channel;
// channel i uses seed + i, so a lockstep run reproduces exactly and channels are independent
// (components/sources/noise.hpp). activate() restarts every stream. Output `out`.

#include <vector>

#include "servoflow/sdk/plugin.hpp"
#include "source_block.hpp"
#include "sources/noise.hpp"

namespace servoflow {
namespace {

class UniformNoiseBlock : public SourceBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_source_params(s);
    s.add("lower", &lower_, "lower bound", "<unit>").finite();
    s.add("upper", &upper_, "upper bound (> lower)", "<unit>").finite();
    s.add("seed", &seed_, "seed of channel 0; channel i uses seed + i", "1").range(0, 2147483647);
  }
  void configure(ConfigureContext& ctx) override {
    noise_.clear();
    for (int i = 0; i < channels_; ++i)
      noise_.emplace_back(sources::UniformNoiseConfig{lower_, upper_, static_cast<std::uint64_t>(seed_) + i});
    declare_output(ctx, "uniform noise");
  }
  void activate() override {
    for (auto& n : noise_) n.reset();
  }

 private:
  double value(int i, double) override { return noise_[static_cast<std::size_t>(i)].next(); }
  double lower_ = -1.0, upper_ = 1.0;
  int seed_ = 1;
  std::vector<sources::UniformNoise> noise_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::UniformNoiseBlock, "sources.uniform_noise", "seeded uniform white noise")
