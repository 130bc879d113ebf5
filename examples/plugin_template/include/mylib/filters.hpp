#pragma once
// Two discrete filters for one channel, std only. Both construct with std::invalid_argument on bad
// parameters; step() never allocates or throws.

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

namespace mylib {

constexpr double kTwoPi = 6.283185307179586;

// C(s) = gain (1 + s/wz) / (1 + s/wp), discretised by the bilinear (Tustin) transform
// s = (2/T)(1 - z^-1)/(1 + z^-1): y_k = b0 u_k + b1 u_{k-1} - a1 y_{k-1}. A lead for zero < pole
// (phase lead around sqrt(wz wp)), a lag for zero > pole. DC gain = gain exactly; at a frequency f
// the response is the analog one at the prewarped (2/T) tan(pi f T).
class LeadLag {
 public:
  LeadLag(double gain, double zero_hz, double pole_hz, double period) {
    if (!std::isfinite(gain)) throw std::invalid_argument("LeadLag: gain must be finite");
    if (!(zero_hz > 0.0) || !(pole_hz > 0.0) || !std::isfinite(zero_hz) || !std::isfinite(pole_hz))
      throw std::invalid_argument("LeadLag: zero and pole frequencies must be finite and > 0 (Hz)");
    if (!(period > 0.0) || !std::isfinite(period)) throw std::invalid_argument("LeadLag: the period must be > 0 (s)");
    const double c = 2.0 / period, cz = c / (kTwoPi * zero_hz), cp = c / (kTwoPi * pole_hz);
    b0_ = gain * (1.0 + cz) / (1.0 + cp);
    b1_ = gain * (1.0 - cz) / (1.0 + cp);
    a1_ = (1.0 - cp) / (1.0 + cp);
    period_ = period;
  }

  double step(double u) noexcept {
    const double y = b0_ * u + b1_ * u1_ - a1_ * y1_;
    u1_ = u;
    y1_ = y;
    return y;
  }
  void reset() noexcept { u1_ = y1_ = 0.0; }

  // C(e^{j 2 pi f T}) of the difference equation.
  std::complex<double> response(double hz) const {
    const std::complex<double> zi = std::polar(1.0, -kTwoPi * hz * period_);
    return (b0_ + b1_ * zi) / (1.0 + a1_ * zi);
  }
  double b0() const { return b0_; }

 private:
  double b0_ = 0.0, b1_ = 0.0, a1_ = 0.0, period_ = 0.0;
  double u1_ = 0.0, y1_ = 0.0;
};

// y' = (u - y) / tau, tau = 1 / (2 pi cutoff), exact for an input held over each period:
// y_k = a y_{k-1} + (1 - a) u_k, a = exp(-T / tau). After a step u from rest, y_k = (1 - a^(k+1)) u.
class LowPass {
 public:
  LowPass(double cutoff_hz, double period) {
    if (!(cutoff_hz > 0.0) || !std::isfinite(cutoff_hz))
      throw std::invalid_argument("LowPass: cutoff must be finite and > 0 (Hz)");
    if (!(period > 0.0) || !std::isfinite(period)) throw std::invalid_argument("LowPass: the period must be > 0 (s)");
    a_ = std::exp(-kTwoPi * cutoff_hz * period);
  }
  double step(double u) noexcept {
    y_ = a_ * y_ + (1.0 - a_) * u;
    return y_;
  }
  void reset(double y = 0.0) noexcept { y_ = y; }
  double pole() const { return a_; }

 private:
  double a_ = 0.0;
  double y_ = 0.0;
};

}  // namespace mylib
