#include "dynamics/two_link_arm.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::dynamics {

namespace {

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("TwoLinkArmModel: ") + name +
                                " must be finite and > 0, got " + std::to_string(value));
  }
}

}  // namespace

TwoLinkArm::TwoLinkArm(const TwoLinkArmModel& model) : model_(model) {
  require_positive(model.l1, "l1");
  require_positive(model.l2, "l2");
  require_positive(model.m1, "m1");
  require_positive(model.m2, "m2");
  if (!(model.g >= 0.0) || !std::isfinite(model.g)) {
    throw std::invalid_argument("TwoLinkArmModel: g must be finite and >= 0 (it is a magnitude), got " +
                                std::to_string(model.g));
  }

  double lc1 = model.l1;
  double lc2 = model.l2;
  double i1 = 0.0;
  double i2 = 0.0;
  if (model.mass_model == MassModel::kRod) {
    lc1 = 0.5 * model.l1;
    lc2 = 0.5 * model.l2;
    i1 = model.m1 * model.l1 * model.l1 / 12.0;
    i2 = model.m2 * model.l2 * model.l2 / 12.0;
  }

  alpha2_ = model.m2 * lc2 * lc2 + i2;
  alpha1_ = model.m1 * lc1 * lc1 + i1 + model.m2 * model.l1 * model.l1 + alpha2_;
  beta_ = model.m2 * model.l1 * lc2;
  const double g = model.gravity ? model.g : 0.0;
  gamma1_ = (model.m1 * lc1 + model.m2 * model.l1) * g;
  gamma2_ = model.m2 * lc2 * g;
}

TwoLinkArm::Matrix2 TwoLinkArm::coriolis_matrix(const Vector2& q, const Vector2& qd) const {
  const double h = -beta_ * std::sin(q(1));
  Matrix2 c;
  c(0, 0) = h * qd(1);
  c(0, 1) = h * (qd(0) + qd(1));
  c(1, 0) = -h * qd(0);
  c(1, 1) = 0.0;
  return c;
}

TwoLinkArm::Vector2 TwoLinkArm::inverse_dynamics_derivative(const TwoLinkRateTerms& t, const Vector2& qd,
                                                            const Vector2& qdd,
                                                            const Vector2& qddd) const {
  const double s2 = t.s2;
  const double c2 = t.c2;
  const double s1 = t.s1;
  const double s12 = t.s12;

  // dM/dt q̈: only the cos q2 entries move.
  const double dm11 = -2.0 * beta_ * s2 * qd(1);
  const double dm12 = -beta_ * s2 * qd(1);
  const Vector2 dm_qdd(dm11 * qdd(0) + dm12 * qdd(1), dm12 * qdd(0));

  // d/dt of C qd = [-beta s2 (2 qd1 qd2 + qd2^2), beta s2 qd1^2].
  const double w = 2.0 * qd(0) * qd(1) + qd(1) * qd(1);
  const double dw = 2.0 * (qdd(0) * qd(1) + qd(0) * qdd(1) + qd(1) * qdd(1));
  const Vector2 dc(-beta_ * (c2 * qd(1) * w + s2 * dw),
                   beta_ * (c2 * qd(1) * qd(0) * qd(0) + 2.0 * s2 * qd(0) * qdd(0)));

  const double dg12 = -gamma2_ * s12 * (qd(0) + qd(1));
  const Vector2 dg(-gamma1_ * s1 * qd(0) + dg12, dg12);

  return dm_qdd + mass_matrix(t) * qddd + dc + dg;
}

double TwoLinkArm::kinetic_energy(const Vector2& q, const Vector2& qd) const {
  return 0.5 * qd.dot(mass_matrix(q) * qd);
}

double TwoLinkArm::potential_energy(const Vector2& q) const {
  return gamma1_ * std::sin(q(0)) + gamma2_ * std::sin(q(0) + q(1));
}

}  // namespace servoflow::dynamics
