#include <pwm_map/table_fit.hpp>

#include <Eigen/Core>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace servoflow::pwm_map {
namespace {

double r_squared(double ss_res, double ss_tot) {
  if (ss_tot <= 0.0) return ss_res <= 0.0 ? 1.0 : 0.0;
  return 1.0 - ss_res / ss_tot;
}

}  // namespace

TableFitResult fit_pwm_equation(const std::vector<LoadSweep>& sweeps, const TableFitOptions& options) {
  const int deg = options.speed_degree;
  if (deg < 1 || deg > 3) throw std::invalid_argument("fit_pwm_equation: speed_degree must be 1, 2 or 3");
  const int loads = static_cast<int>(sweeps.size());
  if (loads < 2) throw std::invalid_argument("fit_pwm_equation: need sweeps at two or more loads to separate a and b");
  std::size_t points = 0;
  bool any_pos = false, any_neg = false;
  double max_speed = 0.0;
  for (const auto& s : sweeps) {
    if (!std::isfinite(s.torque)) throw std::invalid_argument("fit_pwm_equation: non-finite torque");
    if (s.samples.empty()) throw std::invalid_argument("fit_pwm_equation: empty sweep");
    for (const auto& p : s.samples) {
      if (!std::isfinite(p.speed_rpm) || !std::isfinite(p.pwm_percent))
        throw std::invalid_argument("fit_pwm_equation: non-finite sample");
      any_pos |= p.speed_rpm > 0.0;
      any_neg |= p.speed_rpm < 0.0;
      max_speed = std::max(max_speed, std::abs(p.speed_rpm));
    }
    points += s.samples.size();
  }
  if (any_pos && any_neg)
    throw std::invalid_argument("fit_pwm_equation: sweep mixes positive and negative speeds; fit each direction alone");
  for (int j = 0; j < loads; ++j)
    for (int k = j + 1; k < loads; ++k)
      if (sweeps[j].torque == sweeps[k].torque)
        throw std::invalid_argument("fit_pwm_equation: two sweeps have the same torque " + std::to_string(sweeps[j].torque));
  const int cols = deg + loads;
  if (points < static_cast<std::size_t>(cols) || !(max_speed > 0.0))
    throw std::invalid_argument("fit_pwm_equation: " + std::to_string(points) + " points for " + std::to_string(cols) +
                                " unknowns");

  // Speeds are scaled to [0, 1] so that n, n^2 and n^3 (up to 1.25e5 at 50 rpm) have comparable
  // columns; without it the normal equations would lose ~10 digits.
  const double scale = max_speed;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(points), cols);
  Eigen::VectorXd y(static_cast<Eigen::Index>(points));
  Eigen::Index row = 0;
  for (int j = 0; j < loads; ++j)
    for (const auto& p : sweeps[j].samples) {
      const double n = std::abs(p.speed_rpm) / scale;
      double nk = 1.0;
      for (int k = 0; k < deg; ++k) {
        nk *= n;
        a(row, k) = nk;
      }
      a(row, deg + j) = 1.0;
      y[row] = p.pwm_percent;
      ++row;
    }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  if (qr.rank() < cols)
    throw std::invalid_argument("fit_pwm_equation: samples do not determine the polynomial (need at least " +
                                std::to_string(deg + 1) + " distinct speeds overall)");
  const Eigen::VectorXd x = qr.solve(y);

  TableFitResult out;
  double* speed_coef[3] = {&out.equation.f, &out.equation.e, &out.equation.d};
  double unscale = 1.0;
  for (int k = 0; k < deg; ++k) {
    unscale /= scale;
    *speed_coef[k] = x[k] * unscale;
  }
  // Eq. (15): c = a tau + b through the per-load intercepts (exact for two loads, Eqs. 16-17).
  Eigen::MatrixXd line(loads, 2);
  Eigen::VectorXd c(loads);
  for (int j = 0; j < loads; ++j) {
    line(j, 0) = sweeps[j].torque;
    line(j, 1) = 1.0;
    c[j] = x[deg + j];
  }
  const Eigen::Vector2d ab = line.colPivHouseholderQr().solve(c);
  out.equation.a = ab[0];
  out.equation.b = ab[1];
  out.intercept_max_residual = (line * ab - c).cwiseAbs().maxCoeff();

  double ss_res = 0.0, mean = y.mean();
  const double ss_tot = (y.array() - mean).square().sum();
  for (int j = 0; j < loads; ++j) {
    LoadFitQuality q;
    q.torque = sweeps[j].torque;
    q.count = sweeps[j].samples.size();
    q.intercept = c[j];
    double lm = 0.0;
    for (const auto& p : sweeps[j].samples) lm += p.pwm_percent;
    lm /= static_cast<double>(q.count);
    double l_res = 0.0, l_tot = 0.0;
    for (const auto& p : sweeps[j].samples) {
      const double r = p.pwm_percent - out.equation(std::abs(p.speed_rpm), q.torque);
      l_res += r * r;
      l_tot += (p.pwm_percent - lm) * (p.pwm_percent - lm);
      q.max_abs_residual = std::max(q.max_abs_residual, std::abs(r));
    }
    q.r_squared = r_squared(l_res, l_tot);
    ss_res += l_res;
    out.max_abs_residual = std::max(out.max_abs_residual, q.max_abs_residual);
    out.per_load.push_back(q);
  }
  out.r_squared = r_squared(ss_res, ss_tot);
  out.rms_residual = std::sqrt(ss_res / static_cast<double>(points));
  return out;
}

}  // namespace servoflow::pwm_map
