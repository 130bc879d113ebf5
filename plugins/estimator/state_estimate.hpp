#pragma once
// The linear estimators' common ports and parameters (estimator.kalman, estimator.luenberger):
// the model's input u and measurement y in, the state estimate out as an ActuatorCommand of n
// entries (`state`) and, for a controller, as a one-channel JointState (`estimate`) whose
// position, velocity and acceleration are the states named by position_state, velocity_state
// and acceleration_state (-1: that field is 0).

#include <string>
#include <vector>

#include "../common/matrix_param.hpp"
#include "servoflow/sdk/block.hpp"

namespace servoflow {

class StateEstimateBlock : public Block {
 public:
  Role role() const override { return Role::estimator; }

 protected:
  void add_estimate_params(ParamSchema& s) {
    s.add("position_state", &index_[0], "state published as estimate.position (-1: none)", "1").range(-1, kMaxChannels - 1);
    s.add("velocity_state", &index_[1], "state published as estimate.velocity (-1: none)", "1").range(-1, kMaxChannels - 1);
    s.add("acceleration_state", &index_[2], "state published as estimate.acceleration (-1: none)", "1")
        .range(-1, kMaxChannels - 1);
    s.add("input_unit", &input_unit_, "unit of the input u").non_empty();
    s.add("measurement_unit", &measurement_unit_, "unit of the measurement y").non_empty();
    s.add("state_unit", &state_unit_, "unit of the `state` output (1 when the states' units differ)").non_empty();
    s.add("estimate_unit", &estimate_unit_, "unit of the `estimate` joint state's position").non_empty();
  }
  // Ports for n states, m inputs (none declared when 0), p measurements.
  void declare_estimate_ports(ConfigureContext& ctx, int n, int m, int p) {
    if (n > kMaxChannels || m > kMaxChannels || p > kMaxChannels)
      throw ConfigError("the model has " + std::to_string(n) + " states, " + std::to_string(m) + " inputs, " +
                        std::to_string(p) + " outputs: at most 16 each");
    for (int k = 0; k < 3; ++k)
      if (index_[k] >= n)
        throw ConfigError(std::string(kFieldNames[k]) + "_state " + std::to_string(index_[k]) +
                          " is not a state: valid -1..." + std::to_string(n - 1));
    inputs_ = m;
    u_.setZero(m);
    ctx.input("measurement", measurement_, p, measurement_unit_, "y");
    if (m > 0) ctx.input("input", input_, m, input_unit_, "u applied from this tick on");
    ctx.output("state", state_, n, state_unit_, "state estimate x(k|k)");
    ctx.output("estimate", estimate_, 1, estimate_unit_, "chosen states as a joint state");
  }
  // The input of this tick (0 before it has data).
  const ChannelVector& input() {
    if (inputs_ > 0 && input_.has_data()) u_ = input_.get().value;
    return u_;
  }
  void publish(const Eigen::Ref<const Eigen::VectorXd>& x) {
    state_.value().value = x;
    JointState& e = estimate_.value();
    ChannelVector* f[3] = {&e.position, &e.velocity, &e.acceleration};
    for (int k = 0; k < 3; ++k) (*f[k])[0] = index_[k] < 0 ? 0.0 : x[index_[k]];
  }

  const std::string& measurement_unit() const { return measurement_unit_; }

  Input<ActuatorCommand> measurement_;

 private:
  static constexpr const char* kFieldNames[3] = {"position", "velocity", "acceleration"};
  int index_[3] = {0, -1, -1};
  int inputs_ = 0;
  std::string input_unit_ = "V";
  std::string measurement_unit_ = "rad";
  std::string state_unit_ = "1";
  std::string estimate_unit_ = "rad";
  ChannelVector u_;
  Input<ActuatorCommand> input_;
  Output<ActuatorCommand> state_;
  Output<JointState> estimate_;
};

}  // namespace servoflow
