#pragma once

#include <vector>

namespace servoflow::sources {

struct MultiSineConfig {
  std::vector<double> frequencies_hz;  // f_k [Hz], each >= 0
  std::vector<double> amplitudes;      // A_k [unit], one per frequency
  std::vector<double> phases;          // φ_k [rad], one per frequency; empty = all 0
  double offset = 0.0;                 // [unit]
};

// A sum of sines offset + Σ_k A_k·sin(2π f_k t + φ_k), each phase reduced to one cycle before its
// sine (see sin_of_cycles). For a frequency-response measurement the f_k are chosen on the lines
// of one common period N·T (f_k = m_k / (N T)) so that a DFT over whole periods sees each line
// without leakage. The constructor throws std::invalid_argument on mismatched sizes, an empty
// set, a negative frequency or a non-finite value; it allocates, value() does not and never
// throws.
class MultiSine {
 public:
  explicit MultiSine(const MultiSineConfig& config);

  double value(double t) const noexcept;
  // Peak of |value − offset| over a uniform grid of `samples` points on [0, period): with
  // period the common period of the lines, this approximates the true peak from below.
  double peak(double period, int samples) const;
  // Root mean square of value − offset, sqrt(Σ A_k² / 2), exact when the f_k are distinct and
  // non-zero.
  double rms() const noexcept;
  const MultiSineConfig& config() const noexcept { return config_; }

 private:
  MultiSineConfig config_;
};

// Schroeder's phases for a low crest factor (IEEE Trans. Inf. Theory 16, 1970):
//   φ_k = −2π Σ_{l<k} (k − l)·p_l,   p_l = A_l² / Σ A²   (k, l counted from 1, φ_1 = 0),
// derived for consecutive harmonics f_k = k f_0 with the given amplitudes. For a flat spectrum of
// 5 to 64 harmonics in this sine form the crest factor (peak / rms) is 1.86 to 1.91, against
// sqrt(2n) when all components peak together (3.2 to 11.3). The result is in [0, 2π). Throws
// std::invalid_argument on an empty or all-zero amplitude set; allocates.
std::vector<double> schroeder_phases(const std::vector<double>& amplitudes);

}  // namespace servoflow::sources
