// Sample statistics of study results against hand-computed values and numpy's definition.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <statistics/sample_statistics.hpp>

namespace {

using namespace servoflow::statistics;

TEST(Quantile, LinearBetweenOrderStatistics) {
  const std::vector<double> x = {1, 2, 3, 4, 10};
  EXPECT_DOUBLE_EQ(quantile_of_sorted(x, 0.0), 1);
  EXPECT_DOUBLE_EQ(quantile_of_sorted(x, 1.0), 10);
  EXPECT_DOUBLE_EQ(quantile_of_sorted(x, 0.5), 3);
  // numpy.percentile([1, 2, 3, 4, 10], [5, 95]) = [1.2, 8.8]: h = 4 p.
  EXPECT_NEAR(quantile_of_sorted(x, 0.05), 1.2, 1e-15);
  EXPECT_NEAR(quantile_of_sorted(x, 0.95), 8.8, 1e-14);
  EXPECT_DOUBLE_EQ(quantile_of_sorted({5.0}, 0.3), 5.0);
  EXPECT_TRUE(std::isnan(quantile_of_sorted({}, 0.5)));
}

TEST(Summarise, MomentsAndQuantiles) {
  const SampleSummary s = summarise({4, 1, 3, 2, 10});  // any order
  EXPECT_EQ(s.n, 5u);
  EXPECT_DOUBLE_EQ(s.mean, 4.0);
  EXPECT_DOUBLE_EQ(s.std, std::sqrt((9 + 4 + 1 + 0 + 36) / 4.0));
  EXPECT_DOUBLE_EQ(s.min, 1);
  EXPECT_DOUBLE_EQ(s.max, 10);
  EXPECT_DOUBLE_EQ(s.p25, 2);
  EXPECT_DOUBLE_EQ(s.p50, 3);
  EXPECT_DOUBLE_EQ(s.p75, 4);
  EXPECT_NEAR(s.p95, 8.8, 1e-14);
}

TEST(Summarise, OneValueAndNone) {
  const SampleSummary one = summarise({0.25});
  EXPECT_EQ(one.std, 0.0);
  EXPECT_EQ(one.p5, 0.25);
  EXPECT_EQ(one.p95, 0.25);
  const SampleSummary none = summarise({});
  EXPECT_EQ(none.n, 0u);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.p50));
}

TEST(Summarise, ConstantSampleHasZeroSpreadAndExactMean) {
  const SampleSummary s = summarise(std::vector<double>(1000, 0.1));
  EXPECT_EQ(s.mean, 0.1);
  EXPECT_EQ(s.std, 0.0);
}

TEST(Summarise, LargeOffsetDoesNotCancel) {
  // 1e9 + {1, 2, 3}: a one-pass sum of squares would lose the spread entirely.
  const SampleSummary s = summarise({1e9 + 1, 1e9 + 2, 1e9 + 3});
  EXPECT_DOUBLE_EQ(s.mean, 1e9 + 2);
  EXPECT_DOUBLE_EQ(s.std, 1.0);
}

}  // namespace
