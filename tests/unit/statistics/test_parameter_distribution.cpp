// Monte Carlo parameter distributions: moments against closed forms within bounds set by the
// sample size, bounds, seeds and the per-sample seeding.

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include <statistics/parameter_distribution.hpp>

namespace {

using servoflow::sources::RandomStream;
using namespace servoflow::statistics;

constexpr int kDraws = 200000;

std::vector<double> draws(const Distribution& d, std::uint64_t seed, int n = kDraws) {
  RandomStream s(seed);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(d.draw(s));
  return x;
}

// The sample mean and variance against the distribution's, each within 5 standard errors: the
// mean's is sqrt(var / n); the variance's sqrt((m4 - var^2) / n), with m4 estimated from the sample.
void expect_moments(const Distribution& d, const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double mean = 0;
  for (double v : x) mean += v / n;
  double var = 0, m4 = 0;
  for (double v : x) {
    var += (v - mean) * (v - mean) / (n - 1);
    m4 += std::pow(v - mean, 4) / n;
  }
  EXPECT_NEAR(mean, d.mean(), 5 * std::sqrt(d.variance() / n));
  EXPECT_NEAR(var, d.variance(), 5 * std::sqrt((m4 - var * var) / n));
}

TEST(Distribution, UniformMomentsAndBounds) {
  const Distribution d = Distribution::uniform(0.8, 1.2);
  EXPECT_STREQ(d.invalid(), "");
  EXPECT_DOUBLE_EQ(d.mean(), 1.0);
  EXPECT_DOUBLE_EQ(d.variance(), 0.16 / 12);
  const auto x = draws(d, 1);
  expect_moments(d, x);
  EXPECT_GE(*std::min_element(x.begin(), x.end()), 0.8);
  EXPECT_LT(*std::max_element(x.begin(), x.end()), 1.2);
  // Both ends are reached: the extreme of 200000 draws is within ~1e-5 of the bound.
  EXPECT_LT(*std::min_element(x.begin(), x.end()) - 0.8, 1e-4);
  EXPECT_LT(1.2 - *std::max_element(x.begin(), x.end()), 1e-4);
}

TEST(Distribution, NormalMoments) {
  const Distribution d = Distribution::normal(2.0, 0.3);
  EXPECT_STREQ(d.invalid(), "");
  EXPECT_NEAR(d.mean(), 2.0, 1e-15);
  EXPECT_NEAR(d.variance(), 0.09, 1e-15);
  expect_moments(d, draws(d, 2));
}

TEST(Distribution, TruncatedNormalStaysInsideAndMatchesTheClosedForm) {
  Distribution d = Distribution::normal(1.0, 0.1);
  d.lower = 0.95;  // alpha = -0.5
  d.upper = 1.25;  // beta = 2.5
  EXPECT_STREQ(d.invalid(), "");
  // Phi(2.5) - Phi(-0.5), and the mean shift sigma (phi(-0.5) - phi(2.5)) / Z from tables.
  EXPECT_NEAR(d.kept_mass(), 0.99379033467422384 - 0.30853753872598690, 1e-14);
  EXPECT_NEAR(d.mean(), 1.0 + 0.1 * (0.35206532676429952 - 0.017528300493568537) / 0.68525279594823694, 1e-14);
  const auto x = draws(d, 3);
  expect_moments(d, x);
  EXPECT_GE(*std::min_element(x.begin(), x.end()), 0.95);
  EXPECT_LE(*std::max_element(x.begin(), x.end()), 1.25);
}

TEST(Distribution, LogUniformMomentsAndBounds) {
  const Distribution d = Distribution::log_uniform(0.01, 1.0);
  EXPECT_STREQ(d.invalid(), "");
  const auto x = draws(d, 4);
  expect_moments(d, x);
  EXPECT_GE(*std::min_element(x.begin(), x.end()), 0.01);
  EXPECT_LE(*std::max_element(x.begin(), x.end()), 1.0);
  // Each decade holds half of the draws (binomial: 5 standard errors of 0.5 / sqrt(n)).
  const double below = static_cast<double>(std::count_if(x.begin(), x.end(), [](double v) { return v < 0.1; }));
  EXPECT_NEAR(below / kDraws, 0.5, 5 * 0.5 / std::sqrt(kDraws));
}

TEST(Distribution, InvalidParametersAreNamed) {
  EXPECT_STRNE(Distribution::uniform(1, 1).invalid(), "");
  EXPECT_STRNE(Distribution::log_uniform(0, 1).invalid(), "");
  EXPECT_STRNE(Distribution::log_uniform(-1, 1).invalid(), "");
  EXPECT_STRNE(Distribution::normal(0, 0).invalid(), "");
  EXPECT_STRNE(Distribution::uniform(0, NAN).invalid(), "");
  Distribution tail = Distribution::normal(0, 1);
  tail.lower = 3.0;  // 0.13 % kept: rejection would take ~740 draws per value
  EXPECT_STRNE(tail.invalid(), "");
  tail.lower = 2.0;  // 2.3 %: accepted
  EXPECT_STREQ(tail.invalid(), "");
}

TEST(Distribution, SameSeedSameValuesOtherSeedOthers) {
  const Distribution d = Distribution::normal(0, 1);
  EXPECT_EQ(draws(d, 42, 1000), draws(d, 42, 1000));
  EXPECT_NE(draws(d, 42, 1000), draws(d, 43, 1000));
}

TEST(SampleSeed, DistinctPerSampleAndPinned) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t i = 0; i < 100000; ++i) seen.insert(sample_seed(7, i));
  EXPECT_EQ(seen.size(), 100000u);
  EXPECT_NE(sample_seed(7, 0), sample_seed(8, 0));
  // Pinned (computed independently in Python): a study's values must not change.
  EXPECT_EQ(sample_seed(1, 0), 0x5e41ab087439611eull);
}

TEST(SampleSeed, FirstSamplesOfUnrelatedSeedsAreUncorrelated) {
  // Sample streams of consecutive indices: the first uniform of each, over 100000 samples, has
  // the moments of U(0, 1) and no lag-1 correlation (5 standard errors of 1/sqrt(n)).
  const int n = 100000;
  std::vector<double> u;
  for (int i = 0; i < n; ++i) {
    RandomStream s(sample_seed(2024, static_cast<std::uint64_t>(i)));
    u.push_back(s.uniform());
  }
  double mean = 0, lag = 0;
  for (double v : u) mean += v / n;
  for (int i = 1; i < n; ++i) lag += (u[i] - 0.5) * (u[i - 1] - 0.5) / (n - 1) * 12.0;
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(lag, 0.0, 5.0 / std::sqrt(n));
}

}  // namespace
