#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include <sources/cycles.hpp>

namespace servoflow::sources {

struct SquareConfig {
  double amplitude = 1.0;     // A [unit]: the wave switches between offset + A and offset − A
  double frequency_hz = 1.0;  // f [Hz], > 0
  double duty = 0.5;          // fraction of each period spent high, in (0, 1)
  double phase = 0.0;         // φ [rad]: shifts the wave left by φ/(2π f)
  double offset = 0.0;        // [unit]
};

// A square wave: with c = f t + φ/(2π) and its fractional part c − ⌊c⌋, the value is
// offset + A while the fraction is < duty and offset − A otherwise. A rising edge (fraction 0)
// therefore belongs to its own instant, like Step. The constructor throws
// std::invalid_argument on a non-positive frequency, a duty outside (0, 1) or a non-finite
// parameter; value() never allocates or throws (a NaN time gives the low level).
class Square {
 public:
  explicit Square(const SquareConfig& config) : config_(config) {
    if (!std::isfinite(config.frequency_hz) || config.frequency_hz <= 0.0) {
      throw std::invalid_argument("Square: frequency_hz must be finite and > 0 (got " +
                                  std::to_string(config.frequency_hz) + ")");
    }
    if (!(config.duty > 0.0 && config.duty < 1.0)) {
      throw std::invalid_argument("Square: duty must be in (0, 1) (got " +
                                  std::to_string(config.duty) + ")");
    }
    if (!std::isfinite(config.amplitude) || !std::isfinite(config.phase) ||
        !std::isfinite(config.offset)) {
      throw std::invalid_argument("Square: amplitude, phase and offset must be finite");
    }
  }

  double value(double t) const noexcept {
    const double cycles = config_.frequency_hz * t + config_.phase / kTwoPi;
    const double fraction = cycles - std::floor(cycles);
    return fraction < config_.duty ? config_.offset + config_.amplitude
                                   : config_.offset - config_.amplitude;
  }
  const SquareConfig& config() const noexcept { return config_; }

 private:
  SquareConfig config_;
};

}  // namespace servoflow::sources
