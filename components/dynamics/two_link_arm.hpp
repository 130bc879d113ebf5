#pragma once

#include <Eigen/Core>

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

  // Joint-space inertia matrix M(q), kg·m^2.
  Matrix2 mass_matrix(const Vector2& q) const;
  // C(q, qd) built from the Christoffel symbols, so that dM/dt - 2C is skew-symmetric.
  Matrix2 coriolis_matrix(const Vector2& q, const Vector2& qd) const;
  // The Coriolis/centripetal torque vector C(q, qd) qd, N·m.
  Vector2 coriolis(const Vector2& q, const Vector2& qd) const;
  // Gravity torque G(q) = dV/dq, N·m (zero when the model's gravity is off).
  Vector2 gravity(const Vector2& q) const;

  // tau = M qdd + C qd + G.
  Vector2 inverse_dynamics(const Vector2& q, const Vector2& qd, const Vector2& qdd) const;
  // d tau / dt along a trajectory with the given position, velocity, acceleration and jerk
  // (analytic, N·m/s). The hybrid controller needs it for the L·dτ/dt term of Eq. (21).
  Vector2 inverse_dynamics_derivative(const Vector2& q, const Vector2& qd, const Vector2& qdd,
                                      const Vector2& qddd) const;
  // qdd = (M + diag(rotor_inertia))^-1 (tau - C qd - G). rotor_inertia is the reflected rotor
  // inertia Jm / r^2 per joint (kg·m^2, must be >= 0; zero gives the bare arm).
  Vector2 forward_dynamics(const Vector2& q, const Vector2& qd, const Vector2& tau,
                           const Vector2& rotor_inertia = Vector2::Zero()) const;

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
