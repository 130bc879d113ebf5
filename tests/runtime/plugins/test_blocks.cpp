// Small blocks for the runtime's own tests (loaded as libservoflow_test.so from build/test_plugins).
// Unlike plugins/, one file registers several blocks: the registration must allow it.
//   test.source   out = offset + slope*t on every channel (ActuatorCommand or JointState)
//   test.gain     out = gain * in (direct feedthrough)
//   test.delay    out = in as it was at the start of the tick (no direct feedthrough)
//   test.fault    passes in through; returns a fault from t >= at
//   test.throw    passes in through; throws from t >= at
//   test.nan      out = NaN from t >= at
//   test.alloc    out = in, allocating `allocations` times per step (for the harness's counter)
//   test.driver   out = gain * in, role driver (safe state: out = 0)

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "servoflow/sdk/plugin.hpp"

namespace servoflow {
namespace {

class Source : public Block {
 public:
  enum class Type { kCommand, kJoint };
  void declare_params(ParamSchema& s) override {
    s.add("channels", &n_, "channels").range(1, kMaxChannels);
    s.add("unit", &unit_, "unit").non_empty();
    s.add_enum("type", &type_, {{"command", Type::kCommand}, {"joint", Type::kJoint}}, "message type");
    s.add("slope", &slope_, "per second").finite();
    s.add("offset", &offset_, "at t = 0");
    s.add("offsets", &offsets_, "per-channel offsets (replace offset)").size_of("channels").or_empty();
    s.add("period_hint", &period_hint_, "unused; a positive duration", "s").positive();
  }
  void configure(ConfigureContext& ctx) override {
    if (type_ == Type::kCommand) ctx.output("out", cmd_, n_, unit_, "ramp");
    else ctx.output("out", joint_, n_, unit_, "ramp");
  }
  Status step(const StepContext& ctx) override {
    for (int i = 0; i < n_; ++i) {
      const double v = (offsets_.empty() ? offset_ : offsets_[static_cast<std::size_t>(i)]) + slope_ * ctx.t;
      if (type_ == Type::kCommand) cmd_->value[i] = v;
      else joint_->position[i] = v;
    }
    return Status::ok();
  }

 private:
  int n_ = 1;
  std::string unit_ = "V";
  Type type_ = Type::kCommand;
  double slope_ = 1.0, offset_ = 0.0, period_hint_ = 1.0;
  std::vector<double> offsets_;
  Output<ActuatorCommand> cmd_;
  Output<JointState> joint_;
};

class Gain : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &n_, "channels");
    s.add("gain", &gain_, "factor");
    s.add("unit", &unit_, "unit of in and out");
    s.add("at", &at_, "time of the fault (test.fault, test.throw, test.nan)", "s");
  }
  void configure(ConfigureContext& ctx) override {
    ctx.input("in", in_, n_, unit_, "input");
    ctx.output("out", out_, n_, unit_, "output");
  }
  Status step(const StepContext& ctx) override {
    if (in_.has_data()) out_->value = gain_ * in_->value;
    return special(ctx);
  }

 protected:
  virtual Status special(const StepContext&) { return Status::ok(); }
  int n_ = 1;
  double gain_ = 1.0;
  double at_ = 1e300;
  std::string unit_ = "V";
  Input<ActuatorCommand> in_;
  Output<ActuatorCommand> out_;
};

class Delay : public Gain {
 public:
  bool direct_feedthrough() const override { return false; }
};

class Fault : public Gain {
  Status special(const StepContext& ctx) override {
    return ctx.t >= at_ ? Status::fault("test fault") : Status::ok();
  }
};

class Throw : public Gain {
  Status special(const StepContext& ctx) override {
    if (ctx.t >= at_) throw std::runtime_error("test exception");
    return Status::ok();
  }
};

class Nan : public Gain {
  Status special(const StepContext& ctx) override {
    if (ctx.t >= at_) out_->value.setConstant(std::numeric_limits<double>::quiet_NaN());
    return Status::ok();
  }
};

// Allocates through operator new (std::vector) and through malloc (a dynamic Eigen vector).
class Alloc : public Gain {
 public:
  void declare_params(ParamSchema& s) override {
    Gain::declare_params(s);
    s.add("allocations", &allocations_, "heap allocations per step: the first by new, the rest by malloc")
        .non_negative();
  }
  Status special(const StepContext&) override {
    if (allocations_ > 0) {
      std::vector<double> v(8, 1.0);
      sink_ += v[3];
    }
    for (int i = 1; i < allocations_; ++i) {
      Eigen::VectorXd x = Eigen::VectorXd::Constant(32, 1.0);
      sink_ += x.sum();
    }
    return Status::ok();
  }

 private:
  int allocations_ = 0;
  double sink_ = 0.0;
};

class Driver : public Gain {
 public:
  Role role() const override { return Role::driver; }
  void safe_state() override { out_->value.setZero(); }
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::Alloc, "test.alloc", "passes in through, allocating on every step")
SERVOFLOW_REGISTER_BLOCK(servoflow::Source, "test.source", "ramp source")
SERVOFLOW_REGISTER_BLOCK(servoflow::Gain, "test.gain", "gain, direct feedthrough")
SERVOFLOW_REGISTER_BLOCK(servoflow::Delay, "test.delay", "one-tick delay, no direct feedthrough")
SERVOFLOW_REGISTER_BLOCK(servoflow::Fault, "test.fault", "faults from t >= at")
SERVOFLOW_REGISTER_BLOCK(servoflow::Throw, "test.throw", "throws from t >= at")
SERVOFLOW_REGISTER_BLOCK(servoflow::Nan, "test.nan", "NaN from t >= at")
SERVOFLOW_REGISTER_BLOCK(servoflow::Driver, "test.driver", "gain with the driver role (safe state 0)")
