#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace servoflow::control {

// Solves the continuous Lyapunov equation Fᵀ X + X F + C = 0 for a stable real F by
// Bartels–Stewart on the complex Schur form F = U T Uᴴ: with Y = Uᴴ X U the equation becomes
// Tᴴ Y + Y T = -Uᴴ C U, which is triangular and solved entry by entry. Needs
// λ_i(F) + conj(λ_j(F)) != 0 for all i, j (true when F is stable). Allocates; throws
// std::invalid_argument on size mismatch or a (near-)singular equation.
inline Eigen::MatrixXd solve_continuous_lyapunov(const Eigen::MatrixXd& f, const Eigen::MatrixXd& c) {
  const Eigen::Index n = f.rows();
  if (f.cols() != n || c.rows() != n || c.cols() != n) {
    throw std::invalid_argument("solve_continuous_lyapunov: F and C must be square and of equal size");
  }
  using Complex = std::complex<double>;
  const Eigen::ComplexSchur<Eigen::MatrixXd> schur(f);
  if (schur.info() != Eigen::Success) {
    throw std::invalid_argument("solve_continuous_lyapunov: Schur decomposition did not converge");
  }
  const Eigen::MatrixXcd& t = schur.matrixT();
  const Eigen::MatrixXcd& u = schur.matrixU();
  const Eigen::MatrixXcd ct = u.adjoint() * c.cast<Complex>() * u;
  Eigen::MatrixXcd y(n, n);
  const double scale = t.cwiseAbs().maxCoeff() + 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) {
      Complex rhs = -ct(i, j);
      for (Eigen::Index k = 0; k < i; ++k) rhs -= std::conj(t(k, i)) * y(k, j);
      for (Eigen::Index k = 0; k < j; ++k) rhs -= y(i, k) * t(k, j);
      const Complex den = std::conj(t(i, i)) + t(j, j);
      if (std::abs(den) < 1e-14 * scale) {
        throw std::invalid_argument(
            "solve_continuous_lyapunov: F has eigenvalues λ_i, λ_j with λ_i + conj(λ_j) = 0 "
            "(F not stable); the equation has no unique solution");
      }
      y(i, j) = rhs / den;
    }
  }
  const Eigen::MatrixXd x = (u * y * u.adjoint()).real();
  return 0.5 * (x + x.transpose());
}

// Result of a continuous-time LQR design.
struct LqrResult {
  Eigen::MatrixXd k;            // m x n gain, u = -k x
  Eigen::MatrixXd p;            // n x n stabilising Riccati solution, symmetric positive (semi)definite
  Eigen::VectorXcd poles;       // eig(A - B k)
  double relative_residual = 0;  // |AᵀP + PA - PBR⁻¹BᵀP + Q|_F / (|AᵀP| + |PA| + |PBR⁻¹BᵀP| + |Q|)
  int sign_iterations = 0;      // Newton iterations of the matrix sign function
  int newton_kleinman_steps = 0;
};

// Continuous-time LQR, Eq. (4)-(5) generalised to B (n x m), Q (n x n, symmetric >= 0),
// R (m x m, symmetric > 0): k = R⁻¹ Bᵀ P where P is the stabilising solution of
//   Aᵀ P + P A - P B R⁻¹ Bᵀ P + Q = 0.
// Method: the matrix sign function of the Hamiltonian H = [A, -BR⁻¹Bᵀ; -Q, -Aᵀ] (Newton
// iteration with determinant scaling, Roberts 1971 / Byers 1987) gives the stable invariant
// subspace as the null space of sign(H) + I, from which [W12; W22 + I] P = -[W11 + I; W21] is
// solved in the least-squares sense. This needs no eigenvalue reordering (which Eigen lacks) and
// converges whenever H has no imaginary-axis eigenvalues, i.e. (A, B) stabilisable and (Q, A)
// detectable. The result is then polished by Newton–Kleinman steps (each one a Lyapunov solve
// with the current stabilising gain), which converge quadratically and drive the Riccati residual
// to rounding level. Design-time: allocates; throws std::invalid_argument on bad sizes, R not
// positive definite, Q not symmetric, or when no stabilising solution is found.
inline LqrResult lqr(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                     const Eigen::MatrixXd& r) {
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  if (n == 0 || a.cols() != n) throw std::invalid_argument("lqr: A must be square and non-empty");
  if (b.rows() != n || m == 0) {
    throw std::invalid_argument("lqr: B must have " + std::to_string(n) + " rows and >= 1 column");
  }
  if (q.rows() != n || q.cols() != n) throw std::invalid_argument("lqr: Q must be n x n");
  if (r.rows() != m || r.cols() != m) throw std::invalid_argument("lqr: R must be m x m");
  if ((q - q.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + q.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument("lqr: Q must be symmetric");
  }
  const Eigen::MatrixXd r_sym = 0.5 * (r + r.transpose());
  const Eigen::LLT<Eigen::MatrixXd> r_llt(r_sym);
  if (r_llt.info() != Eigen::Success ||
      (r - r.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + r.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument("lqr: R must be symmetric positive definite");
  }
  const Eigen::MatrixXd s = b * r_llt.solve(b.transpose());  // B R⁻¹ Bᵀ

  LqrResult result;
  const Eigen::Index n2 = 2 * n;
  Eigen::MatrixXd z(n2, n2);
  z << a, -s, -q, -a.transpose();
  bool converged = false;
  for (int it = 0; it < 100; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(z);
    // log|det Z| from the LU diagonal, so the scaling neither overflows nor underflows.
    double log_det = 0.0;
    for (Eigen::Index i = 0; i < n2; ++i) {
      const double d = std::abs(lu.matrixLU()(i, i));
      if (!(d > 0.0) || !std::isfinite(d)) {
        throw std::invalid_argument(
            "lqr: the Hamiltonian has an eigenvalue on the imaginary axis (is (A, B) "
            "stabilisable and (Q, A) detectable?)");
      }
      log_det += std::log(d);
    }
    const double c = std::exp(log_det / static_cast<double>(n2));
    const Eigen::MatrixXd z_next = 0.5 * (z / c + c * lu.inverse());
    const double change = (z_next - z).lpNorm<1>();
    z = z_next;
    result.sign_iterations = it + 1;
    if (change <= 1e-13 * z.lpNorm<1>()) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    throw std::invalid_argument(
        "lqr: the sign-function iteration did not converge; the Hamiltonian has eigenvalues on or "
        "near the imaginary axis (is (A, B) stabilisable and (Q, A) detectable?)");
  }
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd lhs(n2, n);
  Eigen::MatrixXd rhs(n2, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + eye;
  rhs << -(z.topLeftCorner(n, n) + eye), -z.bottomLeftCorner(n, n);
  Eigen::MatrixXd p = lhs.colPivHouseholderQr().solve(rhs);
  p = (0.5 * (p + p.transpose())).eval();  // eval: transpose aliases p

  auto residual_of = [&](const Eigen::MatrixXd& pp) {
    const Eigen::MatrixXd atp = a.transpose() * pp;
    const Eigen::MatrixXd psp = pp * s * pp;
    const double num = (atp + atp.transpose() - psp + q).norm();
    const double den = 2.0 * atp.norm() + psp.norm() + q.norm();
    return den > 0.0 ? num / den : num;
  };
  auto is_stable = [](const Eigen::MatrixXd& f) {
    return Eigen::EigenSolver<Eigen::MatrixXd>(f, false).eigenvalues().real().maxCoeff() < 0.0;
  };

  double residual = residual_of(p);
  for (int it = 0; it < 20; ++it) {
    const Eigen::MatrixXd k = r_llt.solve(b.transpose() * p);
    const Eigen::MatrixXd f = a - b * k;
    if (!is_stable(f)) break;  // the sign-function P is not stabilising: reported below
    const Eigen::MatrixXd p_next =
        solve_continuous_lyapunov(f, q + k.transpose() * r_sym * k);
    const double residual_next = residual_of(p_next);
    if (!(residual_next < residual)) break;  // at rounding level: further steps only add noise
    p = p_next;
    residual = residual_next;
    result.newton_kleinman_steps = it + 1;
  }

  result.p = p;
  result.k = r_llt.solve(b.transpose() * p);
  result.poles = Eigen::EigenSolver<Eigen::MatrixXd>(a - b * result.k, false).eigenvalues();
  result.relative_residual = residual;
  if (!(result.poles.real().maxCoeff() < 0.0) || !std::isfinite(residual) || residual > 1e-6) {
    throw std::invalid_argument(
        "lqr: no stabilising Riccati solution found (relative residual " +
        std::to_string(residual) + "); check that (A, B) is stabilisable and (Q, A) detectable");
  }
  return result;
}

}  // namespace servoflow::control
