#pragma once

#include <Eigen/Core>

#include <complex>
#include <vector>

#include <systems/state_space.hpp>

namespace servoflow::estimation {

enum class ObserverForm {
  // x̂_{k|k−1}: the estimate of x_k made before y_k is seen; error e⁺ = (A − L C) e.
  kPredictor,
  // x̂_{k|k}: corrected with y_k at once (Franklin & Powell's current estimator);
  // error e⁺ = (A − L C A) e. A steady-state Kalman filter is this form with L = K.
  kCurrent,
};

// A fixed-gain (Luenberger) observer of the discrete model x⁺ = A x + B u, y = C x + D u:
//   predictor: x̂_k = x̄_k,                  x̄_{k+1} = A x̂_k + B u_k + L (y_k − C x̂_k − D u_k)
//   current:   x̂_k = x̄_k + L (y_k − C x̄_k − D u_k),  x̄_{k+1} = A x̂_k + B u_k
// step(u_k, y_k) returns x̂_k in the chosen form and prepares x̄_{k+1}. L is n x p. Storage is
// fixed-capacity (systems::kMaxDimension), so nothing allocates after construction. The
// constructor throws std::invalid_argument on inconsistent sizes or non-finite entries; step()
// never allocates or throws, and a non-finite u or y leaves the estimate unchanged (returns
// false). Stability is the caller's choice of L (see observer_gain_by_pole_placement).
class LuenbergerObserver {
 public:
  LuenbergerObserver(const systems::StateSpaceModel& discrete_model, const Eigen::MatrixXd& gain,
                     ObserverForm form);

  bool step(const Eigen::Ref<const Eigen::VectorXd>& u,
            const Eigen::Ref<const Eigen::VectorXd>& y) noexcept;
  // Sets x̄ (the estimate the next step starts from).
  void set_state(const Eigen::Ref<const Eigen::VectorXd>& x) noexcept { prediction_ = x; }
  void reset() noexcept { prediction_.setZero(); estimate_.setZero(); }

  const systems::BoundedVector& estimate() const noexcept { return estimate_; }
  // y − C x̄ − D u of the last step (the output error the gain acted on).
  const systems::BoundedVector& output_error() const noexcept { return error_; }
  Eigen::Index states() const noexcept { return a_.rows(); }
  ObserverForm form() const noexcept { return form_; }

 private:
  systems::BoundedMatrix a_, b_, c_, d_, l_;
  ObserverForm form_;
  systems::BoundedVector prediction_, estimate_, error_;
};

// The single-output observer gain L (n x 1) that puts the observer's error poles at `poles`
// (conjugate pairs for complex ones): eig(A − L C) for the predictor form, eig(A − L C A) for
// the current form. By duality with state feedback: Ackermann's formula on (Aᵀ, Cᵀ) or
// (Aᵀ, (C A)ᵀ). Poles at 0 give a deadbeat observer (exact after n steps without noise).
// Design-time: allocates; throws std::invalid_argument when C is not 1 x n, the poles are not
// closed under conjugation or (A, C) is not observable (the current form also needs (A, C A)
// observable, which fails for a singular A).
Eigen::MatrixXd observer_gain_by_pole_placement(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                                const std::vector<std::complex<double>>& poles,
                                                ObserverForm form);

}  // namespace servoflow::estimation
