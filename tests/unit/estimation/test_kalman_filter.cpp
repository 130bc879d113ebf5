#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Cholesky>

#include <gtest/gtest.h>

#include <estimation/dare.hpp>
#include <estimation/kalman_filter.hpp>
#include <estimation/luenberger_observer.hpp>
#include <sources/noise.hpp>

#include "../kinematics/alloc_counter.hpp"

namespace {

using namespace servoflow::estimation;
using servoflow::sources::GaussianNoise;

constexpr double kDt = 0.01;

// Position and velocity under white acceleration noise (density qc), position measured with
// standard deviation sigma: the discrete model by ZOH and Van Loan.
KalmanModel constant_velocity(double qc, double sigma) {
  ContinuousKalmanModel c;
  c.a = Eigen::Matrix2d{{0, 1}, {0, 0}};
  c.b = Eigen::Vector2d(0, 1);
  c.c = Eigen::RowVector2d(1, 0);
  c.qc = Eigen::Matrix2d{{0, 0}, {0, qc}};
  c.r = Eigen::MatrixXd::Constant(1, 1, sigma * sigma);
  return discretise(c, kDt);
}

TEST(KalmanFilter, ContinuousModelDiscretisedByZohAndVanLoan) {
  const KalmanModel m = constant_velocity(4.0, 0.1);
  const double t = kDt;
  EXPECT_LT((m.a - Eigen::Matrix2d{{1, t}, {0, 1}}).norm(), 1e-16);
  EXPECT_LT((m.b - Eigen::Vector2d(t * t / 2, t)).norm(), 1e-17);
  EXPECT_LT((m.q - 4.0 * Eigen::Matrix2d{{t * t * t / 3, t * t / 2}, {t * t / 2, t}}).norm(),
            1e-16);
  EXPECT_EQ(m.r(0, 0), 0.1 * 0.1);
}

TEST(KalmanFilter, ScalarUpdateIsTheTextbookFormula) {
  KalmanFilter<> f({Eigen::MatrixXd::Ones(1, 1), {}, Eigen::MatrixXd::Ones(1, 1),
                    Eigen::MatrixXd::Constant(1, 1, 0.5), Eigen::MatrixXd::Constant(1, 1, 2.0)});
  f.initialise(Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Constant(1, 1, 3.0));
  ASSERT_TRUE(f.update(Eigen::VectorXd::Constant(1, 4.0)));
  EXPECT_NEAR(f.innovation()(0), 3.0, 1e-15);
  EXPECT_NEAR(f.innovation_covariance()(0, 0), 5.0, 1e-15);
  EXPECT_NEAR(f.gain()(0, 0), 0.6, 1e-15);
  EXPECT_NEAR(f.state()(0), 1.0 + 0.6 * 3.0, 1e-15);
  EXPECT_NEAR(f.covariance()(0, 0), 3.0 * 2.0 / 5.0, 1e-15);
  f.predict();
  EXPECT_NEAR(f.covariance()(0, 0), 1.2 + 0.5, 1e-15);
}

TEST(KalmanFilter, GainConvergesToTheRiccatiSolution) {
  const KalmanModel m = constant_velocity(4.0, 0.05);
  const SteadyStateKalman ss = steady_state_kalman(m.a, m.c, m.q, m.r);
  KalmanFilter<> f(m);
  f.initialise(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity());
  for (int k = 0; k < 3000; ++k) {
    f.update(Eigen::VectorXd::Zero(1));  // the gain does not depend on the data
    if (k < 2999) f.predict(Eigen::VectorXd::Zero(1));
  }
  RecordProperty("gain_difference",  // measured 3.8e-16
                 testing::PrintToString((f.gain() - ss.gain).norm() / ss.gain.norm()));
  EXPECT_LT((f.gain() - ss.gain).norm(), 1e-12 * ss.gain.norm());
  EXPECT_LT((f.covariance() - ss.posterior_covariance).norm(),
            1e-12 * ss.posterior_covariance.norm());
  EXPECT_NEAR(f.innovation_covariance()(0, 0), ss.innovation_covariance(0, 0), 1e-12);
  f.predict(Eigen::VectorXd::Zero(1));
  EXPECT_LT((f.covariance() - ss.prior_covariance).norm(), 1e-12 * ss.prior_covariance.norm());
}

// Simulates the plant with seeded noise and runs the filter from its steady state; checks the
// sample covariance of x − x̂_{k|k} against the Riccati posterior covariance Σ. The error is
// e⁺ = F e + noise with F = (I − K C) A, so its autocovariance is Γ_j = F^j Σ and (Bartlett) the
// sample variance of component i over n steps has variance (2/n) Σ_j Γ_j(i,i)² over j in Z.
TEST(KalmanFilter, EstimationErrorCovarianceMatchesTheRiccatiBound) {
  const KalmanModel m = constant_velocity(4.0, 0.05);
  const SteadyStateKalman ss = steady_state_kalman(m.a, m.c, m.q, m.r);
  const Eigen::Matrix2d lq = m.q.llt().matrixL();
  GaussianNoise w0({0.0, 1.0, 11}), w1({0.0, 1.0, 12}), v({0.0, 1.0, 13}), x0({0.0, 1.0, 14});
  const double sigma = std::sqrt(m.r(0, 0));

  KalmanFilter<2, 1, 1> f(m);
  const Eigen::Matrix2d lp = ss.prior_covariance.llt().matrixL();
  Eigen::Vector2d x = lp * Eigen::Vector2d(x0.next(), x0.next());  // x − x̂ ~ N(0, P∞)
  f.initialise(Eigen::Vector2d::Zero(), ss.prior_covariance);
  const int n = 200000;
  Eigen::Matrix2d sample = Eigen::Matrix2d::Zero();
  double innovation_power = 0.0, innovation_lag1 = 0.0, previous_innovation = 0.0;
  for (int k = 0; k < n; ++k) {
    const double u = std::sin(0.01 * k);
    const Eigen::Matrix<double, 1, 1> y(x(0) + sigma * v.next());
    ASSERT_TRUE(f.update(y));
    const Eigen::Vector2d e = x - f.state();
    sample += e * e.transpose() / n;
    const double nu = f.innovation()(0);
    innovation_power += nu * nu / n;
    innovation_lag1 += nu * previous_innovation / n;
    previous_innovation = nu;
    f.predict(Eigen::Matrix<double, 1, 1>(u));
    x = m.a * x + m.b * u + lq * Eigen::Vector2d(w0.next(), w1.next());
  }
  const Eigen::Matrix2d big_f = (Eigen::Matrix2d::Identity() - ss.gain * m.c) * m.a;
  Eigen::Vector2d bartlett = ss.posterior_covariance.diagonal().array().square().matrix();
  Eigen::Matrix2d gamma = ss.posterior_covariance;
  for (int j = 1; j < 2000; ++j) {
    gamma = big_f * gamma;
    bartlett += 2.0 * gamma.diagonal().array().square().matrix();
  }
  for (int i = 0; i < 2; ++i) {
    const double bound = 5.0 * std::sqrt(2.0 / n * bartlett(i));
    EXPECT_NEAR(sample(i, i), ss.posterior_covariance(i, i), bound) << i;
    RecordProperty("relative_error_" + std::to_string(i),
                   testing::PrintToString(sample(i, i) / ss.posterior_covariance(i, i) - 1.0));
    RecordProperty("relative_bound_" + std::to_string(i),
                   testing::PrintToString(bound / ss.posterior_covariance(i, i)));
  }
  // The optimal filter's innovation is white with variance S.
  const double s = ss.innovation_covariance(0, 0);
  EXPECT_NEAR(innovation_power, s, 5.0 * s * std::sqrt(2.0 / n));
  EXPECT_NEAR(innovation_lag1 / innovation_power, 0.0, 5.0 / std::sqrt(n));
}

TEST(KalmanFilter, RejectsBadMeasurementsAndModels) {
  KalmanFilter<> f(constant_velocity(1.0, 0.1));
  f.initialise(Eigen::Vector2d(1.0, 2.0), Eigen::Matrix2d::Identity());
  EXPECT_FALSE(f.update(Eigen::VectorXd::Constant(1, NAN)));
  EXPECT_FALSE(f.predict(Eigen::VectorXd::Constant(1, INFINITY)));
  EXPECT_EQ(f.state(), Eigen::VectorXd(Eigen::Vector2d(1.0, 2.0)));
  EXPECT_EQ(f.covariance(), Eigen::MatrixXd(Eigen::Matrix2d::Identity()));
  EXPECT_TRUE(f.predict(Eigen::VectorXd::Zero(1)));

  KalmanModel bad = constant_velocity(1.0, 0.1);
  bad.r(0, 0) = 0.0;
  EXPECT_THROW(KalmanFilter<>{bad}, std::invalid_argument);
  bad = constant_velocity(1.0, 0.1);
  bad.q(0, 1) += 1.0;
  EXPECT_THROW(KalmanFilter<>{bad}, std::invalid_argument);
  bad = constant_velocity(1.0, 0.1);
  bad.c = Eigen::RowVector3d(1, 0, 0);
  try {
    KalmanFilter<> g(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "KalmanFilter: C is 1x3, expected 1x2");
  }
  using Fixed = KalmanFilter<3, 1, 1>;
  EXPECT_THROW(Fixed{constant_velocity(1.0, 0.1)}, std::invalid_argument);
}

TEST(KalmanFilter, FixedAndDynamicSizesAgree) {
  const KalmanModel m = constant_velocity(2.0, 0.2);
  KalmanFilter<> dynamic_filter(m);
  KalmanFilter<2, 1, 1> fixed_filter(m);
  dynamic_filter.initialise(Eigen::Vector2d(0.1, 0.0), Eigen::Matrix2d::Identity());
  fixed_filter.initialise(Eigen::Vector2d(0.1, 0.0), Eigen::Matrix2d::Identity());
  for (int k = 0; k < 100; ++k) {
    const Eigen::Matrix<double, 1, 1> y(std::cos(0.1 * k)), u(0.5);
    dynamic_filter.update(y);
    fixed_filter.update(y);
    dynamic_filter.predict(u);
    fixed_filter.predict(u);
  }
  EXPECT_LT((dynamic_filter.state() - fixed_filter.state()).norm(), 1e-12);
  EXPECT_LT((dynamic_filter.covariance() - fixed_filter.covariance()).norm(), 1e-14);
}

TEST(KalmanFilter, PredictAndUpdateDoNotAllocate) {
  // A 6-state, 2-input, 3-output model of dynamic size, large enough for Eigen's blocked paths.
  KalmanModel m;
  m.a = Eigen::MatrixXd::Identity(6, 6) * 0.9 + Eigen::MatrixXd::Constant(6, 6, 0.01);
  m.b = Eigen::MatrixXd::Ones(6, 2);
  m.c = Eigen::MatrixXd::Identity(3, 6);
  m.q = Eigen::MatrixXd::Identity(6, 6) * 0.1;
  m.r = Eigen::MatrixXd::Identity(3, 3);
  KalmanFilter<> f(m);
  KalmanFilter<2, 1, 1> small(constant_velocity(1.0, 0.1));
  servoflow::systems::StateSpaceModel plant{m.a, m.b, m.c, {}};
  LuenbergerObserver observer(plant, Eigen::MatrixXd::Constant(6, 3, 0.1), ObserverForm::kCurrent);
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(3), u = Eigen::VectorXd::Ones(2);
  const Eigen::Matrix<double, 1, 1> y1(1.0), u1(0.0);
  servoflow_test::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    f.update(y);
    f.predict(u);
    small.update(y1);
    small.predict(u1);
    observer.step(u, y);
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
