#pragma once
// The linear systems' common part (systems.state_space, systems.transfer_function): discrete
// models x+ = A x + B u, y = C x + D u stepped once per tick, on ActuatorCommand ports.
// With D = 0 the block has no direct feedthrough, so it may close a loop like a plant: it reads
// the input the runtime latched at the start of the instant (u_{k-1}), advances x_k = A x_{k-1}
// + B u_{k-1} (from the second tick on) and publishes y_k = C x_k. With D != 0 it publishes
// y_k = C x_k + D u_k from the current input and then advances. Before the input has data, u = 0.

#include <string>
#include <vector>

#include "../common/matrix_param.hpp"
#include "servoflow/sdk/block.hpp"
#include "systems/state_space.hpp"
#include "systems/transfer_function.hpp"

namespace servoflow {

// One discrete model per lane; lane j reads inputs [j*m, (j+1)*m) and writes outputs
// [j*p, (j+1)*p) of the ports (a SISO transfer function has one lane per channel).
class LinearSystemLanes {
 public:
  void assign(const systems::StateSpaceModel& discrete, int lanes) {
    const systems::StateSpaceModel m = systems::checked(discrete, "model");
    models_.assign(static_cast<std::size_t>(lanes), systems::DiscreteStateSpace(m));
    c_ = m.c;
    m_ = static_cast<int>(m.b.cols());
    p_ = static_cast<int>(m.c.rows());
    feedthrough_ = models_.front().has_direct_feedthrough();
    u_.setZero(m_);
    y_.setZero(p_);
  }
  int inputs() const { return m_ * static_cast<int>(models_.size()); }
  int outputs() const { return p_ * static_cast<int>(models_.size()); }
  bool feedthrough() const { return feedthrough_; }
  void set_initial_state(const Eigen::VectorXd& x0) {
    for (auto& s : models_) s.set_state(x0);
    x0_ = x0;
  }
  void reset() {
    for (auto& s : models_) {
      if (x0_.size() == s.states()) s.set_state(x0_);
      else s.reset();
    }
  }

  // One tick: `u` has inputs() entries (zeros before data), `y` gets outputs() entries.
  bool step(const ChannelVector& u, ChannelVector& y, std::int64_t tick) {
    bool ok = true;
    y.resize(outputs());
    for (std::size_t j = 0; j < models_.size(); ++j) {
      const auto lane = static_cast<Eigen::Index>(j);
      u_ = u.segment(lane * m_, m_);
      systems::DiscreteStateSpace& s = models_[j];
      if (feedthrough_) {
        ok = s.step(u_, y_) && ok;  // y_k = C x_k + D u_k, then x_{k+1}
      } else {
        if (tick > 0) ok = s.step(u_, y_) && ok;  // x_k from x_{k-1} and the latched u_{k-1}
        y_.noalias() = c_ * s.state();
      }
      y.segment(lane * p_, p_) = y_;
    }
    return ok;
  }

 private:
  std::vector<systems::DiscreteStateSpace> models_;
  systems::BoundedMatrix c_;
  systems::BoundedVector u_, y_;
  Eigen::VectorXd x0_;
  int m_ = 1, p_ = 1;
  bool feedthrough_ = false;
};

// The block around the lanes: input `in`, output `out` (ActuatorCommand) in input_unit and
// output_unit; a derived block builds the discrete model in configure() and calls
// declare_ports().
class LinearSystemBlock : public Block {
 public:
  bool direct_feedthrough() const override { return lanes_.feedthrough(); }
  void activate() override { lanes_.reset(); }
  Status step(const StepContext& ctx) override {
    if (in_.has_data()) u_ = in_.get().value;
    return lanes_.step(u_, out_.value().value, ctx.tick) ? Status::ok() : Status::fault("non-finite input");
  }

 protected:
  // discretisation (zoh | tustin) and prewarp, for a continuous model; then the units.
  void add_common_params(ParamSchema& s, const char* continuous) {
    s.add_enum("discretisation", &method_,
               {{"zoh", systems::Discretisation::kZeroOrderHold}, {"tustin", systems::Discretisation::kTustin}},
               std::string(continuous) + " only: zoh (exact for the held input) or tustin");
    s.add("prewarp", &prewarp_hz_, "tustin only: frequency matched exactly, 0 = none", "Hz").non_negative().finite();
    s.add("input_unit", &input_unit_, "unit of the input").non_empty();
    s.add("output_unit", &output_unit_, "unit of the output").non_empty();
  }
  void declare_ports(ConfigureContext& ctx, const std::string& out_description) {
    u_.setZero(lanes_.inputs());
    ctx.input("in", in_, lanes_.inputs(), input_unit_, "u");
    ctx.output("out", out_, lanes_.outputs(), output_unit_, out_description);
  }
  LinearSystemLanes lanes_;
  systems::Discretisation method_ = systems::Discretisation::kZeroOrderHold;
  double prewarp_hz_ = 0.0;

 private:
  std::string input_unit_ = "1";
  std::string output_unit_ = "1";
  ChannelVector u_;
  Input<ActuatorCommand> in_;
  Output<ActuatorCommand> out_;
};

}  // namespace servoflow
