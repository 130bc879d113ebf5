#pragma once

#include <Eigen/Core>

#include <cmath>

namespace servoflow::dynamics {

// Where each link's mass sits. `kPoint` (the default) puts the whole mass at the link's far end
// with no rotational inertia, the reading that matches the paper's torques; `kRod` is a uniform
// rod (centre of mass at l/2, inertia m l^2 / 12 about it).
enum class MassModel { kPoint, kRod };

// Constant description of a planar two-link elbow arm in a vertical plane.
// q1 is measured from the horizontal, q2 is the elbow angle relative to link 1, so link 2 points
// at q1 + q2 from the horizontal; gravity acts along -y (y up).
struct TwoLinkArmModel {
  double l1 = 1.0;  // m
  double l2 = 1.0;  // m
  double m1 = 1.0;  // kg
  double m2 = 1.0;  // kg
  double g = 9.81;  // m/s^2, magnitude
  MassModel mass_model = MassModel::kPoint;
  bool gravity = true;  // false removes G(q) and the potential energy
};

// The trigonometry of one configuration q, evaluated once and shared by M(q), C(q, q̇) and G(q)
// (Pinocchio-style precomputation): the q-taking members below compute it and forward to the
// members that take it, so both give the same bits. TwoLinkTerms holds what M, C and G need;
// TwoLinkRateTerms adds the sines that only dτ/dt needs.
struct TwoLinkTerms {
  double c1 = 1.0;   // cos q1
  double c2 = 1.0;   // cos q2
  double s2 = 0.0;   // sin q2
  double c12 = 1.0;  // cos(q1 + q2)
};
struct TwoLinkRateTerms : TwoLinkTerms {
  double s1 = 0.0;   // sin q1
  double s12 = 0.0;  // sin(q1 + q2)
};

// Rigid-body dynamics of the two-link arm in closed form:
//   tau = M(q) qdd + C(q, qd) qd + G(q)          (N·m, rad, rad/s, rad/s^2)
// plus its time derivative along a trajectory (needs the jerk), the forward dynamics with an
// optional reflected rotor inertia, and the energies used to check the model.
// The constructor validates the model and throws std::invalid_argument; every other member is
// const, works on fixed-size Eigen types, never allocates and never throws.
class TwoLinkArm {
 public:
  using Vector2 = Eigen::Vector2d;
  using Matrix2 = Eigen::Matrix2d;

  explicit TwoLinkArm(const TwoLinkArmModel& model);

  const TwoLinkArmModel& model() const { return model_; }

  static TwoLinkTerms terms(const Vector2& q) {
    TwoLinkTerms t;
    t.c1 = std::cos(q(0));
    t.c2 = std::cos(q(1));
    t.s2 = std::sin(q(1));
    t.c12 = std::cos(q(0) + q(1));
    return t;
  }
  static TwoLinkRateTerms rate_terms(const Vector2& q) {
    TwoLinkRateTerms t;
    static_cast<TwoLinkTerms&>(t) = terms(q);
    t.s1 = std::sin(q(0));
    t.s12 = std::sin(q(0) + q(1));
    return t;
  }

  // Joint-space inertia matrix M(q), kg·m^2.
  Matrix2 mass_matrix(const Vector2& q) const { return mass_matrix(terms(q)); }
  Matrix2 mass_matrix(const TwoLinkTerms& t) const {
    Matrix2 m;
    m(0, 0) = alpha1_ + 2.0 * beta_ * t.c2;
    m(0, 1) = alpha2_ + beta_ * t.c2;
    m(1, 0) = m(0, 1);
    m(1, 1) = alpha2_;
    return m;
  }
  // C(q, qd) built from the Christoffel symbols, so that dM/dt - 2C is skew-symmetric.
  Matrix2 coriolis_matrix(const Vector2& q, const Vector2& qd) const;
  // The Coriolis/centripetal torque vector C(q, qd) qd, N·m.
  Vector2 coriolis(const Vector2& q, const Vector2& qd) const { return coriolis(terms(q), qd); }
  Vector2 coriolis(const TwoLinkTerms& t, const Vector2& qd) const {
    const double h = -beta_ * t.s2;
    return Vector2(h * (2.0 * qd(0) * qd(1) + qd(1) * qd(1)), -h * qd(0) * qd(0));
  }
  // Gravity torque G(q) = dV/dq, N·m (zero when the model's gravity is off).
  Vector2 gravity(const Vector2& q) const { return gravity(terms(q)); }
  Vector2 gravity(const TwoLinkTerms& t) const {
    return Vector2(gamma1_ * t.c1 + gamma2_ * t.c12, gamma2_ * t.c12);
  }

  // tau = M qdd + C qd + G.
  Vector2 inverse_dynamics(const Vector2& q, const Vector2& qd, const Vector2& qdd) const {
    return inverse_dynamics(terms(q), qd, qdd);
  }
  Vector2 inverse_dynamics(const TwoLinkTerms& t, const Vector2& qd, const Vector2& qdd) const {
    return mass_matrix(t) * qdd + coriolis(t, qd) + gravity(t);
  }
  // d tau / dt along a trajectory with the given position, velocity, acceleration and jerk
  // (analytic, N·m/s). The hybrid controller needs it for the L·dτ/dt term of Eq. (21).
  Vector2 inverse_dynamics_derivative(const Vector2& q, const Vector2& qd, const Vector2& qdd,
                                      const Vector2& qddd) const {
    return inverse_dynamics_derivative(rate_terms(q), qd, qdd, qddd);
  }
  Vector2 inverse_dynamics_derivative(const TwoLinkRateTerms& t, const Vector2& qd, const Vector2& qdd,
                                      const Vector2& qddd) const;
  // qdd = (M + diag(rotor_inertia))^-1 (tau - C qd - G). rotor_inertia is the reflected rotor
  // inertia Jm / r^2 per joint (kg·m^2, must be >= 0; zero gives the bare arm).
  Vector2 forward_dynamics(const Vector2& q, const Vector2& qd, const Vector2& tau,
                           const Vector2& rotor_inertia = Vector2::Zero()) const {
    return forward_dynamics(terms(q), qd, tau, rotor_inertia);
  }
  Vector2 forward_dynamics(const TwoLinkTerms& t, const Vector2& qd, const Vector2& tau,
                           const Vector2& rotor_inertia) const {
    Matrix2 m = mass_matrix(t);
    m(0, 0) += rotor_inertia(0);
    m(1, 1) += rotor_inertia(1);
    const Vector2 rhs = tau - coriolis(t, qd) - gravity(t);
    // M is symmetric positive definite for every q (det = alpha1 alpha2 - alpha2^2 -
    // beta^2 cos^2 q2 > 0 because the masses and lengths are positive), so Cramer's rule is safe.
    const double det = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
    return Vector2((m(1, 1) * rhs(0) - m(0, 1) * rhs(1)) / det, (m(0, 0) * rhs(1) - m(1, 0) * rhs(0)) / det);
  }

  // 1/2 qd^T M qd, J.
  double kinetic_energy(const Vector2& q, const Vector2& qd) const;
  // Gravity potential with zero at q1 = q1 + q2 = 0 (both links horizontal), J.
  double potential_energy(const Vector2& q) const;

 private:
  TwoLinkArmModel model_;
  // M11 = alpha1 + 2 beta cos q2, M12 = alpha2 + beta cos q2, M22 = alpha2.
  double alpha1_ = 0.0;
  double alpha2_ = 0.0;
  double beta_ = 0.0;
  // G1 = gamma1 cos q1 + gamma2 cos(q1 + q2), G2 = gamma2 cos(q1 + q2); g already folded in.
  double gamma1_ = 0.0;
  double gamma2_ = 0.0;
};

}  // namespace servoflow::dynamics
