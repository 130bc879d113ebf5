#include <identification/multisine_response.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace servoflow::identification {
namespace {

constexpr double kPi = 3.14159265358979323846;
using Complex = std::complex<double>;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("estimate_multisine_response: " + what);
}

// Bin m of one period starting at `first`, with the twiddle angle reduced exactly (m·n mod N)
// so long periods lose no accuracy.
Complex dft_bin(const std::vector<double>& x, std::size_t first, int n, int m) {
  Complex sum = 0.0;
  long index = 0;  // m·i mod N
  for (int i = 0; i < n; ++i) {
    const double angle = -2.0 * kPi * static_cast<double>(index) / n;
    sum += x[first + static_cast<std::size_t>(i)] * Complex(std::cos(angle), std::sin(angle));
    index += m;
    if (index >= n) index -= n;
  }
  return sum;
}

int bin_of(double f, const MultisineResponseConfig& c) {
  const double exact = f * c.period_samples * c.sample_period;
  const double m = std::round(exact);
  require(std::isfinite(f) && std::abs(exact - m) <= 1e-6,
          "line " + std::to_string(f) + " Hz is not on a DFT bin of the period (f·N·T = " +
              std::to_string(exact) + "; use f = m/(N·T))");
  require(m >= 1 && m < c.period_samples / 2.0,
          "line " + std::to_string(f) + " Hz is bin " + std::to_string(m) + ", outside 1.." +
              std::to_string((c.period_samples - 1) / 2) + " (DC and Nyquist are not lines)");
  return static_cast<int>(m);
}

// u_scale: N times the input's rms, the size of the bin of a line holding all of its power.
LineEstimate estimate_line(const std::vector<double>& u, const std::vector<double>& y,
                           const MultisineResponseConfig& c, int periods, double u_scale,
                           double f) {
  LineEstimate e;
  e.frequency_hz = f;
  e.bin = bin_of(f, c);
  const int n = c.period_samples;
  std::vector<Complex> us(static_cast<std::size_t>(periods)), ys(us.size());
  Complex u_mean = 0.0, y_mean = 0.0, cross = 0.0;
  double uu = 0.0, yy = 0.0;
  for (int p = 0; p < periods; ++p) {
    const std::size_t first = static_cast<std::size_t>(c.skip_periods + p) * n;
    us[p] = dft_bin(u, first, n, e.bin);
    ys[p] = dft_bin(y, first, n, e.bin);
    u_mean += us[p] / double(periods);
    y_mean += ys[p] / double(periods);
    cross += ys[p] * std::conj(us[p]);
    uu += std::norm(us[p]);
    yy += std::norm(ys[p]);
  }
  require(std::abs(u_mean) > 1e-9 * u_scale,
          "the input has no energy at " + std::to_string(f) + " Hz (not one of its lines?)");
  e.response = y_mean / u_mean;
  e.input_spectrum = u_mean / (0.5 * n);
  e.coherence = yy > 0.0 ? std::norm(cross) / (uu * yy) : 1.0;
  if (periods < 2) {
    e.standard_error = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  double var_u = 0.0, var_y = 0.0;
  Complex cov_yu = 0.0;
  for (int p = 0; p < periods; ++p) {
    var_u += std::norm(us[p] - u_mean) / (periods - 1);
    var_y += std::norm(ys[p] - y_mean) / (periods - 1);
    cov_yu += (ys[p] - y_mean) * std::conj(us[p] - u_mean) / double(periods - 1);
  }
  const double h2 = std::norm(e.response);
  const double var_h =
      (var_y - 2.0 * std::real(std::conj(e.response) * cov_yu) + h2 * var_u) / periods;
  e.standard_error = std::sqrt(std::max(var_h, 0.0)) / std::abs(u_mean);
  return e;
}

}  // namespace

std::vector<LineEstimate> estimate_multisine_response(const std::vector<double>& u,
                                                      const std::vector<double>& y,
                                                      const MultisineResponseConfig& config) {
  require(std::isfinite(config.sample_period) && config.sample_period > 0.0,
          "sample_period must be finite and > 0 s");
  require(config.period_samples >= 4, "period_samples must be >= 4");
  require(config.skip_periods >= 0, "skip_periods must be >= 0");
  require(u.size() == y.size(), "u has " + std::to_string(u.size()) + " samples, y " +
                                    std::to_string(y.size()));
  require(!config.line_frequencies_hz.empty(), "no line frequencies given");
  const long total = static_cast<long>(u.size()) / config.period_samples;
  const long periods = total - config.skip_periods;
  require(periods >= 1, std::to_string(u.size()) + " samples hold " + std::to_string(total) +
                            " whole periods of " + std::to_string(config.period_samples) +
                            ", none left after skipping " + std::to_string(config.skip_periods));
  for (std::size_t i = 0; i < u.size(); ++i) {
    require(std::isfinite(u[i]) && std::isfinite(y[i]),
            "sample " + std::to_string(i) + " is not finite");
  }
  const std::size_t first = static_cast<std::size_t>(config.skip_periods) * config.period_samples;
  const std::size_t used = static_cast<std::size_t>(periods) * config.period_samples;
  double power = 0.0;
  for (std::size_t i = first; i < first + used; ++i) power += u[i] * u[i] / double(used);
  const double u_scale = config.period_samples * std::sqrt(power);
  std::vector<LineEstimate> out;
  out.reserve(config.line_frequencies_hz.size());
  for (double f : config.line_frequencies_hz) {
    out.push_back(estimate_line(u, y, config, static_cast<int>(periods), u_scale, f));
  }
  return out;
}

std::vector<double> line_frequencies(double sample_period, int period_samples,
                                     const std::vector<int>& bins) {
  if (!(sample_period > 0.0) || period_samples < 4) {
    throw std::invalid_argument("line_frequencies: needs sample_period > 0 and N >= 4");
  }
  std::vector<double> f;
  f.reserve(bins.size());
  for (int m : bins) f.push_back(m / (period_samples * sample_period));
  return f;
}

}  // namespace servoflow::identification
