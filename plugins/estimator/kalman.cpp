// estimator.kalman: a linear Kalman filter (components/estimation/kalman_filter.hpp) of
// x+ = A x + B u + w, y = C x + v, cov(w) = Q, cov(v) = R, or of a continuous model
// dx/dt = A x + B u + w (Q the spectral density Qc) discretised at the block's period (A, B by
// ZOH, Q by Van Loan). Each tick: update with the measurement when it is new, publish x(k|k)
// and the innovation y - C x(k|k-1), then predict with this tick's input. P0 empty starts at
// the steady-state prior covariance (the DARE solution), so the gain is steady from the start.
// `publish: predicted` has no direct feedthrough, so a controller may close its loop through the
// estimate: the runtime latches the inputs of the instant before (y_{k-1}, u_{k-1}), the block
// updates and predicts with them and publishes x(k|k-1), the estimate of this tick's state.
//   inputs:  measurement (ActuatorCommand[p], measurement_unit), input (ActuatorCommand[m], input_unit; m > 0)
//   outputs: state (ActuatorCommand[n], state_unit), estimate (JointState[1], estimate_unit),
//            innovation (ActuatorCommand[p], measurement_unit)

#include <optional>
#include <vector>

#include "estimation/dare.hpp"
#include "estimation/kalman_filter.hpp"
#include "servoflow/sdk/plugin.hpp"
#include "state_estimate.hpp"

namespace servoflow {
namespace {

enum class Time { kContinuous, kDiscrete };
enum class Publish { kFiltered, kPredicted };

class KalmanBlock : public StateEstimateBlock {
 public:
  bool direct_feedthrough() const override { return publish_ == Publish::kFiltered; }

  void declare_params(ParamSchema& s) override {
    s.add("a", &a_, "A (n x n), 1/s if continuous").non_empty().finite().required();
    s.add("b", &b_, "B (n x m); empty: no input").finite();
    s.add("c", &c_, "C (p x n): y = C x + v").non_empty().finite().required();
    s.add("q", &q_, "process noise covariance (n x n) per sample; its density Qc [state^2/s] if continuous")
        .non_empty()
        .finite()
        .required();
    s.add("r", &r_, "measurement noise covariance (p x p) per sample, <measurement_unit>^2").non_empty().finite().required();
    s.add("x0", &x0_, "initial estimate (n numbers); empty = 0", "<state>").finite();
    s.add("p0", &p0_, "initial covariance (n x n); empty = the steady-state prior covariance").finite();
    s.add_enum("time", &time_, {{"continuous", Time::kContinuous}, {"discrete", Time::kDiscrete}},
               "continuous (discretised at the block's period) or discrete model");
    s.add_enum("publish", &publish_, {{"filtered", Publish::kFiltered}, {"predicted", Publish::kPredicted}},
               "filtered: x(k|k) from this tick's measurement; predicted: x(k|k-1), no direct feedthrough");
    add_estimate_params(s);
  }

  void configure(ConfigureContext& ctx) override {
    const Eigen::MatrixXd a = table_matrix(a_, "a");
    Eigen::MatrixXd b = table_matrix(b_, "b");
    if (b.size() == 0) b.resize(a.rows(), 0);
    estimation::KalmanModel m;
    if (time_ == Time::kContinuous)
      m = estimation::discretise(
          estimation::ContinuousKalmanModel{a, b, table_matrix(c_, "c"), table_matrix(q_, "q"), table_matrix(r_, "r")},
          ctx.period());
    else
      m = estimation::checked({a, b, table_matrix(c_, "c"), table_matrix(q_, "q"), table_matrix(r_, "r")},
                              "estimator.kalman");
    const auto n = static_cast<int>(m.a.rows()), nu = static_cast<int>(m.b.cols()), p = static_cast<int>(m.c.rows());
    declare_estimate_ports(ctx, n, nu, p);
    ctx.output("innovation", innovation_, p, measurement_unit(), "y - C x(k|k-1) of the last update");
    x0_vec_ = x0_.empty() ? Eigen::VectorXd::Zero(n) : list_vector(x0_);
    if (x0_vec_.size() != n) throw ConfigError("x0 has " + std::to_string(x0_.size()) + " numbers, expected " + std::to_string(n));
    p0_mat_ = p0_.empty() ? estimation::steady_state_kalman(m.a, m.c, m.q, m.r).prior_covariance : table_matrix(p0_, "p0");
    if (p0_mat_.rows() != n || p0_mat_.cols() != n)
      throw ConfigError("p0 is " + std::to_string(p0_mat_.rows()) + "x" + std::to_string(p0_mat_.cols()) +
                        ", expected " + std::to_string(n) + "x" + std::to_string(n));
    has_input_ = nu > 0;
    filter_.emplace(m);
    filter_->initialise(x0_vec_, p0_mat_);
  }

  void activate() override { filter_->initialise(x0_vec_, p0_mat_); }

  Status step(const StepContext&) override {
    bool ok = true;
    if (measurement_.read_status() == ReadStatus::new_data) {
      ok = filter_->update(measurement_.get().value);
      innovation_.value().value = filter_->innovation();
    }
    if (publish_ == Publish::kFiltered) publish(filter_->state());
    if (has_input_) ok = filter_->predict(input()) && ok;
    else filter_->predict();
    if (publish_ == Publish::kPredicted) publish(filter_->state());
    return ok ? Status::ok() : Status::fault("Kalman filter: non-finite measurement or input");
  }

 private:
  std::vector<std::vector<double>> a_, b_, c_, q_, r_, p0_;
  std::vector<double> x0_;
  Time time_ = Time::kContinuous;
  Publish publish_ = Publish::kFiltered;
  Eigen::VectorXd x0_vec_;
  Eigen::MatrixXd p0_mat_;
  bool has_input_ = false;
  std::optional<estimation::KalmanFilter<>> filter_;
  Output<ActuatorCommand> innovation_;
};

}  // namespace
}  // namespace servoflow

SERVOFLOW_REGISTER_BLOCK(servoflow::KalmanBlock, "estimator.kalman",
                         "linear Kalman filter (discrete, or continuous at the block's rate), innovation published")
