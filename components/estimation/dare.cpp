#include <estimation/dare.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::estimation {
namespace {

std::string size_of(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void expect(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols, const char* who,
            const char* name) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string(who) + ": " + name + " is " + size_of(m) +
                                ", expected " + std::to_string(rows) + "x" +
                                std::to_string(cols));
  }
  if (!m.allFinite()) {
    throw std::invalid_argument(std::string(who) + ": " + name + " has a non-finite entry");
  }
}

bool symmetric(const Eigen::MatrixXd& m) {
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + m.cwiseAbs().maxCoeff());
}

double relative_residual(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b,
                         const Eigen::MatrixXd& q, const Eigen::MatrixXd& x,
                         const Eigen::MatrixXd& gain) {
  const Eigen::MatrixXd atxa = a.transpose() * x * a;
  const Eigen::MatrixXd correction = a.transpose() * x * b * gain;
  const double den = atxa.norm() + x.norm() + q.norm();
  const double num = (atxa - x - correction + q).norm();
  return den > 0.0 ? num / den : num;
}

// The doubling iteration proper; returns false with a message when it breaks down.
bool doubling(const Eigen::MatrixXd& a, const Eigen::MatrixXd& g, const Eigen::MatrixXd& q,
              const DareOptions& options, DareResult& result) {
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(a.rows(), a.rows());
  Eigen::MatrixXd ak = a;
  Eigen::MatrixXd gk = g;
  Eigen::MatrixXd hk = q;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> w(eye + gk * hk);
    if (!(w.rcond() > 1e-14)) {
      result.message = "I + G H became singular at doubling " + std::to_string(it);
      return false;
    }
    const Eigen::MatrixXd w_a = w.solve(ak);  // (I + G H)⁻¹ A_k
    const Eigen::MatrixXd w_g = w.solve(gk);  // (I + G H)⁻¹ G_k
    const Eigen::MatrixXd h_next = hk + ak.transpose() * hk * w_a;
    const Eigen::MatrixXd g_next = gk + ak * w_g * ak.transpose();
    ak = (ak * w_a).eval();
    const double change = (h_next - hk).norm();
    hk = 0.5 * (h_next + h_next.transpose());
    gk = 0.5 * (g_next + g_next.transpose());
    result.iterations = it;
    if (!hk.allFinite() || !ak.allFinite()) {
      result.message = "the iterates diverged (is (A, B) stabilisable and (A, Q^½) detectable?)";
      return false;
    }
    if (change <= options.tolerance * hk.norm()) {
      result.x = hk;
      return true;
    }
  }
  result.message = "no convergence in " + std::to_string(options.max_iterations) +
                   " doublings (is (A, B) stabilisable and (A, Q^½) detectable?)";
  return false;
}

}  // namespace

DareResult solve_dare(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, const Eigen::MatrixXd& q,
                      const Eigen::MatrixXd& r, const DareOptions& options) {
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  if (n == 0 || m == 0) throw std::invalid_argument("solve_dare: A and B must be non-empty");
  expect(a, n, n, "solve_dare", "A");
  expect(b, n, m, "solve_dare", "B");
  expect(q, n, n, "solve_dare", "Q");
  expect(r, m, m, "solve_dare", "R");
  if (!symmetric(q)) throw std::invalid_argument("solve_dare: Q must be symmetric");
  const Eigen::LLT<Eigen::MatrixXd> r_llt(r);
  if (!symmetric(r) || r_llt.info() != Eigen::Success) {
    throw std::invalid_argument("solve_dare: R must be symmetric positive definite");
  }

  DareResult result;
  const Eigen::MatrixXd g = b * r_llt.solve(b.transpose());
  if (!doubling(a, g, q, options, result)) return result;
  const Eigen::MatrixXd btx = b.transpose() * result.x;
  result.gain = (r + btx * b).ldlt().solve(btx * a);
  result.relative_residual = relative_residual(a, b, q, result.x, result.gain);
  const Eigen::MatrixXd closed_loop = a - b * result.gain;
  result.spectral_radius =
      Eigen::EigenSolver<Eigen::MatrixXd>(closed_loop, false).eigenvalues().cwiseAbs().maxCoeff();
  if (!(result.spectral_radius < 1.0)) {
    result.message = "the solution is not stabilising (spectral radius of A − B K is " +
                     std::to_string(result.spectral_radius) + ")";
    return result;
  }
  if (!(result.relative_residual < 1e-8)) {
    result.message = "relative residual " + std::to_string(result.relative_residual) +
                     " too large: the problem is ill-conditioned";
    return result;
  }
  result.converged = true;
  return result;
}

SteadyStateKalman steady_state_kalman(const Eigen::MatrixXd& a, const Eigen::MatrixXd& c,
                                      const Eigen::MatrixXd& q, const Eigen::MatrixXd& r) {
  if (c.cols() != a.rows()) {
    throw std::invalid_argument("steady_state_kalman: C is " + size_of(c) + ", expected " +
                                std::to_string(c.rows()) + "x" + std::to_string(a.rows()));
  }
  const DareResult dare = solve_dare(a.transpose(), c.transpose(), q, r);
  if (!dare.converged) {
    throw std::invalid_argument("steady_state_kalman: the filter Riccati equation has no "
                                "stabilising solution: " + dare.message +
                                " (for the filter: is (A, C) detectable?)");
  }
  SteadyStateKalman k;
  k.prior_covariance = dare.x;
  k.innovation_covariance = c * dare.x * c.transpose() + r;
  k.innovation_covariance = 0.5 * (k.innovation_covariance + k.innovation_covariance.transpose());
  k.gain = k.innovation_covariance.ldlt().solve(c * dare.x).transpose();
  const Eigen::MatrixXd i_kc = Eigen::MatrixXd::Identity(a.rows(), a.rows()) - k.gain * c;
  // Joseph form: symmetric and positive semidefinite by construction.
  const Eigen::MatrixXd post = i_kc * dare.x * i_kc.transpose() + k.gain * r * k.gain.transpose();
  k.posterior_covariance = 0.5 * (post + post.transpose());
  k.iterations = dare.iterations;
  k.relative_residual = dare.relative_residual;
  return k;
}

}  // namespace servoflow::estimation
