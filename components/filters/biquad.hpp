#pragma once

#include <cmath>
#include <complex>
#include <limits>

#include <filters/analog_filter.hpp>

namespace servoflow::filters {

// H(z) = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²); a first-order section has b2 = a2 = 0.
struct BiquadCoefficients {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0;
  double a1 = 0.0, a2 = 0.0;
};

// The bilinear map's constant K in s = K (z − 1)/(z + 1) for a sample period T [s]:
// K = 2/T without prewarping (prewarp_hz = 0), K = ωp / tan(ωp T/2) with ωp = 2π prewarp_hz so
// that the discrete response at prewarp_hz equals the analog one there exactly. Elsewhere the
// discrete response at f is the analog one at (K/2π)·tan(π f T) (the frequency warping).
// Throws std::invalid_argument unless T > 0 and 0 <= prewarp_hz < 1/(2T) (Nyquist).
double tustin_constant(double sample_period, double prewarp_hz);

// Tustin (bilinear) discretisation of one analog section with the constant K above. A
// first-order section stays first order (no pole-zero pair added at z = −1). Throws
// std::invalid_argument on an improper section (b2 ≠ 0 with a2 = 0) or one whose denominator
// vanishes at s = K (a pole at z = ∞).
BiquadCoefficients tustin(const AnalogSection& section, double k);

// H(e^{jωT}) of one section at a normalised frequency ωT [rad/sample].
std::complex<double> biquad_response(const BiquadCoefficients& c, double omega_t);
// H(1) = (b0 + b1 + b2)/(1 + a1 + a2); infinite for a pole at z = 1.
double biquad_dc_gain(const BiquadCoefficients& c);

// One section in direct form II transposed (two state variables, the best-behaved of the direct
// forms in floating point):
//   y = b0 x + s1,   s1 ← b1 x − a1 y + s2,   s2 ← b2 x − a2 y.
// step() never allocates or throws; a NaN or infinite input returns NaN and leaves the state
// as it was, so one bad sample does not poison the filter.
class Biquad {
 public:
  explicit Biquad(const BiquadCoefficients& c) noexcept : c_(c) {}

  double step(double x) noexcept {
    if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
    const double y = c_.b0 * x + s1_;
    s1_ = c_.b1 * x - c_.a1 * y + s2_;
    s2_ = c_.b2 * x - c_.a2 * y;
    return y;
  }
  void reset() noexcept { s1_ = s2_ = 0.0; }
  // The state of the DC equilibrium for a constant input u: from now on a constant u gives the
  // output H(1)·u at once. Returns false (state unchanged) when H has a pole at z = 1.
  bool set_steady_state(double u) noexcept;
  const BiquadCoefficients& coefficients() const noexcept { return c_; }

 private:
  BiquadCoefficients c_;
  double s1_ = 0.0;
  double s2_ = 0.0;
};

}  // namespace servoflow::filters
