#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <functional>

// Header-only: a small Levenberg-Marquardt for offline identification (allocates; not for step()).

namespace servoflow::motor {

struct LeastSquaresOptions {
  int max_iterations = 200;
  double initial_damping = 1e-3;  // lambda, relative to the diagonal of J^T J (Marquardt scaling)
  double cost_tolerance = 1e-14;  // stop when a step lowers the cost by less than this, relatively
  double step_tolerance = 1e-12;  // stop when |dx| < this * (|x| + this)
  double fd_step = 1e-6;          // forward-difference step, relative to max(|x_k|, 1)
};

struct LeastSquaresResult {
  Eigen::VectorXd x;
  double cost = 0.0;  // 0.5 |r(x)|^2
  int iterations = 0;
  bool converged = false;
};

// Minimises 0.5 |r(x)|^2 over unconstrained x by Levenberg-Marquardt with a forward-difference
// Jacobian. Bounds are the caller's business (map bounded parameters through a smooth transform,
// see BoxTransform). Deterministic: same start, same residual function, same result.
inline LeastSquaresResult levenberg_marquardt(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& residual,
                                              Eigen::VectorXd x, const LeastSquaresOptions& o = {}) {
  LeastSquaresResult out;
  Eigen::VectorXd r = residual(x);
  double cost = 0.5 * r.squaredNorm();
  double lambda = o.initial_damping;
  Eigen::MatrixXd jac(r.size(), x.size());
  for (int it = 0; it < o.max_iterations; ++it) {
    out.iterations = it + 1;
    for (Eigen::Index k = 0; k < x.size(); ++k) {
      Eigen::VectorXd xp = x;
      const double h = o.fd_step * std::max(std::abs(x[k]), 1.0);
      xp[k] += h;
      jac.col(k) = (residual(xp) - r) / h;
    }
    const Eigen::MatrixXd jtj = jac.transpose() * jac;
    const Eigen::VectorXd g = jac.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 30 && !improved; ++tries) {
      Eigen::MatrixXd a = jtj;
      for (Eigen::Index k = 0; k < x.size(); ++k) a(k, k) += lambda * std::max(jtj(k, k), 1e-12);
      const Eigen::VectorXd dx = a.ldlt().solve(-g);
      const Eigen::VectorXd xn = x + dx;
      const Eigen::VectorXd rn = residual(xn);
      const double cn = 0.5 * rn.squaredNorm();
      if (std::isfinite(cn) && cn < cost) {
        const double drop = (cost - cn) / std::max(cost, 1e-300);
        const bool small_step = dx.norm() < o.step_tolerance * (x.norm() + o.step_tolerance);
        x = xn;
        r = rn;
        cost = cn;
        lambda = std::max(lambda / 3.0, 1e-12);
        improved = true;
        if (drop < o.cost_tolerance || small_step) {
          out.converged = true;
          out.x = x;
          out.cost = cost;
          return out;
        }
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) {  // no step lowers the cost: a (local) minimum to the damping's resolution
      out.converged = true;
      break;
    }
  }
  out.x = x;
  out.cost = cost;
  return out;
}

// Smooth map between an unconstrained value x and a parameter p in [lo, hi]:
// p = lo + (hi - lo) / (1 + exp(-x)).
struct BoxTransform {
  double lo = 0.0, hi = 1.0;
  double to_param(double x) const { return lo + (hi - lo) / (1.0 + std::exp(-x)); }
  double to_free(double p) const {
    const double s = std::clamp((p - lo) / (hi - lo), 1e-12, 1.0 - 1e-12);
    return std::log(s / (1.0 - s));
  }
};

}  // namespace servoflow::motor
