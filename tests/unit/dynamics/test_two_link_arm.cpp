#include <dynamics/two_link_arm.hpp>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <stdexcept>

namespace {

using servoflow::dynamics::MassModel;
using servoflow::dynamics::TwoLinkArm;
using servoflow::dynamics::TwoLinkArmModel;
using Vector2 = Eigen::Vector2d;
using Matrix2 = Eigen::Matrix2d;

TwoLinkArmModel model_with(MassModel mass_model, bool gravity = true) {
  TwoLinkArmModel m;
  m.l1 = 1.0;
  m.l2 = 0.8;  // unequal lengths and masses so a swapped index cannot hide
  m.m1 = 1.3;
  m.m2 = 0.7;
  m.mass_model = mass_model;
  m.gravity = gravity;
  return m;
}

class TwoLinkArmBothModels : public ::testing::TestWithParam<MassModel> {};

TEST_P(TwoLinkArmBothModels, InverseThenForwardDynamicsRoundTrips) {
  const TwoLinkArm arm(model_with(GetParam()));
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 200; ++n) {
    const Vector2 q(u(rng), u(rng));
    const Vector2 qd(u(rng), u(rng));
    const Vector2 qdd(u(rng), u(rng));
    const Vector2 tau = arm.inverse_dynamics(q, qd, qdd);
    EXPECT_LT((arm.forward_dynamics(q, qd, tau) - qdd).norm(), 1e-12 * (1.0 + qdd.norm()));

    // With a rotor inertia the forward model must solve (M + Jr) qdd = tau - C qd - G.
    const Vector2 jr(0.25, 0.4);
    const Vector2 tau_r = tau + jr.cwiseProduct(qdd);
    EXPECT_LT((arm.forward_dynamics(q, qd, tau_r, jr) - qdd).norm(), 1e-12 * (1.0 + qdd.norm()));
  }
}

TEST_P(TwoLinkArmBothModels, MassMatrixIsSymmetricPositiveDefinite) {
  const TwoLinkArm arm(model_with(GetParam()));
  for (int k = 0; k <= 64; ++k) {
    const double q2 = -M_PI + 2.0 * M_PI * k / 64.0;
    const Matrix2 m = arm.mass_matrix(Vector2(0.3, q2));
    EXPECT_DOUBLE_EQ(m(0, 1), m(1, 0));
    Eigen::SelfAdjointEigenSolver<Matrix2> es(m);
    EXPECT_GT(es.eigenvalues().minCoeff(), 1e-3);
  }
}

TEST_P(TwoLinkArmBothModels, CoriolisMatrixIsConsistentAndPassive) {
  // C qd from the matrix must equal the vector, and dM/dt - 2C must be skew-symmetric; dM/dt is
  // taken numerically so this also checks the Christoffel symbols against M itself.
  const TwoLinkArm arm(model_with(GetParam()));
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int n = 0; n < 50; ++n) {
    const Vector2 q(u(rng), u(rng));
    const Vector2 qd(u(rng), u(rng));
    const Matrix2 c = arm.coriolis_matrix(q, qd);
    EXPECT_LT((c * qd - arm.coriolis(q, qd)).norm(), 1e-12);
    const double h = 1e-6;
    const Matrix2 dm = (arm.mass_matrix(q + h * qd) - arm.mass_matrix(q - h * qd)) / (2.0 * h);
    const Matrix2 n_mat = dm - 2.0 * c;
    EXPECT_LT((n_mat + n_mat.transpose()).norm(), 1e-8);
  }
}

TEST_P(TwoLinkArmBothModels, GravityIsGradientOfPotential) {
  const TwoLinkArm arm(model_with(GetParam()));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int n = 0; n < 50; ++n) {
    const Vector2 q(u(rng), u(rng));
    const double h = 1e-6;
    const Vector2 e0(h, 0.0);
    const Vector2 e1(0.0, h);
    const Vector2 grad((arm.potential_energy(q + e0) - arm.potential_energy(q - e0)) / (2 * h),
                       (arm.potential_energy(q + e1) - arm.potential_energy(q - e1)) / (2 * h));
    EXPECT_LT((grad - arm.gravity(q)).norm(), 1e-8);
  }
}

TEST_P(TwoLinkArmBothModels, TorqueDerivativeMatchesNumericalDerivative) {
  const TwoLinkArm arm(model_with(GetParam()));
  // A smooth trajectory with all four derivatives in closed form.
  auto traj = [](double t, Vector2& q, Vector2& qd, Vector2& qdd, Vector2& qddd) {
    const double w1 = 1.3;
    const double w2 = 2.1;
    q << 0.3 + 0.7 * std::sin(w1 * t), -0.5 + 0.9 * std::cos(w2 * t);
    qd << 0.7 * w1 * std::cos(w1 * t), -0.9 * w2 * std::sin(w2 * t);
    qdd << -0.7 * w1 * w1 * std::sin(w1 * t), -0.9 * w2 * w2 * std::cos(w2 * t);
    qddd << -0.7 * w1 * w1 * w1 * std::cos(w1 * t), 0.9 * w2 * w2 * w2 * std::sin(w2 * t);
  };
  auto tau_at = [&](double t) {
    Vector2 q, qd, qdd, qddd;
    traj(t, q, qd, qdd, qddd);
    return arm.inverse_dynamics(q, qd, qdd);
  };
  double worst = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.137 * k;
    Vector2 q, qd, qdd, qddd;
    traj(t, q, qd, qdd, qddd);
    const Vector2 analytic = arm.inverse_dynamics_derivative(q, qd, qdd, qddd);
    const double h = 1e-5;
    const Vector2 numeric = (tau_at(t + h) - tau_at(t - h)) / (2.0 * h);
    worst = std::max(worst, (analytic - numeric).norm() / (1.0 + analytic.norm()));
  }
  EXPECT_LT(worst, 1e-7);
}

// RK4 on the free arm (tau = 0, no damping): total energy must stay constant.
double max_energy_drift(const TwoLinkArm& arm, const Vector2& jr) {
  Vector2 q(0.4, -1.1);
  Vector2 qd(1.5, -2.0);
  auto energy = [&](const Vector2& qq, const Vector2& vv) {
    return arm.kinetic_energy(qq, vv) + 0.5 * vv.dot(jr.cwiseProduct(vv)) + arm.potential_energy(qq);
  };
  const double e0 = energy(q, qd);
  const Vector2 zero = Vector2::Zero();
  const double h = 1e-4;
  double drift = 0.0;
  for (int n = 0; n < 10000; ++n) {  // 1 s of large swinging motion
    const Vector2 k1v = arm.forward_dynamics(q, qd, zero, jr);
    const Vector2 k1q = qd;
    const Vector2 k2v = arm.forward_dynamics(q + 0.5 * h * k1q, qd + 0.5 * h * k1v, zero, jr);
    const Vector2 k2q = qd + 0.5 * h * k1v;
    const Vector2 k3v = arm.forward_dynamics(q + 0.5 * h * k2q, qd + 0.5 * h * k2v, zero, jr);
    const Vector2 k3q = qd + 0.5 * h * k2v;
    const Vector2 k4v = arm.forward_dynamics(q + h * k3q, qd + h * k3v, zero, jr);
    const Vector2 k4q = qd + h * k3v;
    q += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    drift = std::max(drift, std::abs(energy(q, qd) - e0));
  }
  return drift / std::abs(e0);
}

TEST_P(TwoLinkArmBothModels, FreeMotionConservesEnergy) {
  const TwoLinkArm arm(model_with(GetParam()));
  EXPECT_LT(max_energy_drift(arm, Vector2::Zero()), 1e-9);
  EXPECT_LT(max_energy_drift(arm, Vector2(0.25, 0.25)), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(MassModels, TwoLinkArmBothModels,
                         ::testing::Values(MassModel::kPoint, MassModel::kRod),
                         [](const ::testing::TestParamInfo<MassModel>& info) {
                           return info.param == MassModel::kPoint ? std::string("Point")
                                                                  : std::string("Rod");
                         });

TEST(TwoLinkArm, PaperArmClosedForms) {
  // Table I arm (unit masses and lengths, point masses), both links horizontal:
  // G = [(m1 + 2 m2) g, m2 g], M = [[m1 + 4 m2, 2 m2], [2 m2, m2]] = [[5, 2], [2, 1]].
  const TwoLinkArm arm{TwoLinkArmModel{}};
  const Vector2 g = arm.gravity(Vector2::Zero());
  EXPECT_NEAR(g(0), 3.0 * 9.81, 1e-12);
  EXPECT_NEAR(g(1), 9.81, 1e-12);
  const Matrix2 m = arm.mass_matrix(Vector2::Zero());
  EXPECT_NEAR(m(0, 0), 5.0, 1e-12);
  EXPECT_NEAR(m(0, 1), 2.0, 1e-12);
  EXPECT_NEAR(m(1, 1), 1.0, 1e-12);
  // Arm pointing straight up: no gravity torque.
  EXPECT_LT(arm.gravity(Vector2(M_PI / 2, 0.0)).norm(), 1e-12);
}

TEST(TwoLinkArm, GravitySwitchRemovesGravityOnly) {
  const TwoLinkArm with(model_with(MassModel::kRod, true));
  const TwoLinkArm without(model_with(MassModel::kRod, false));
  const Vector2 q(0.2, 0.9);
  const Vector2 qd(0.5, -0.3);
  const Vector2 qdd(1.0, 2.0);
  EXPECT_LT(without.gravity(q).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(without.potential_energy(q), 0.0);
  EXPECT_LT((with.inverse_dynamics(q, qd, qdd) - with.gravity(q) -
             without.inverse_dynamics(q, qd, qdd)).norm(), 1e-12);
}

TEST(TwoLinkArm, RejectsBadModels) {
  TwoLinkArmModel m;
  m.l2 = 0.0;
  EXPECT_THROW(TwoLinkArm{m}, std::invalid_argument);
  m = TwoLinkArmModel{};
  m.m1 = -1.0;
  EXPECT_THROW(TwoLinkArm{m}, std::invalid_argument);
  m = TwoLinkArmModel{};
  m.g = std::nan("");
  EXPECT_THROW(TwoLinkArm{m}, std::invalid_argument);
}

}  // namespace
