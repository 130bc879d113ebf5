#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <identification/multisine_response.hpp>
#include <sources/multi_sine.hpp>
#include <sources/noise.hpp>

namespace {

using namespace servoflow::identification;
using Complex = std::complex<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 1e-3;
constexpr int kN = 1000;

// H(z) = (0.1 z + 0.05) / (z² − 1.6 z + 0.7): poles of radius √0.7, a resonance near 80 Hz.
Complex plant_response(double f) {
  const Complex z = std::polar(1.0, 2 * kPi * f * kT);
  return (0.1 * z + 0.05) / (z * z - 1.6 * z + 0.7);
}

struct Record {
  std::vector<double> u, y;
};

// The plant's difference equation driven by a Schroeder multi-sine on the given bins, plus
// white output noise of standard deviation sigma.
Record simulate(const std::vector<double>& lines, int periods, double sigma) {
  servoflow::sources::MultiSineConfig c;
  c.frequencies_hz = lines;
  c.amplitudes.assign(lines.size(), 1.0);
  c.phases = servoflow::sources::schroeder_phases(c.amplitudes);
  const servoflow::sources::MultiSine excitation(c);
  servoflow::sources::GaussianNoise noise({0.0, sigma, 7});
  Record r;
  const int total = periods * kN;
  r.u.resize(total);
  r.y.resize(total);
  double y1 = 0, y2 = 0, u1 = 0, u2 = 0;
  for (int k = 0; k < total; ++k) {
    const double u = excitation.value(k * kT);
    const double y = 1.6 * y1 - 0.7 * y2 + 0.1 * u1 + 0.05 * u2;
    r.u[k] = u;
    r.y[k] = y + (sigma > 0 ? noise.next() : 0.0);
    y2 = y1;
    y1 = y;
    u2 = u1;
    u1 = u;
  }
  return r;
}

const std::vector<int> kBins = {1, 2, 3, 5, 8, 13, 21, 34, 55, 80, 89, 144, 233, 377, 450};

TEST(MultisineResponse, NoiselessEstimateIsTheFrequencyResponse) {
  const std::vector<double> lines = line_frequencies(kT, kN, kBins);
  EXPECT_EQ(lines[3], 5.0);
  const Record r = simulate(lines, 4, 0.0);
  // Two skipped periods: the transient decays as 0.837^2000 ≈ 1e-155.
  const auto est = estimate_multisine_response(r.u, r.y, {kT, kN, 2, lines});
  ASSERT_EQ(est.size(), lines.size());
  for (const LineEstimate& e : est) {
    const Complex h = plant_response(e.frequency_hz);
    EXPECT_LT(std::abs(e.response - h), 1e-13 * std::abs(h)) << e.frequency_hz;  // 1.2e-14
    EXPECT_NEAR(e.coherence, 1.0, 1e-14);
    EXPECT_LT(e.standard_error, 1e-13 * std::abs(h));
    EXPECT_NEAR(std::abs(e.input_spectrum), 1.0, 1e-12);  // unit amplitudes
  }
}

TEST(MultisineResponse, NoisyEstimateIsWithinItsStandardError) {
  // Output noise σ per sample: each period's bin has noise variance N σ², the mean over P periods
  // N σ²/P, and |Ū| = A N/2, so σ(Ĥ) = 2σ/(A sqrt(N P)). |Ĥ − H| exceeds c σ(Ĥ) with
  // probability exp(−c²) for circular complex Gaussian noise: c = 4.5 gives 2e-9 per line.
  const double sigma = 0.05;
  const int periods = 20;
  const std::vector<double> lines = line_frequencies(kT, kN, kBins);
  const Record r = simulate(lines, periods + 1, sigma);
  const auto est = estimate_multisine_response(r.u, r.y, {kT, kN, 1, lines});
  const double sigma_h = 2 * sigma / std::sqrt(double(kN) * periods);
  double worst = 0.0;
  for (const LineEstimate& e : est) {
    const Complex h = plant_response(e.frequency_hz);
    EXPECT_LT(std::abs(e.response - h), 4.5 * sigma_h) << e.frequency_hz;
    worst = std::max(worst, std::abs(e.response - h) / sigma_h);
    // The reported standard error estimates σ(Ĥ) from 2(P − 1) = 38 degrees of freedom:
    // sqrt(Gamma(19)/19) lies in [0.57, 1.48] to ±4 standard deviations.
    EXPECT_GT(e.standard_error, 0.5 * sigma_h) << e.frequency_hz;
    EXPECT_LT(e.standard_error, 1.6 * sigma_h) << e.frequency_hz;
    // 1 − γ² ≈ N σ² (1 − 1/P) / (|H U|² + N σ²) with |U| = N/2 per period. Its noise part is
    // a Gamma(P − 1) variable over its mean: [0.3, 2.3] is about ±4 of its standard deviations.
    const double signal = std::norm(h) * kN * kN / 4.0;
    const double noise = kN * sigma * sigma;
    const double expected = noise * (1 - 1.0 / periods) / (signal + noise);
    EXPECT_GT(1 - e.coherence, 0.3 * expected) << e.frequency_hz;
    EXPECT_LT(1 - e.coherence, 2.3 * expected) << e.frequency_hz;
  }
  RecordProperty("worst_error_in_sigmas", testing::PrintToString(worst));
}

TEST(MultisineResponse, BadRecordsAndLinesThrow) {
  const std::vector<double> lines = line_frequencies(kT, kN, {1, 5});
  const Record r = simulate(lines, 2, 0.0);
  EXPECT_THROW(estimate_multisine_response(r.u, r.y, {kT, kN, 2, lines}), std::invalid_argument);
  EXPECT_THROW(estimate_multisine_response(r.u, r.y, {kT, kN, 0, {1.5}}), std::invalid_argument);
  EXPECT_THROW(estimate_multisine_response(r.u, r.y, {kT, kN, 0, {500.0}}), std::invalid_argument);
  EXPECT_THROW(estimate_multisine_response(r.u, r.y, {kT, kN, 0, {7.0}}),  // no energy at 7 Hz
               std::invalid_argument);
  std::vector<double> shorter(r.y.begin(), r.y.end() - 1);
  EXPECT_THROW(estimate_multisine_response(r.u, shorter, {kT, kN, 0, lines}),
               std::invalid_argument);
  // One period: an estimate, but no standard error.
  const auto one = estimate_multisine_response(r.u, r.y, {kT, kN, 1, lines});
  EXPECT_TRUE(std::isnan(one[0].standard_error));
}

}  // namespace
