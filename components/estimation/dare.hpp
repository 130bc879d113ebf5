#pragma once

#include <Eigen/Core>

#include <string>

namespace servoflow::estimation {

struct DareOptions {
  int max_iterations = 64;  // doublings: iteration k has summed 2^k Riccati steps
  double tolerance = 1e-14;  // relative change of X between doublings that counts as converged
};

struct DareResult {
  Eigen::MatrixXd x;         // the stabilising solution (valid when converged)
  Eigen::MatrixXd gain;      // (R + Bᵀ X B)⁻¹ Bᵀ X A: u = −gain·x, A − B·gain stable
  bool converged = false;
  int iterations = 0;
  // ‖AᵀXA − X − AᵀXB(R + BᵀXB)⁻¹BᵀXA + Q‖_F / (‖AᵀXA‖_F + ‖X‖_F + ‖Q‖_F)
  double relative_residual = 0.0;
  double spectral_radius = 0.0;  // of A − B·gain, < 1 when converged
  std::string message;           // why it did not converge (empty when it did)
};

// The discrete algebraic Riccati equation in control form,
//   X = Aᵀ X A − Aᵀ X B (R + Bᵀ X B)⁻¹ Bᵀ X A + Q,
// (the Kalman filter's prior covariance solves it with A → Aᵀ, B → Cᵀ), by the
// structure-preserving doubling algorithm (Chu, Fan & Lin 2005): with G = B R⁻¹ Bᵀ,
//   A' = A (I + G H)⁻¹ A,  G' = G + A (I + G H)⁻¹ G Aᵀ,  H' = H + Aᵀ H (I + G H)⁻¹ A,
// starting from H = Q. H after k doublings is the Riccati recursion after 2^k − 1 steps from
// X = Q, so it converges quadratically to the stabilising solution whenever (A, B) is
// stabilisable and (A, Q^½) detectable. Non-convergence (iteration limit, a singular I + GH, a
// non-finite iterate or a solution that is not stabilising) is reported in the result, not
// thrown. Allocates. Throws std::invalid_argument on inconsistent sizes, non-finite entries,
// Q not symmetric or R not symmetric positive definite.
DareResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r, const DareOptions& options = {});

// The steady-state Kalman filter of x⁺ = A x + w, y = C x + v, cov(w) = Q, cov(v) = R.
struct SteadyStateKalman {
  Eigen::MatrixXd prior_covariance;       // P: covariance of x_k − x̂_{k|k−1} (the DARE solution)
  Eigen::MatrixXd posterior_covariance;   // (I − K C) P: covariance of x_k − x̂_{k|k}
  Eigen::MatrixXd gain;                   // K = P Cᵀ S⁻¹ (measurement update x̂ += K·innovation)
  Eigen::MatrixXd innovation_covariance;  // S = C P Cᵀ + R
  int iterations = 0;
  double relative_residual = 0.0;
};

// solve_dare(Aᵀ, Cᵀ, Q, R) and the gains from it. Design-time: allocates; throws
// std::invalid_argument as solve_dare() does and when it does not converge (with its message:
// typically (A, C) not detectable or (A, Q^½) not stabilisable).
SteadyStateKalman steady_state_kalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                      const Eigen::MatrixXd& q, const Eigen::MatrixXd& r);

}  // namespace servoflow::estimation
