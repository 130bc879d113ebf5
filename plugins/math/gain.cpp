// math.gain: y = K u, per channel (`gain` for every channel or `gains` one per channel) or a full
// `matrix` (rows = output channels, columns = input channels), components/math/gain.hpp. On a
// JointState every field is multiplied alike. Units follow the parameters: a gain from rad to V
// reads input_unit: rad, output_unit: V and is in V/rad.
//   input:  in  (ActuatorCommand or JointState [channels, or the matrix's columns], input_unit)
//   output: out (the same type [channels, or the matrix's rows], output_unit)

#include <optional>
#include <vector>

#include "../common/signal_block.hpp"
#include "math/gain.hpp"
#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class GainBlock : public SignalBlock {
 public:
  void declare_params(ParamSchema& s) override {
    add_signal_params(s, "number of channels (per-channel gain; a matrix sets its own sizes)");
    s.add("gain", &gain_, "k of every channel", "<output_unit>/<input_unit>").finite();
    s.add("gains", &gains_, "k_i per channel (replaces gain)", "<output_unit>/<input_unit>")
        .size_of("channels")
        .finite()
        .or_empty();
    s.add("matrix", &matrix_, "K, one row per output channel (replaces gain, gains and channels)",
          "<output_unit>/<input_unit>")
        .finite();
    s.add("input_unit", &input_unit_, "unit of the input").non_empty();
    s.add("output_unit", &output_unit_, "unit of the output").non_empty();
  }

  void configure(ConfigureContext& ctx) override {
    if (!matrix_.empty()) {
      const std::size_t cols = matrix_.front().size();
      if (matrix_.size() > static_cast<std::size_t>(kMaxChannels) || cols < 1 || cols > static_cast<std::size_t>(kMaxChannels))
        throw ConfigError("matrix is " + std::to_string(matrix_.size()) + "x" + std::to_string(cols) +
                          ", expected 1..16 rows of 1..16 numbers");
      Eigen::MatrixXd k(matrix_.size(), cols);
      for (std::size_t r = 0; r < matrix_.size(); ++r) {
        if (matrix_[r].size() != cols)
          throw ConfigError("matrix row " + std::to_string(r) + " has " + std::to_string(matrix_[r].size()) +
                            " numbers, row 0 has " + std::to_string(cols));
        for (std::size_t c = 0; c < cols; ++c) k(r, c) = matrix_[r][c];
      }
      gain_op_.emplace(math::Gain::matrix(k));
    } else {
      Eigen::VectorXd k = Eigen::VectorXd::Constant(channels_, gain_);
      for (std::size_t i = 0; i < gains_.size(); ++i) k(static_cast<Eigen::Index>(i)) = gains_[i];
      gain_op_.emplace(math::Gain::per_channel(k));
    }
    const int in = static_cast<int>(gain_op_->inputs()), out = static_cast<int>(gain_op_->outputs());
    declare_signal_ports(ctx, in, input_unit_, "signal to scale", out, output_unit_, "K times the input");
  }

  Status step(const StepContext&) override {
    const Eigen::Index n = gain_op_->outputs();
    each_field([&](int, const ChannelVector& x, ChannelVector& y) {
      y.resize(n);
      gain_op_->apply(x, y);
    });
    return Status::ok();
  }

 private:
  double gain_ = 1.0;
  std::vector<double> gains_;
  std::vector<std::vector<double>> matrix_;
  std::string input_unit_ = "1";
  std::string output_unit_ = "1";
  std::optional<math::Gain> gain_op_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::GainBlock, "math.gain", "y = K u: per-channel gains or a matrix, with unit conversion")
