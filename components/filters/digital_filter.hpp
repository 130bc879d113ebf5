#pragma once

#include <complex>
#include <vector>

#include <filters/analog_filter.hpp>
#include <filters/biquad.hpp>

namespace servoflow::filters {

// A cascade of Biquad sections run at a fixed sample period T [s]: the discrete filter a block
// steps once per tick. Built by discretise() from an analog design, or directly from
// coefficients. The constructor allocates the sections and throws std::invalid_argument on a
// non-positive period; step(), reset() and set_steady_state() never allocate or throw. A NaN
// input returns NaN and leaves every section's state as it was.
class DigitalFilter {
 public:
  DigitalFilter(const std::vector<BiquadCoefficients>& sections, double sample_period);

  double step(double x) noexcept;
  void reset() noexcept;
  // Starts every section at the DC equilibrium of a constant input u (the output is then
  // dc_gain()·u from the first step). Returns false, changing nothing, when a section has a pole
  // at z = 1 (no equilibrium) or u is not finite.
  bool set_steady_state(double u) noexcept;

  // H(e^{j 2π f T}) at f [Hz].
  std::complex<double> frequency_response(double frequency_hz) const;
  double dc_gain() const;
  double sample_period() const noexcept { return sample_period_; }
  const std::vector<Biquad>& sections() const noexcept { return sections_; }

 private:
  std::vector<Biquad> sections_;
  double sample_period_;
};

// Tustin discretisation of an analog cascade at sample period T [s], prewarped at prewarp_hz
// (0 = plain Tustin, K = 2/T): the response at prewarp_hz is the analog one exactly; the DC gain
// (z = 1 ↔ s = 0) always is, and s = ∞ maps to the Nyquist frequency (z = −1), so a low-pass
// has a true zero there. For a filter specified by one frequency (cutoff, centre), prewarp at
// that frequency. Throws std::invalid_argument as tustin_constant() and tustin() do.
DigitalFilter discretise(const AnalogFilter& filter, double sample_period, double prewarp_hz);

}  // namespace servoflow::filters
