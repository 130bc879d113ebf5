// estimator.luenberger: a fixed-gain (Luenberger) observer of x+ = A x + B u, y = C x + D u
// (components/estimation/luenberger_observer.hpp), the model continuous (discretised by ZOH at
// the block's period) or discrete. The gain L is given (n x p) or placed: `poles` as [re, im]
// rows, the observer's error poles in z (single output; a complex pole needs its conjugate).
// form predictor publishes x(k|k-1), current x(k|k) (the steady-state Kalman filter's form).
//   inputs:  measurement (ActuatorCommand[p]), input (ActuatorCommand[m])
//   outputs: state (ActuatorCommand[n]), estimate (JointState[1]), error (ActuatorCommand[p]):
//            y - C x(k|k-1) - D u, what the gain acted on

#include <complex>
#include <optional>
#include <vector>

#include "estimation/luenberger_observer.hpp"
#include "servoflow/sdk/plugin.hpp"
#include "state_estimate.hpp"
#include "systems/discretisation.hpp"

namespace servoflow {
namespace {

enum class Time { kContinuous, kDiscrete };

class LuenbergerBlock : public StateEstimateBlock {
 public:
  void declare_params(ParamSchema& s) override {
    s.add("a", &a_, "A (n x n), 1/s if continuous").non_empty().finite().required();
    s.add("b", &b_, "B (n x m)").non_empty().finite().required();
    s.add("c", &c_, "C (p x n)").non_empty().finite().required();
    s.add("d", &d_, "D (p x m); empty = 0").finite();
    s.add("gain", &gain_, "L (n x p); empty: place `poles`").finite();
    s.add("poles", &poles_, "error poles in z as [re, im] rows, n of them (single output)").columns(2).finite();
    s.add("x0", &x0_, "initial estimate (n numbers); empty = 0", "<state>").finite();
    s.add_enum("time", &time_, {{"continuous", Time::kContinuous}, {"discrete", Time::kDiscrete}},
               "continuous (ZOH at the block's period) or discrete model");
    s.add_enum("form", &form_,
               {{"predictor", estimation::ObserverForm::kPredictor}, {"current", estimation::ObserverForm::kCurrent}},
               "predictor: x(k|k-1), error poles eig(A - L C); current: x(k|k), eig(A - L C A)");
    add_estimate_params(s);
  }

  void configure(ConfigureContext& ctx) override {
    systems::StateSpaceModel m{table_matrix(a_, "a"), table_matrix(b_, "b"), table_matrix(c_, "c"), table_matrix(d_, "d")};
    m = systems::checked(m, "estimator.luenberger");
    if (time_ == Time::kContinuous) m = systems::discretise_zoh(m, ctx.period());
    Eigen::MatrixXd l;
    if (!gain_.empty()) {
      l = table_matrix(gain_, "gain");
    } else {
      if (poles_.empty()) throw ConfigError("give the observer gain `gain` or its error `poles`");
      std::vector<std::complex<double>> z;
      for (const auto& row : poles_) z.emplace_back(row[0], row[1]);
      l = estimation::observer_gain_by_pole_placement(m.a, m.c, z, form_);
    }
    const auto n = static_cast<int>(m.a.rows());
    declare_estimate_ports(ctx, n, static_cast<int>(m.b.cols()), static_cast<int>(m.c.rows()));
    ctx.output("error", error_, static_cast<int>(m.c.rows()), measurement_unit(), "y - C x(k|k-1) - D u");
    x0_vec_ = x0_.empty() ? Eigen::VectorXd::Zero(n) : list_vector(x0_);
    if (x0_vec_.size() != n) throw ConfigError("x0 has " + std::to_string(x0_.size()) + " numbers, expected " + std::to_string(n));
    observer_.emplace(m, l, form_);
    observer_->set_state(x0_vec_);
  }

  void activate() override {
    observer_->reset();
    observer_->set_state(x0_vec_);
  }

  Status step(const StepContext&) override {
    if (!measurement_.has_data()) return Status::ok();  // nothing to correct with yet
    const bool ok = observer_->step(input(), measurement_.get().value);
    publish(observer_->estimate());
    error_.value().value = observer_->output_error();
    return ok ? Status::ok() : Status::fault("observer: non-finite measurement or input");
  }

 private:
  std::vector<std::vector<double>> a_, b_, c_, d_, gain_, poles_;
  std::vector<double> x0_;
  Time time_ = Time::kContinuous;
  estimation::ObserverForm form_ = estimation::ObserverForm::kCurrent;
  Eigen::VectorXd x0_vec_;
  std::optional<estimation::LuenbergerObserver> observer_;
  Output<ActuatorCommand> error_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::LuenbergerBlock, "estimator.luenberger",
                         "fixed-gain state observer, gain given or by pole placement")
