// Small blocks for the runtime's own tests (loaded as libservoflow_test.so from build/test_plugins).
//   test.source   out = offset + slope*t on every channel (ActuatorCommand or JointState)
//   test.gain     out = gain * in (direct feedthrough)
//   test.delay    out = in as it was at the start of the tick (no direct feedthrough)
//   test.fault    passes in through; returns a fault from t >= at
//   test.throw    passes in through; throws from t >= at
//   test.nan      out = NaN from t >= at
//   test.driver   out = gain * in, role driver (safe state: out = 0)

#include <cmath>
#include <limits>
#include <stdexcept>

#include "servoflow/plugin.hpp"

namespace servoflow {
namespace {

class Source : public Block {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("channels", &n_, "channels");
    s.add("unit", &unit_, "unit");
    s.add("type", &type_, "message type").one_of({"command", "joint"});
    s.add("slope", &slope_, "per second");
    s.add("offset", &offset_, "at t = 0");
  }
  void configure(ConfigureContext& ctx) override {
    if (type_ == "command") ctx.output("out", cmd_, n_, unit_, "ramp");
    else ctx.output("out", joint_, n_, unit_, "ramp");
  }
  Status step(const StepContext& ctx) override {
    double v = offset_ + slope_ * ctx.t;
    if (type_ == "command") cmd_->value.setConstant(v);
    else joint_->position.setConstant(v);
    return Status::ok();
  }

 private:
  int n_ = 1;
  std::string unit_ = "V", type_ = "command";
  double slope_ = 1.0, offset_ = 0.0;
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

class Driver : public Gain {
 public:
  Role role() const override { return Role::driver; }
  void safe_state() override { out_->value.setZero(); }
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_PLUGIN("test", SERVOFLOW_BLOCK("test.source", servoflow::Source, "ramp source"),
                 SERVOFLOW_BLOCK("test.gain", servoflow::Gain, "gain, direct feedthrough"),
                 SERVOFLOW_BLOCK("test.delay", servoflow::Delay, "one-tick delay, no direct feedthrough"),
                 SERVOFLOW_BLOCK("test.fault", servoflow::Fault, "faults from t >= at"),
                 SERVOFLOW_BLOCK("test.throw", servoflow::Throw, "throws from t >= at"),
                 SERVOFLOW_BLOCK("test.nan", servoflow::Nan, "NaN from t >= at"),
                 SERVOFLOW_BLOCK("test.driver", servoflow::Driver, "gain with the driver role (safe state 0)"))
