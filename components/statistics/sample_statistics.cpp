#include <statistics/sample_statistics.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace servoflow::statistics {

double quantile_of_sorted(const std::vector<double>& x, double p) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  const double h = static_cast<double>(x.size() - 1) * std::clamp(p, 0.0, 1.0);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= x.size()) return x.back();
  return x[i] + (h - static_cast<double>(i)) * (x[i + 1] - x[i]);
}

SampleSummary summarise(std::vector<double> values) {
  SampleSummary s;
  s.n = values.size();
  if (values.empty()) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.mean = s.std = s.p5 = s.p25 = s.p50 = s.p75 = s.p95 = s.min = s.max = nan;
    return s;
  }
  std::sort(values.begin(), values.end());
  const double n = static_cast<double>(values.size());
  // Kahan sums: the order of the values (sorted) is fixed, so the result is too.
  double sum = 0, c = 0;
  for (double v : values) {
    const double y = v - c, t = sum + y;
    c = (t - sum) - y;
    sum = t;
  }
  s.mean = sum / n;
  double ss = 0, cs = 0;
  for (double v : values) {
    const double d = v - s.mean, y = d * d - cs, t = ss + y;
    cs = (t - ss) - y;
    ss = t;
  }
  s.std = values.size() > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
  s.min = values.front();
  s.max = values.back();
  s.p5 = quantile_of_sorted(values, 0.05);
  s.p25 = quantile_of_sorted(values, 0.25);
  s.p50 = quantile_of_sorted(values, 0.50);
  s.p75 = quantile_of_sorted(values, 0.75);
  s.p95 = quantile_of_sorted(values, 0.95);
  return s;
}

}  // namespace servoflow::statistics
