#include <filters/biquad.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace servoflow::filters {
namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

double tustin_constant(double sample_period, double prewarp_hz) {
  if (!std::isfinite(sample_period) || sample_period <= 0.0) {
    throw std::invalid_argument("tustin_constant: sample period must be finite and > 0 s (got " +
                                std::to_string(sample_period) + ")");
  }
  const double nyquist = 0.5 / sample_period;
  if (!(prewarp_hz >= 0.0 && prewarp_hz < nyquist)) {
    throw std::invalid_argument("tustin_constant: prewarp frequency must be in [0, " +
                                std::to_string(nyquist) + ") Hz, the Nyquist frequency (got " +
                                std::to_string(prewarp_hz) + "); 0 = no prewarping");
  }
  if (prewarp_hz == 0.0) return 2.0 / sample_period;
  const double w = 2.0 * kPi * prewarp_hz;
  return w / std::tan(0.5 * w * sample_period);
}

BiquadCoefficients tustin(const AnalogSection& q, double k) {
  if (q.a2 == 0.0 && q.b2 != 0.0) {
    throw std::invalid_argument("tustin: improper section (s² in the numerator, not in the "
                                "denominator)");
  }
  double n0, n1, n2, d0, d1, d2;
  if (q.a2 == 0.0) {
    // (b1 s + b0)/(a1 s + a0) with s = K (1 − z⁻¹)/(1 + z⁻¹), times (1 + z⁻¹).
    n0 = q.b1 * k + q.b0;
    n1 = q.b0 - q.b1 * k;
    n2 = 0.0;
    d0 = q.a1 * k + q.a0;
    d1 = q.a0 - q.a1 * k;
    d2 = 0.0;
  } else {
    // Times (1 + z⁻¹)²: (1 − z⁻¹)² K², (1 − z⁻²) K, (1 + z⁻¹)².
    const double k2 = k * k;
    n0 = q.b2 * k2 + q.b1 * k + q.b0;
    n1 = 2.0 * (q.b0 - q.b2 * k2);
    n2 = q.b2 * k2 - q.b1 * k + q.b0;
    d0 = q.a2 * k2 + q.a1 * k + q.a0;
    d1 = 2.0 * (q.a0 - q.a2 * k2);
    d2 = q.a2 * k2 - q.a1 * k + q.a0;
  }
  if (d0 == 0.0 || !std::isfinite(d0)) {
    throw std::invalid_argument("tustin: the section's denominator vanishes at s = K = " +
                                std::to_string(k) + " (a pole at z = ∞)");
  }
  return {n0 / d0, n1 / d0, n2 / d0, d1 / d0, d2 / d0};
}

std::complex<double> biquad_response(const BiquadCoefficients& c, double omega_t) {
  const std::complex<double> z1 = std::polar(1.0, -omega_t);  // z⁻¹
  return (c.b0 + (c.b1 + c.b2 * z1) * z1) / (1.0 + (c.a1 + c.a2 * z1) * z1);
}

double biquad_dc_gain(const BiquadCoefficients& c) {
  const double den = 1.0 + c.a1 + c.a2;
  const double num = c.b0 + c.b1 + c.b2;
  if (den == 0.0) return num == 0.0 ? std::nan("") : std::copysign(INFINITY, num);
  return num / den;
}

bool Biquad::set_steady_state(double u) noexcept {
  const double den = 1.0 + c_.a1 + c_.a2;
  if (den == 0.0 || !std::isfinite(u)) return false;
  const double y = (c_.b0 + c_.b1 + c_.b2) / den * u;
  // With x = u and y constant: s2 = b2 u − a2 y, s1 = b1 u − a1 y + s2 (= y − b0 u).
  s2_ = c_.b2 * u - c_.a2 * y;
  s1_ = c_.b1 * u - c_.a1 * y + s2_;
  return true;
}

}  // namespace servoflow::filters
