#pragma once

#include <cstddef>
#include <vector>

namespace servoflow::statistics {

// The p-quantile (0 <= p <= 1) of sorted values by linear interpolation between order statistics:
// h = (n - 1) p, x[floor h] + (h - floor h)(x[floor h + 1] - x[floor h]) (Hyndman and Fan's
// definition 7, numpy's and R's default). p = 0 is the minimum, p = 1 the maximum. NaN when empty.
double quantile_of_sorted(const std::vector<double>& sorted, double p);

// The distribution of one result over the samples of a study.
struct SampleSummary {
  std::size_t n = 0;  // values taken into account
  double mean = 0, std = 0;  // std: the sample standard deviation (n - 1); 0 for one value
  double p5 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0;
  double min = 0, max = 0;
};

// Summary of finite values (the caller counts NaN and failed samples apart). Every field is NaN
// when there is no value. Mean and variance by compensated two-pass sums, so a constant sample
// has std exactly 0.
SampleSummary summarise(std::vector<double> values);

}  // namespace servoflow::statistics
