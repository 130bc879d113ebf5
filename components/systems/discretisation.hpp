#pragma once

#include <Eigen/Core>

#include <systems/state_space.hpp>

namespace servoflow::systems {

// Exact discretisation of a continuous model for an input held constant over each period T [s]
// (zero-order hold): with exp([A B; 0 0]·T) = [Ad Bd; 0 I] (Van Loan 1978),
//   Ad = e^{AT},  Bd = ∫₀^T e^{Aτ} dτ B,  Cd = C,  Dd = D,
// computed as one matrix exponential (Eigen's scaling-and-squaring Padé approximant, Higham
// 2005), so a singular A (integrators) needs no special case. The samples of the discrete model
// equal those of the continuous one driven by the held input, to rounding. Allocates; throws
// std::invalid_argument on bad sizes or a non-positive or non-finite T.
StateSpaceModel discretise_zoh(const StateSpaceModel& continuous, double sample_period);

// Tustin (bilinear) discretisation, s = K (z − 1)/(z + 1) with K = 2/T, or prewarped so the
// response at prewarp_hz is exact (K as filters::tustin_constant). In the balanced form
//   Ad = (KI + A)(KI − A)⁻¹,  Bd = √(2K) (KI − A)⁻¹ B,  Cd = √(2K) C (KI − A)⁻¹,
//   Dd = D + C (KI − A)⁻¹ B,
// Hd(z) = H(K (z − 1)/(z + 1)) exactly. Unlike ZOH it gives Dd ≠ 0 (direct feedthrough) even
// for a strictly proper H. Allocates; throws std::invalid_argument on bad sizes, a bad T or
// prewarp frequency, or when K is an eigenvalue of A.
StateSpaceModel discretise_tustin(const StateSpaceModel& continuous, double sample_period,
                                  double prewarp_hz = 0.0);

// Van Loan's discretisation of continuous white process noise with spectral density Qc
// (n x n, symmetric >= 0, [unit²·s] of the state derivative) for the model ẋ = A x + w:
//   Qd = ∫₀^T e^{Aτ} Qc e^{Aᵀτ} dτ,
// from exp([−A Qc; 0 Aᵀ]·T) = [· G12; 0 G22]: Ad = G22ᵀ, Qd = Ad G12 (then symmetrised).
// Allocates; throws std::invalid_argument on bad sizes, a non-symmetric Qc or a bad T.
Eigen::MatrixXd discretise_process_noise(const Eigen::MatrixXd& a, const Eigen::MatrixXd& qc,
                                         double sample_period);

}  // namespace servoflow::systems
