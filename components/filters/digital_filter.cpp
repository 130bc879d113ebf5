#include <filters/digital_filter.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace servoflow::filters {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

DigitalFilter::DigitalFilter(const std::vector<BiquadCoefficients>& sections,
                             double sample_period)
    : sample_period_(sample_period) {
  if (!std::isfinite(sample_period) || sample_period <= 0.0) {
    throw std::invalid_argument("DigitalFilter: sample period must be finite and > 0 s (got " +
                                std::to_string(sample_period) + ")");
  }
  sections_.reserve(sections.size());
  for (const BiquadCoefficients& c : sections) sections_.emplace_back(c);
}

double DigitalFilter::step(double x) noexcept {
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  for (Biquad& b : sections_) x = b.step(x);
  return x;
}

void DigitalFilter::reset() noexcept {
  for (Biquad& b : sections_) b.reset();
}

bool DigitalFilter::set_steady_state(double u) noexcept {
  if (!std::isfinite(u)) return false;
  for (const Biquad& b : sections_) {
    const BiquadCoefficients& c = b.coefficients();
    if (1.0 + c.a1 + c.a2 == 0.0) return false;
  }
  for (Biquad& b : sections_) {
    b.set_steady_state(u);
    u *= biquad_dc_gain(b.coefficients());  // the next section's constant input
  }
  return true;
}

std::complex<double> DigitalFilter::frequency_response(double frequency_hz) const {
  const double omega_t = 2.0 * kPi * frequency_hz * sample_period_;
  std::complex<double> h = 1.0;
  for (const Biquad& b : sections_) h *= biquad_response(b.coefficients(), omega_t);
  return h;
}

double DigitalFilter::dc_gain() const {
  double g = 1.0;
  for (const Biquad& b : sections_) g *= biquad_dc_gain(b.coefficients());
  return g;
}

DigitalFilter discretise(const AnalogFilter& filter, double sample_period, double prewarp_hz) {
  const double k = tustin_constant(sample_period, prewarp_hz);
  std::vector<BiquadCoefficients> sections;
  sections.reserve(filter.sections.size());
  for (const AnalogSection& s : filter.sections) sections.push_back(tustin(s, k));
  return DigitalFilter(sections, sample_period);
}

}  // namespace servoflow::filters
