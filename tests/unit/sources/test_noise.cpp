#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <sources/noise.hpp>
#include <sources/random_stream.hpp>

namespace {

using namespace servoflow::sources;

constexpr int kSamples = 200000;
// The first two draws of seed 1 (hexadecimal floating point: exact).
constexpr double kPinnedUniform0 = 0x1.122deafddb434p-3;   // 0.13387664401253263
constexpr double kPinnedUniform1 = 0x1.175c928118c7cp-3;   // 0.13640703636619722
constexpr double kPinnedGaussian0 = -0x1.42c3b2b722171p-5;  // -0.039399956754155314
constexpr double kPinnedGaussian1 = -0x1.8c1da014dda09p-2;  // -0.38683176162103955

struct Moments {
  double mean = 0, variance = 0, fourth = 0, lag1 = 0;  // fourth: E(x − mean)⁴
};

Moments moments(const std::vector<double>& x) {
  Moments m;
  const double n = static_cast<double>(x.size());
  for (double v : x) m.mean += v / n;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - m.mean;
    m.variance += d * d / n;
    m.fourth += d * d * d * d / n;
    if (i > 0) m.lag1 += d * (x[i - 1] - m.mean) / n;
  }
  m.lag1 /= m.variance;
  return m;
}

// Kolmogorov–Smirnov distance between the sample and a CDF.
template <class Cdf>
double ks_distance(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  return d;
}

TEST(RandomStream, EngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th draw of a default-seeded mt19937_64 is 9981545732273789042.
  RandomStream stream(5489u);
  std::uint64_t x = 0;
  for (int i = 0; i < 10000; ++i) x = stream.raw();
  EXPECT_EQ(x, 9981545732273789042ull);
  // uniform() is the top 53 bits of one draw, scaled by 2⁻⁵³.
  RandomStream a(77);
  std::mt19937_64 b(77);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.uniform(), std::ldexp(double(b() >> 11), -53));
}

TEST(UniformNoise, MomentsWithinSamplingBounds) {
  // U[a, b): mean (a+b)/2, variance (b−a)²/12, central fourth moment (b−a)⁴/80. Bounds are 5
  // standard errors of each estimator for n samples (seeded, so deterministic).
  const double a = -0.5, b = 1.5, w = b - a;
  UniformNoise noise({a, b, 12345});
  std::vector<double> x(kSamples);
  for (double& v : x) v = noise.next();
  const Moments m = moments(x);
  const double n = kSamples, var = w * w / 12, mu4 = w * w * w * w / 80;
  EXPECT_NEAR(m.mean, 0.5, 5 * std::sqrt(var / n));
  EXPECT_NEAR(m.variance, var, 5 * std::sqrt((mu4 - var * var) / n));
  EXPECT_NEAR(m.lag1, 0.0, 5 / std::sqrt(n));
  EXPECT_GE(*std::min_element(x.begin(), x.end()), a);
  EXPECT_LE(*std::max_element(x.begin(), x.end()), b);
  // KS: the 0.1 % critical value of the distance is 1.95/sqrt(n).
  EXPECT_LT(ks_distance(x, [&](double v) { return (v - a) / w; }), 1.95 / std::sqrt(n));
}

TEST(GaussianNoise, MomentsWithinSamplingBounds) {
  // N(μ, σ²): var(mean) = σ²/n, var(s²) ≈ 2σ⁴/n, E z⁴ = 3 with var(z⁴) = 105 − 9 = 96,
  // P(|z| < 1) = erf(1/√2) with binomial variance p(1−p)/n.
  const double mu = 2.0, sigma = 0.3;
  GaussianNoise noise({mu, sigma, 2024});
  std::vector<double> x(kSamples);
  for (double& v : x) v = noise.next();
  const Moments m = moments(x);
  const double n = kSamples;
  EXPECT_NEAR(m.mean, mu, 5 * sigma / std::sqrt(n));
  EXPECT_NEAR(m.variance, sigma * sigma, 5 * sigma * sigma * std::sqrt(2 / n));
  EXPECT_NEAR(m.fourth / std::pow(sigma, 4), 3.0, 5 * std::sqrt(96 / n));
  EXPECT_NEAR(m.lag1, 0.0, 5 / std::sqrt(n));
  const double p = std::erf(1 / std::sqrt(2.0));
  const double inside = std::count_if(x.begin(), x.end(),
                                      [&](double v) { return std::abs(v - mu) < sigma; }) / n;
  EXPECT_NEAR(inside, p, 5 * std::sqrt(p * (1 - p) / n));
  const auto cdf = [&](double v) { return 0.5 * std::erfc(-(v - mu) / (sigma * std::sqrt(2.0))); };
  EXPECT_LT(ks_distance(x, cdf), 1.95 / std::sqrt(n));
}

TEST(Noise, SeedsReproduceAndDiffer) {
  GaussianNoise g1({0.0, 1.0, 99}), g2({0.0, 1.0, 99}), g3({0.0, 1.0, 100});
  UniformNoise u1({0.0, 1.0, 99}), u2({0.0, 1.0, 99});
  std::vector<double> first(1001);
  int differ = 0;
  for (int i = 0; i < 1001; ++i) {
    first[i] = g1.next();
    EXPECT_EQ(first[i], g2.next());
    differ += first[i] != g3.next() ? 1 : 0;
    EXPECT_EQ(u1.next(), u2.next());
  }
  EXPECT_EQ(differ, 1001);
  g1.reset();  // an odd count was drawn: reset also drops the cached second normal
  for (int i = 0; i < 1001; ++i) EXPECT_EQ(g1.next(), first[i]);
}

TEST(Noise, SequenceIsPinned) {
  // Pins the first draws for seed 1 so a change of the algorithm (or of the engine) is seen: a
  // recording made with this seed is then no longer reproducible.
  UniformNoise u({0.0, 1.0, 1});
  GaussianNoise g({0.0, 1.0, 1});
  const double u0 = u.next(), u1 = u.next();
  const double g0 = g.next(), g1 = g.next();
  EXPECT_EQ(u0, kPinnedUniform0);
  EXPECT_EQ(u1, kPinnedUniform1);
  EXPECT_EQ(g0, kPinnedGaussian0);
  EXPECT_EQ(g1, kPinnedGaussian1);
}

TEST(Noise, RejectsBadParameters) {
  EXPECT_THROW(UniformNoise({1.0, 1.0, 0}), std::invalid_argument);
  EXPECT_THROW(GaussianNoise({0.0, -1.0, 0}), std::invalid_argument);
  EXPECT_NO_THROW(GaussianNoise({0.0, 0.0, 0}));
}

}  // namespace
