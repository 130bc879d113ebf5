// systems.state_space: a linear system from A, B, C, D, discrete or continuous (then discretised
// at the block's period, exactly by zero-order hold or by Tustin), components/systems. With
// D = 0 it has no direct feedthrough and may close a loop (a plant as a graph); see
// linear_system_block.hpp for the tick.
//   input:  in  (ActuatorCommand[columns of B], input_unit)
//   output: out (ActuatorCommand[rows of C], output_unit)

#include <optional>
#include <vector>

#include "linear_system_block.hpp"
#include "servoflow/sdk/plugin.hpp"
#include "systems/discretisation.hpp"
#include "systems/transfer_function.hpp"

namespace servoflow {
namespace {

enum class Time { kContinuous, kDiscrete };

class StateSpaceBlock : public LinearSystemBlock {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("a", &a_, "A (n x n): state matrix, 1/s if continuous").non_empty().finite().required();
    s.add("b", &b_, "B (n x m): input matrix, <state>/(<input_unit>*s) if continuous").non_empty().finite().required();
    s.add("c", &c_, "C (p x n): output matrix, <output_unit>/<state>").non_empty().finite().required();
    s.add("d", &d_, "D (p x m): feedthrough, <output_unit>/<input_unit>; empty = 0").finite();
    s.add("x0", &x0_, "initial state (n numbers); empty = 0", "<state>").finite();
    s.add_enum("time", &time_, {{"continuous", Time::kContinuous}, {"discrete", Time::kDiscrete}},
               "continuous (dx/dt = A x + B u) or discrete (x+ = A x + B u, one step per tick)");
    add_common_params(s, "continuous");
  }

  void configure(ConfigureContext& ctx) override {
    systems::StateSpaceModel m{table_matrix(a_, "a"), table_matrix(b_, "b"), table_matrix(c_, "c"), table_matrix(d_, "d")};
    m = systems::checked(m, "systems.state_space");
    if (time_ == Time::kContinuous)
      m = method_ == systems::Discretisation::kZeroOrderHold ? systems::discretise_zoh(m, ctx.period())
                                                            : systems::discretise_tustin(m, ctx.period(), prewarp_hz_);
    lanes_.assign(m, 1);
    if (!x0_.empty()) {
      if (static_cast<Eigen::Index>(x0_.size()) != m.a.rows())
        throw ConfigError("x0 has " + std::to_string(x0_.size()) + " numbers, A has " + std::to_string(m.a.rows()) +
                          " states");
      lanes_.set_initial_state(list_vector(x0_));
    }
    declare_ports(ctx, "y");
  }

 private:
  std::vector<std::vector<double>> a_, b_, c_, d_;
  std::vector<double> x0_;
  Time time_ = Time::kContinuous;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::StateSpaceBlock, "systems.state_space",
                         "linear system A, B, C, D: continuous (ZOH or Tustin) or discrete")
