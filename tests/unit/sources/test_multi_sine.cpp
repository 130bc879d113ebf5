#include <cmath>
#include <complex>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <sources/multi_sine.hpp>

namespace {

using servoflow::sources::MultiSine;
using servoflow::sources::MultiSineConfig;
using servoflow::sources::schroeder_phases;

constexpr double kPi = 3.14159265358979323846;

// DFT bin m of x with an exactly reduced twiddle angle (m·n mod N).
std::complex<double> dft(const std::vector<double>& x, int m) {
  const int n = static_cast<int>(x.size());
  std::complex<double> sum = 0.0;
  for (int i = 0; i < n; ++i) {
    const double angle = -2.0 * kPi * static_cast<double>((static_cast<long>(m) * i) % n) / n;
    sum += x[i] * std::complex<double>(std::cos(angle), std::sin(angle));
  }
  return sum;
}

TEST(MultiSine, SpectrumHasExactlyTheGivenLines) {
  // 1000 samples at 1 kHz = one common period of lines at m Hz: bin m holds N·A/(2j)·e^{jφ}.
  const std::vector<int> lines = {1, 3, 7, 20, 50, 133};
  MultiSineConfig c;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    c.frequencies_hz.push_back(lines[k]);
    c.amplitudes.push_back(0.5 + 0.3 * k);
    c.phases.push_back(-1.0 + 0.7 * k);
  }
  c.offset = 0.25;
  const MultiSine ms(c);
  const int n = 1000;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = ms.value(i * 1e-3);
  EXPECT_NEAR(dft(x, 0).real() / n, 0.25, 1e-14);
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::complex<double> line = dft(x, lines[k]) * std::complex<double>(0.0, 2.0) / double(n);
    EXPECT_NEAR(std::abs(line), c.amplitudes[k], 1e-12) << lines[k];
    EXPECT_NEAR(std::arg(line), c.phases[k], 1e-12) << lines[k];
  }
  double off_line = 0.0;
  for (int m = 1; m < n / 2; ++m) {
    bool on = false;
    for (int l : lines) on = on || l == m;
    if (!on) off_line = std::max(off_line, std::abs(dft(x, m)) / n);
  }
  EXPECT_LT(off_line, 1e-13);
  EXPECT_NEAR(ms.rms(), std::sqrt(0.5 * (0.25 + 0.64 + 1.21 + 1.96 + 2.89 + 4.0)), 1e-15);
}

TEST(MultiSine, SchroederPhasesOfAFlatSpectrumAreTheQuadraticLaw) {
  // Equal powers p = 1/n: φ_k = −π k (k − 1) / n (mod 2π).
  const int n = 17;
  const std::vector<double> phases = schroeder_phases(std::vector<double>(n, 2.0));
  for (int k = 1; k <= n; ++k) {
    const double expected = -kPi * k * (k - 1) / n;
    const double diff = std::remainder(phases[k - 1] - expected, 2.0 * kPi);
    EXPECT_NEAR(diff, 0.0, 1e-12) << k;
    EXPECT_GE(phases[k - 1], 0.0);
    EXPECT_LT(phases[k - 1], 2.0 * kPi);
  }
}

TEST(MultiSine, SchroederPhasesGiveALowCrestFactor) {
  for (int n : {5, 10, 31, 64}) {
    MultiSineConfig c;
    for (int k = 1; k <= n; ++k) c.frequencies_hz.push_back(k);
    c.amplitudes.assign(n, 1.0);
    // All components in phase (cosines) peak together at t = 0: crest factor sqrt(2n) exactly.
    c.phases.assign(n, kPi / 2.0);
    const MultiSine aligned(c);
    EXPECT_NEAR(aligned.peak(1.0, 4096) / aligned.rms(), std::sqrt(2.0 * n), 1e-12);
    c.phases = schroeder_phases(c.amplitudes);
    const MultiSine schroeder(c);
    const double crest = schroeder.peak(1.0, 65536) / schroeder.rms();
    EXPECT_LT(crest, 2.0) << n;  // measured 1.86 .. 1.91 for these n
    EXPECT_GT(crest, 1.0) << n;  // peak >= rms for any signal: a sanity check of peak()
    RecordProperty("crest_" + std::to_string(n), testing::PrintToString(crest));
  }
}

TEST(MultiSine, RejectsBadConfigurations) {
  MultiSineConfig c;
  EXPECT_THROW(MultiSine{c}, std::invalid_argument);
  c.frequencies_hz = {1.0, 2.0};
  c.amplitudes = {1.0};
  EXPECT_THROW(MultiSine{c}, std::invalid_argument);
  c.amplitudes = {1.0, 1.0};
  c.phases = {0.0};
  EXPECT_THROW(MultiSine{c}, std::invalid_argument);
  c.phases = {};
  c.frequencies_hz[1] = -2.0;
  EXPECT_THROW(MultiSine{c}, std::invalid_argument);
  EXPECT_THROW(schroeder_phases({0.0, 0.0}), std::invalid_argument);
}

}  // namespace
