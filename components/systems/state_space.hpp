#pragma once

#include <Eigen/Core>

#include <complex>

namespace servoflow::systems {

// The largest number of states, inputs or outputs: the channel limit of servoflow's messages
// (runtime/include/servoflow/messages.hpp), which also bounds the run-time storage below.
inline constexpr int kMaxDimension = 16;

using BoundedVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDimension, 1>;
using BoundedMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                    kMaxDimension, kMaxDimension>;

// A linear model ẋ = A x + B u, y = C x + D u (continuous), or x⁺ = A x + B u, y = C x + D u
// (discrete). Sizes n states (n may be 0: a static gain D), m inputs, p outputs. An empty D
// means zero. Units are the caller's; time in s.
struct StateSpaceModel {
  Eigen::MatrixXd a;  // n x n
  Eigen::MatrixXd b;  // n x m
  Eigen::MatrixXd c;  // p x n
  Eigen::MatrixXd d;  // p x m, or empty for 0
};

// Checks the sizes (A square, B with n rows, C with n columns, D p x m or empty, 1 <= m, p and
// n <= kMaxDimension) and that every entry is finite; returns the model with an empty D
// replaced by zeros. Throws std::invalid_argument naming `who`, the matrix, its size and the
// expected one. An n = 0 model needs B as 0 x m and C as p x 0 (or the sizes from D).
StateSpaceModel checked(const StateSpaceModel& model, const char* who);

// The frequency response matrix (p x m): C (sI − A)⁻¹ B + D at s = j 2π f (continuous) or at
// z = e^{j 2π f T} (discrete, period T [s]). Allocates; throws std::invalid_argument on bad sizes
// or when s (z) is an eigenvalue of A.
Eigen::MatrixXcd continuous_frequency_response(const StateSpaceModel& model, double frequency_hz);
Eigen::MatrixXcd discrete_frequency_response(const StateSpaceModel& model, double sample_period,
                                             double frequency_hz);
// C (sI − A)⁻¹ B + D at any complex point.
Eigen::MatrixXcd transfer_matrix(const StateSpaceModel& model, std::complex<double> s);

// The DC gain: D − C A⁻¹ B (continuous), C (I − A)⁻¹ B + D (discrete). Throws
// std::invalid_argument when A (I − A) is singular: an integrator has no DC gain.
Eigen::MatrixXd continuous_dc_gain(const StateSpaceModel& model);
Eigen::MatrixXd discrete_dc_gain(const StateSpaceModel& model);

// A discrete state-space system stepped once per tick: y_k = C x_k + D u_k, then
// x_{k+1} = A x_k + B u_k (so y_k depends on u_k only through D: with D = 0 the block has no
// direct feedthrough). Storage is fixed-capacity (kMaxDimension), so nothing allocates after
// construction. The constructor throws std::invalid_argument as checked() does; step() and the
// state setters never allocate or throw. A non-finite input makes step() return false, write
// NaN to y and leave the state as it was.
class DiscreteStateSpace {
 public:
  explicit DiscreteStateSpace(const StateSpaceModel& discrete_model);

  // u has inputs() entries, y outputs() entries (y must not alias u).
  bool step(const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::VectorXd> y) noexcept;
  void reset() noexcept { x_.setZero(); }
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& x) noexcept { x_ = x; }
  // x = (I − A)⁻¹ B u: the equilibrium for a constant input u, so that y = dc_gain·u from the
  // first step. Returns false (state unchanged) when I − A is singular or u is not finite.
  bool set_steady_state(const Eigen::Ref<const Eigen::VectorXd>& u) noexcept;

  const BoundedVector& state() const noexcept { return x_; }
  Eigen::Index states() const noexcept { return a_.rows(); }
  Eigen::Index inputs() const noexcept { return b_.cols(); }
  Eigen::Index outputs() const noexcept { return c_.rows(); }
  bool has_direct_feedthrough() const noexcept { return !d_.isZero(0.0); }

 private:
  BoundedMatrix a_, b_, c_, d_;
  BoundedMatrix equilibrium_;  // (I − A)⁻¹ B, valid when has_equilibrium_
  bool has_equilibrium_ = false;
  BoundedVector x_;
  BoundedVector x_next_;
};

}  // namespace servoflow::systems
