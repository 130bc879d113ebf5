#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

namespace servoflow::control {

// Single-input pole placement by Ackermann's formula:
//   kᵀ = e_nᵀ 𝒞⁻¹ φ(A),   𝒞 = [b, A b, ..., A^(n-1) b],   φ(s) = Π (s - p_i),
// so that eig(A - b kᵀ) = {p_i}. Complex poles must come in conjugate pairs (then φ is real).
// Ackermann is exact in exact arithmetic and well behaved for the small, well-scaled systems of
// this project (n <= ~6); for large or badly scaled systems a Schur-based method is preferable.
// A design-time function: it allocates and throws std::invalid_argument when the sizes disagree,
// the poles are not closed under conjugation, or (A, b) is not controllable (the smallest
// singular value of 𝒞 below rank_tolerance × the largest).
inline Eigen::VectorXd place_poles(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                   const std::vector<std::complex<double>>& poles,
                                   double rank_tolerance = 1e-10) {
  const Eigen::Index n = a.rows();
  if (n == 0 || a.cols() != n) {
    throw std::invalid_argument("place_poles: A must be square and non-empty, got " +
                                std::to_string(a.rows()) + "x" + std::to_string(a.cols()));
  }
  if (b.size() != n) {
    throw std::invalid_argument("place_poles: b has " + std::to_string(b.size()) +
                                " entries, A is " + std::to_string(n) + "x" + std::to_string(n));
  }
  if (static_cast<Eigen::Index>(poles.size()) != n) {
    throw std::invalid_argument("place_poles: " + std::to_string(poles.size()) +
                                " poles given for a system of order " + std::to_string(n));
  }

  // φ(s) = s^n + c[n-1] s^(n-1) + ... + c[0], built in complex arithmetic.
  std::vector<std::complex<double>> c(static_cast<size_t>(n) + 1, 0.0);
  c[0] = 1.0;  // running polynomial, lowest degree first; starts as the constant 1
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::complex<double> p = poles[static_cast<size_t>(i)];
    if (!std::isfinite(p.real()) || !std::isfinite(p.imag())) {
      throw std::invalid_argument("place_poles: pole " + std::to_string(i) + " is not finite");
    }
    for (Eigen::Index j = i + 1; j > 0; --j) {
      c[static_cast<size_t>(j)] = c[static_cast<size_t>(j - 1)] - p * c[static_cast<size_t>(j)];
    }
    c[0] = -p * c[0];
  }
  Eigen::VectorXd coeff(n + 1);
  for (Eigen::Index j = 0; j <= n; ++j) {
    const std::complex<double> cj = c[static_cast<size_t>(j)];
    if (std::abs(cj.imag()) > 1e-9 * (1.0 + std::abs(cj))) {
      throw std::invalid_argument(
          "place_poles: the poles must be real or come in complex-conjugate pairs (the "
          "closed-loop characteristic polynomial would have complex coefficients)");
    }
    coeff(j) = cj.real();
  }

  Eigen::MatrixXd ctrb(n, n);
  ctrb.col(0) = b;
  for (Eigen::Index j = 1; j < n; ++j) ctrb.col(j) = a * ctrb.col(j - 1);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(ctrb);
  const Eigen::VectorXd sv = svd.singularValues();
  if (!(sv(n - 1) > rank_tolerance * sv(0))) {
    throw std::invalid_argument(
        "place_poles: (A, b) is not controllable: the controllability matrix [b, Ab, ...] has "
        "singular values down to " + std::to_string(sv(n - 1)) + " against a largest of " +
        std::to_string(sv(0)) + "; no state feedback can move every pole");
  }

  // φ(A) by Horner: ((A + c[n-1] I) A + c[n-2] I) A + ...
  Eigen::MatrixXd phi = Eigen::MatrixXd::Identity(n, n);
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    phi = phi * a;
    phi.diagonal().array() += coeff(j);
  }

  // yᵀ = e_nᵀ 𝒞⁻¹  <=>  𝒞ᵀ y = e_n.
  const Eigen::VectorXd y =
      ctrb.transpose().fullPivLu().solve(Eigen::VectorXd::Unit(n, n - 1));
  return phi.transpose() * y;
}

}  // namespace servoflow::control
