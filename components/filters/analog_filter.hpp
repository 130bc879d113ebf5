#pragma once

#include <complex>
#include <vector>

namespace servoflow::filters {

// One analog section H(s) = (b2 s² + b1 s + b0) / (a2 s² + a1 s + a0), s in rad/s. A first-order
// section has a2 = b2 = 0. Coefficients are plain numbers; the designs below fill them.
struct AnalogSection {
  double b2 = 0.0, b1 = 0.0, b0 = 1.0;
  double a2 = 0.0, a1 = 0.0, a0 = 1.0;
};

// A cascade: H(s) is the product of its sections (an empty cascade is H = 1).
struct AnalogFilter {
  std::vector<AnalogSection> sections;
};

// H(s) of the cascade at a complex s [rad/s], and at s = j 2π f for a frequency in Hz.
std::complex<double> analog_response(const AnalogFilter& filter, std::complex<double> s);
std::complex<double> analog_frequency_response(const AnalogFilter& filter, double frequency_hz);

// Designs. Frequencies in Hz (> 0, finite), converted to ω = 2π f internally; every design has
// unit gain where it passes (DC for low-pass, notch and lead-lag's "gain", high frequency for
// high-pass). Each throws std::invalid_argument on a bad parameter, naming it, and allocates.
//
// ωc / (s + ωc)
AnalogFilter first_order_low_pass(double cutoff_hz);
// s / (s + ωc)
AnalogFilter first_order_high_pass(double cutoff_hz);
// ωn² / (s² + 2ζ ωn s + ωn²), damping ζ > 0 (1/√2: Butterworth, no peak)
AnalogFilter second_order_low_pass(double natural_hz, double damping);
// s² / (s² + 2ζ ωn s + ωn²)
AnalogFilter second_order_high_pass(double natural_hz, double damping);
// (s² + 2 d ζ ω0 s + ω0²) / (s² + 2ζ ω0 s + ω0²) with ζ = 1/(2Q): |H(jω0)| = depth (0 = a full
// notch, < 1), unit gain far from ω0; for depth 0 the −3 dB band is exactly ω0/Q wide
// (quality Q = centre / bandwidth > 0).
AnalogFilter notch(double centre_hz, double quality, double depth);
// Butterworth of order N (1..16) as ⌊N/2⌋ sections ωc² / (s² + 2 sin θ_k ωc s + ωc²),
// θ_k = π (2k − 1) / (2N), and one section ωc / (s + ωc) when N is odd:
// |H(jω)|² = 1 / (1 + (ω/ωc)^(2N)).
AnalogFilter butterworth_low_pass(int order, double cutoff_hz);
// The same with s → ωc²/s: sections s² / (s² + 2 sin θ_k ωc s + ωc²) and s / (s + ωc).
AnalogFilter butterworth_high_pass(int order, double cutoff_hz);
// gain · (1 + s/ωz) / (1 + s/ωp): a lead when ωz < ωp (maximum phase lead asin((α−1)/(α+1)),
// α = ωp/ωz, at sqrt(ωz ωp)), a lag when ωz > ωp. DC gain = gain (finite, non-zero).
AnalogFilter lead_lag(double gain, double zero_hz, double pole_hz);

}  // namespace servoflow::filters
