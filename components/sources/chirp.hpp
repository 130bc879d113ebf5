#pragma once

namespace servoflow::sources {

enum class ChirpSweep {
  kLinear,       // f(τ) = f0 + (f1 − f0)·τ/T
  kLogarithmic,  // f(τ) = f0·(f1/f0)^(τ/T): equal time per decade
};

struct ChirpConfig {
  double amplitude = 1.0;  // A [unit]
  double start_hz = 1.0;   // f0 [Hz], >= 0 (> 0 for a logarithmic sweep)
  double end_hz = 10.0;    // f1 [Hz], >= 0 (> 0 for a logarithmic sweep); f1 < f0 sweeps down
  double duration = 10.0;  // T [s], > 0: the sweep runs over start_time <= t <= start_time + T
  double start_time = 0.0;  // [s]
  double phase = 0.0;       // φ [rad] at the start of the sweep
  double offset = 0.0;      // [unit]
  ChirpSweep sweep = ChirpSweep::kLinear;
};

// A swept sine offset + A·sin(2π c(τ) + φ), τ = t − start_time, with the exact instantaneous
// phase c(τ) [cycles] = ∫₀^τ f(s) ds:
//   linear:      c(τ) = f0 τ + (f1 − f0) τ² / (2T)
//   logarithmic: c(τ) = f0 T (k^(τ/T) − 1) / ln k,  k = f1/f0   (c = f0 τ when k = 1)
// so the instantaneous frequency dc/dτ is f(τ) exactly. Before the start the output holds its
// start value offset + A·sin φ; after the end the frequency stays f1 with a continuous phase
// (a sine at f1). The constructor throws std::invalid_argument on a bad configuration;
// value(), cycles() and frequency() never allocate or throw. Times in s, frequencies in Hz.
class Chirp {
 public:
  explicit Chirp(const ChirpConfig& config);

  double value(double t) const noexcept;
  // The phase c [cycles] reached at time t (0 before the start), without φ.
  double cycles(double t) const noexcept;
  // The instantaneous frequency dc/dt [Hz] at t (f0 before the start, f1 after the end).
  double frequency(double t) const noexcept;
  const ChirpConfig& config() const noexcept { return config_; }

 private:
  double sweep_cycles(double tau) const noexcept;  // 0 <= τ <= T

  ChirpConfig config_;
  double log_ratio_ = 0.0;   // ln(f1/f0), logarithmic only
  double end_cycles_ = 0.0;  // c(T)
};

}  // namespace servoflow::sources
