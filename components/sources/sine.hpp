#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <sources/cycles.hpp>

namespace servoflow::sources {

struct SineConfig {
  double amplitude = 1.0;     // A [unit]
  double frequency_hz = 1.0;  // f [Hz], >= 0
  double phase = 0.0;         // φ [rad]
  double offset = 0.0;        // [unit]
};

// offset + A·sin(2π f t + φ), with the phase reduced to one cycle before the sine so that it does
// not degrade over long runs. The constructor throws std::invalid_argument on a negative or
// non-finite frequency or a non-finite amplitude/phase/offset; value() never allocates or throws
// (a NaN time gives NaN, which the runtime's NaN guard reports).
class Sine {
 public:
  explicit Sine(const SineConfig& config) : config_(config) {
    if (!std::isfinite(config.frequency_hz) || config.frequency_hz < 0.0) {
      throw std::invalid_argument("Sine: frequency_hz must be finite and >= 0 (got " +
                                  std::to_string(config.frequency_hz) + ")");
    }
    if (!std::isfinite(config.amplitude) || !std::isfinite(config.phase) ||
        !std::isfinite(config.offset)) {
      throw std::invalid_argument("Sine: amplitude, phase and offset must be finite");
    }
  }

  double value(double t) const noexcept {
    return config_.offset +
           config_.amplitude * sin_of_cycles(config_.frequency_hz * t, config_.phase);
  }
  const SineConfig& config() const noexcept { return config_; }

 private:
  SineConfig config_;
};

}  // namespace servoflow::sources
