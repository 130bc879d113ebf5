#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::estimation {

// x_{k+1} = A x_k + B u_k + w_k,  y_k = C x_k + v_k,  cov(w) = Q, cov(v) = R (per sample).
// Sizes: n states (>= 1), m inputs (>= 0: B may be n x 0), p outputs (>= 1).
struct KalmanModel {
  Eigen::MatrixXd a, b, c, q, r;
};

// A continuous model ẋ = A x + B u + w, E w(t)w(s)ᵀ = Qc δ(t − s) [state-unit²/s], measured
// at each tick as y_k = C x(t_k) + v_k with cov(v) = R (the sensor's per-sample covariance).
struct ContinuousKalmanModel {
  Eigen::MatrixXd a, b, c, qc, r;
};

// Checks sizes, finiteness, Q symmetric positive semidefinite and R symmetric positive definite;
// throws std::invalid_argument naming the matrix. Returns the model with an empty B made n x 0.
KalmanModel checked(const KalmanModel& model, const char* who);

// The discrete model at period T [s]: A, B by zero-order hold (the input is held over a tick),
// Q by Van Loan's method (Q = ∫₀^T e^{Aτ} Qc e^{Aᵀτ} dτ), C and R unchanged. Throws
// std::invalid_argument on bad sizes or T; allocates.
KalmanModel discretise(const ContinuousKalmanModel& model, double sample_period);

// Linear discrete Kalman filter with the covariance updated in Joseph form,
//   P⁺ = (I − K C) P (I − K C)ᵀ + K R Kᵀ,
// which stays symmetric positive semidefinite under rounding and is right for any gain.
// predict(u): x̂ ← A x̂ + B u, P ← A P Aᵀ + Q. update(y): innovation e = y − C x̂, its covariance
// S = C P Cᵀ + R, gain K = P Cᵀ S⁻¹ (solved by Cholesky, never inverted), x̂ ← x̂ + K e. A tick
// of a block is update(y_k) then predict(u_k); the estimate after update is x̂_{k|k}.
// Nx, Nu, Ny fix the sizes at compile time (Eigen::Dynamic: sizes from the model, every buffer
// allocated at construction). Either way predict() and update() never allocate or throw. The
// constructor throws std::invalid_argument as checked() does (and on sizes that disagree with
// fixed template sizes). update() rejects a non-finite y or an S that is not positive definite,
// predict(u) a non-finite u: they return false and leave x̂ and P unchanged.
template <int Nx = Eigen::Dynamic, int Nu = Eigen::Dynamic, int Ny = Eigen::Dynamic>
class KalmanFilter {
 public:
  using StateVector = Eigen::Matrix<double, Nx, 1>;
  using OutputVector = Eigen::Matrix<double, Ny, 1>;
  using StateMatrix = Eigen::Matrix<double, Nx, Nx>;
  using InputMatrix = Eigen::Matrix<double, Nx, Nu>;
  using OutputMatrix = Eigen::Matrix<double, Ny, Nx>;
  using GainMatrix = Eigen::Matrix<double, Nx, Ny>;
  using OutputCovariance = Eigen::Matrix<double, Ny, Ny>;

  explicit KalmanFilter(const KalmanModel& model);

  // x̂ and P at the current time (P symmetric positive semidefinite).
  template <class X, class P>
  void initialise(const Eigen::MatrixBase<X>& x0, const Eigen::MatrixBase<P>& p0) noexcept {
    x_ = x0;
    p_ = p0;
  }
  template <class U>
  bool predict(const Eigen::MatrixBase<U>& u) noexcept;
  void predict() noexcept;  // for a model without inputs (or u = 0)
  template <class Y>
  bool update(const Eigen::MatrixBase<Y>& y) noexcept;

  const StateVector& state() const noexcept { return x_; }
  const StateMatrix& covariance() const noexcept { return p_; }
  // From the last update(): e = y − C x̂_{k|k−1}, S and K (zero before the first update).
  const OutputVector& innovation() const noexcept { return e_; }
  const OutputCovariance& innovation_covariance() const noexcept { return s_; }
  const GainMatrix& gain() const noexcept { return k_; }
  Eigen::Index states() const noexcept { return a_.rows(); }
  Eigen::Index inputs() const noexcept { return b_.cols(); }
  Eigen::Index outputs() const noexcept { return c_.rows(); }

 private:
  void propagate_covariance() noexcept;
  void symmetrise() noexcept;

  StateMatrix a_, q_;
  InputMatrix b_;
  OutputMatrix c_;
  OutputCovariance r_;
  StateVector x_, x_tmp_;
  StateMatrix p_, work_nn_, i_kc_;
  OutputMatrix cp_, kt_;
  GainMatrix k_, kr_;
  OutputCovariance s_;
  OutputVector e_;
  Eigen::LLT<OutputCovariance> llt_;
};

template <int Nx, int Nu, int Ny>
KalmanFilter<Nx, Nu, Ny>::KalmanFilter(const KalmanModel& model) {
  const KalmanModel m = checked(model, "KalmanFilter");
  const Eigen::Index n = m.a.rows(), nu = m.b.cols(), ny = m.c.rows();
  if ((Nx != Eigen::Dynamic && Nx != n) || (Nu != Eigen::Dynamic && Nu != nu) ||
      (Ny != Eigen::Dynamic && Ny != ny)) {
    throw std::invalid_argument("KalmanFilter: the model's sizes (" + std::to_string(n) +
                                " states, " + std::to_string(nu) + " inputs, " +
                                std::to_string(ny) +
                                " outputs) differ from the template's fixed sizes");
  }
  a_ = m.a;
  b_ = m.b;
  c_ = m.c;
  q_ = m.q;
  r_ = m.r;
  x_ = StateVector::Zero(n);
  x_tmp_ = StateVector::Zero(n);
  p_ = StateMatrix::Zero(n, n);
  work_nn_ = StateMatrix::Zero(n, n);
  i_kc_ = StateMatrix::Zero(n, n);
  cp_ = OutputMatrix::Zero(ny, n);
  kt_ = OutputMatrix::Zero(ny, n);
  k_ = GainMatrix::Zero(n, ny);
  kr_ = GainMatrix::Zero(n, ny);
  s_ = OutputCovariance::Zero(ny, ny);
  e_ = OutputVector::Zero(ny);
  llt_.compute(r_);  // sizes the factor's storage once (R is positive definite)
}

template <int Nx, int Nu, int Ny>
void KalmanFilter<Nx, Nu, Ny>::symmetrise() noexcept {
  work_nn_ = 0.5 * (p_ + p_.transpose());
  p_ = work_nn_;
}

template <int Nx, int Nu, int Ny>
void KalmanFilter<Nx, Nu, Ny>::propagate_covariance() noexcept {
  work_nn_.noalias() = a_ * p_;
  p_.noalias() = work_nn_ * a_.transpose();
  p_ += q_;
  symmetrise();
}

template <int Nx, int Nu, int Ny>
template <class U>
bool KalmanFilter<Nx, Nu, Ny>::predict(const Eigen::MatrixBase<U>& u) noexcept {
  if (!u.allFinite()) return false;
  x_tmp_.noalias() = a_ * x_;
  x_tmp_.noalias() += b_ * u;
  x_ = x_tmp_;
  propagate_covariance();
  return true;
}

template <int Nx, int Nu, int Ny>
void KalmanFilter<Nx, Nu, Ny>::predict() noexcept {
  x_tmp_.noalias() = a_ * x_;
  x_ = x_tmp_;
  propagate_covariance();
}

template <int Nx, int Nu, int Ny>
template <class Y>
bool KalmanFilter<Nx, Nu, Ny>::update(const Eigen::MatrixBase<Y>& y) noexcept {
  if (!y.allFinite()) return false;
  e_ = y;
  e_.noalias() -= c_ * x_;
  cp_.noalias() = c_ * p_;
  s_.noalias() = cp_ * c_.transpose();
  s_ += r_;
  llt_.compute(s_);
  if (llt_.info() != Eigen::Success) return false;
  kt_ = cp_;
  llt_.solveInPlace(kt_);  // Kᵀ = S⁻¹ C P (P symmetric)
  k_ = kt_.transpose();
  x_.noalias() += k_ * e_;
  i_kc_.noalias() = -k_ * c_;
  i_kc_.diagonal().array() += 1.0;
  work_nn_.noalias() = i_kc_ * p_;
  p_.noalias() = work_nn_ * i_kc_.transpose();
  kr_.noalias() = k_ * r_;
  p_.noalias() += kr_ * k_.transpose();
  symmetrise();
  return true;
}

}  // namespace servoflow::estimation
