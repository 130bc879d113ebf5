#pragma once

#include <complex>
#include <vector>

namespace servoflow::identification {

struct MultisineResponseConfig {
  double sample_period = 1e-3;  // T [s] of the recorded samples (uniform)
  int period_samples = 1000;    // N: samples in one period of the excitation
  int skip_periods = 1;         // whole periods dropped at the start (the transient)
  std::vector<double> line_frequencies_hz;  // each m/(N T) with 1 <= m < N/2
};

struct LineEstimate {
  double frequency_hz = 0.0;
  int bin = 0;                                 // m: the line's DFT bin in one period
  std::complex<double> response;               // Ĥ = mean_p Y_p / mean_p U_p
  std::complex<double> input_spectrum;         // mean_p U_p / (N/2): the input's complex amplitude
  double standard_error = 0.0;                 // of Ĥ, from the period-to-period scatter
  double coherence = 1.0;                      // |Σ Y U*|² / (Σ|U|² Σ|Y|²) over the periods
};

// The empirical frequency response from an input u and an output y sampled together while a
// periodic excitation (a multi-sine whose lines sit on the DFT bins of its period N·T) drove the
// system. After the skipped periods, each of the P remaining whole periods p gives the DFT
// U_p(m), Y_p(m) at each line m; the estimate is Ĥ = Ȳ/Ū (averaging the spectra before dividing
// removes output noise without the bias of averaging ratios). Because the excitation is periodic
// and each window holds whole periods, there is no leakage and no window; a chirp's H1 estimate
// S_yu/S_uu would need a window and trade bias for variance. With P >= 2 the standard error is
//   σ(Ĥ) = sqrt((σ²_Y − 2 Re(Ĥ* σ_YU) + |Ĥ|² σ²_U) / P) / |Ū|
// (first-order propagation of the sample (co)variances of Y_p, U_p over the periods), and the
// coherence tends to |H U|²/(|H U|² + σ²_noise) for output noise (1 without noise, and
// trivially 1 for P = 1, where the standard error is reported as NaN). Samples after the last
// whole period are ignored. Allocates; throws std::invalid_argument on mismatched lengths, fewer
// than one whole period after the skipped ones, a line not on a bin (|f N T − m| > 1e-6) or
// outside 1..N/2−1, or an input with no energy at a line.
std::vector<LineEstimate> estimate_multisine_response(const std::vector<double>& u,
                                                      const std::vector<double>& y,
                                                      const MultisineResponseConfig& config);

// The frequencies m/(N T) of the bins m (the lines a multi-sine for the estimate above uses).
std::vector<double> line_frequencies(double sample_period, int period_samples,
                                     const std::vector<int>& bins);

}  // namespace servoflow::identification
