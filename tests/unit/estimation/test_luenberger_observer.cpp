#include <algorithm>
#include <complex>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>

#include <gtest/gtest.h>

#include <estimation/dare.hpp>
#include <estimation/kalman_filter.hpp>
#include <estimation/luenberger_observer.hpp>

namespace {

using namespace servoflow::estimation;
using servoflow::systems::StateSpaceModel;
using Complex = std::complex<double>;

// A lightly damped discrete oscillator with an integrator, position measured.
StateSpaceModel plant() {
  Eigen::Matrix3d a;
  a << 0.99, 0.1, 0.0, -0.2, 0.98, 0.0, 0.01, 0.0, 1.0;
  return {a, Eigen::Vector3d(0.0, 0.1, 0.0), Eigen::RowVector3d(1.0, 0.0, 0.5), {}};
}

std::vector<Complex> sorted_eigenvalues(const Eigen::MatrixXd& m) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues();
  std::vector<Complex> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(), [](Complex x, Complex y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return v;
}

TEST(LuenbergerObserver, PolePlacementPutsTheErrorPolesWhereAsked) {
  const StateSpaceModel m = plant();
  const std::vector<Complex> poles = {{0.5, 0.2}, {0.5, -0.2}, {0.3, 0.0}};
  const Eigen::MatrixXd lp =
      observer_gain_by_pole_placement(m.a, m.c, poles, ObserverForm::kPredictor);
  const Eigen::MatrixXd lc =
      observer_gain_by_pole_placement(m.a, m.c, poles, ObserverForm::kCurrent);
  const auto pred = sorted_eigenvalues(m.a - lp * m.c);
  const auto curr = sorted_eigenvalues(m.a - lc * m.c * m.a);
  const std::vector<Complex> want = {{0.3, 0.0}, {0.5, -0.2}, {0.5, 0.2}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(pred[i] - want[i]), 1e-9) << i;
    EXPECT_LT(std::abs(curr[i] - want[i]), 1e-9) << i;
  }
}

TEST(LuenbergerObserver, ErrorFollowsTheClosedLoopMatrixPower) {
  // Predictor form without noise: e_k = (A − L C)^k e_0 exactly.
  const StateSpaceModel m = plant();
  const Eigen::MatrixXd l = observer_gain_by_pole_placement(
      m.a, m.c, {{0.6, 0.0}, {0.7, 0.1}, {0.7, -0.1}}, ObserverForm::kPredictor);
  LuenbergerObserver obs(m, l, ObserverForm::kPredictor);
  Eigen::Vector3d x(1.0, -2.0, 0.5);
  const Eigen::Matrix3d f = m.a - l * m.c;
  Eigen::Vector3d e = x;  // the observer starts at 0
  for (int k = 0; k < 60; ++k) {
    const double u = 0.3 * k;
    obs.step(Eigen::VectorXd::Constant(1, u), m.c * x);
    ASSERT_LT((x - obs.estimate() - e).norm(), 1e-12) << k;
    x = m.a * x + m.b * u;
    e = f * e;
    if (k == 0) {
      EXPECT_EQ(obs.estimate(), Eigen::VectorXd(Eigen::Vector3d::Zero()));
    }
  }
}

TEST(LuenbergerObserver, DeadbeatIsExactAfterNSteps) {
  const StateSpaceModel m = plant();
  for (ObserverForm form : {ObserverForm::kPredictor, ObserverForm::kCurrent}) {
    const Eigen::MatrixXd l =
        observer_gain_by_pole_placement(m.a, m.c, {0.0, 0.0, 0.0}, form);
    LuenbergerObserver obs(m, l, form);
    Eigen::Vector3d x(3.0, 1.0, -1.0);
    for (int k = 0; k < 8; ++k) {
      obs.step(Eigen::VectorXd::Constant(1, 1.0), m.c * x);
      // The current form sees y_k at once, so it is exact one step earlier.
      const int exact_from = form == ObserverForm::kCurrent ? 2 : 3;
      if (k >= exact_from) {
        EXPECT_LT((x - obs.estimate()).norm(), 1e-11) << k;
      }
      x = m.a * x + m.b * 1.0;
    }
  }
}

TEST(LuenbergerObserver, SteadyStateKalmanGainIsTheCurrentForm) {
  // With P₀ = P∞ the Kalman filter's gain is K∞ from the start: the current-form observer with
  // L = K∞ gives the same estimates.
  const StateSpaceModel m = plant();
  const Eigen::MatrixXd q = Eigen::Vector3d(0.01, 0.02, 0.001).asDiagonal();
  const Eigen::MatrixXd r = Eigen::MatrixXd::Constant(1, 1, 0.1);
  const SteadyStateKalman ss = steady_state_kalman(m.a, m.c, q, r);
  KalmanFilter<> kf({m.a, m.b, m.c, q, r});
  kf.initialise(Eigen::Vector3d::Zero(), ss.prior_covariance);
  LuenbergerObserver obs(m, ss.gain, ObserverForm::kCurrent);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, std::sin(0.05 * k));
    const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, std::cos(0.03 * k));
    kf.update(y);
    obs.step(u, y);
    ASSERT_LT((kf.state() - obs.estimate()).norm(), 1e-10) << k;
    kf.predict(u);
  }
}

TEST(LuenbergerObserver, BadGainsAndUnobservableModelsThrow) {
  const StateSpaceModel m = plant();
  EXPECT_THROW(LuenbergerObserver(m, Eigen::MatrixXd::Zero(2, 1), ObserverForm::kPredictor),
               std::invalid_argument);
  Eigen::Matrix2d a = Eigen::Vector2d(0.5, 0.9).asDiagonal();
  EXPECT_THROW(observer_gain_by_pole_placement(a, Eigen::RowVector2d(1.0, 0.0), {0.1, 0.2},
                                               ObserverForm::kPredictor),
               std::invalid_argument);
  EXPECT_THROW(observer_gain_by_pole_placement(m.a, Eigen::MatrixXd::Identity(2, 3),
                                               {0.1, 0.2, 0.3}, ObserverForm::kPredictor),
               std::invalid_argument);
  LuenbergerObserver obs(m, Eigen::MatrixXd::Zero(3, 1), ObserverForm::kPredictor);
  EXPECT_FALSE(obs.step(Eigen::VectorXd::Constant(1, NAN), Eigen::VectorXd::Zero(1)));
}

}  // namespace
