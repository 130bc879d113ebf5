#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <sources/random_stream.hpp>

namespace servoflow::sources {

struct UniformNoiseConfig {
  double lower = -1.0;     // [unit]
  double upper = 1.0;      // [unit], > lower
  std::uint64_t seed = 1;  // the same seed gives the same sequence on every machine
};

// White noise uniform on [lower, upper] (upper itself only by rounding): one independent sample
// per call of next(), mean (lower + upper)/2, variance (upper − lower)²/12. A block draws once per
// step (and per channel, in channel order), so a lockstep run is reproducible. The constructor
// throws std::invalid_argument on non-finite or unordered bounds; next() never allocates or
// throws.
class UniformNoise {
 public:
  explicit UniformNoise(const UniformNoiseConfig& config) : config_(config), stream_(config.seed) {
    if (!std::isfinite(config.lower) || !std::isfinite(config.upper) ||
        !(config.lower < config.upper)) {
      throw std::invalid_argument("UniformNoise: needs finite lower < upper (got " +
                                  std::to_string(config.lower) + ", " +
                                  std::to_string(config.upper) + ")");
    }
  }

  double next() noexcept {
    return config_.lower + (config_.upper - config_.lower) * stream_.uniform();
  }
  void reset() noexcept { stream_.reseed(config_.seed); }
  const UniformNoiseConfig& config() const noexcept { return config_; }

 private:
  UniformNoiseConfig config_;
  RandomStream stream_;
};

struct GaussianNoiseConfig {
  double mean = 0.0;       // [unit]
  double stddev = 1.0;     // σ [unit] per sample, >= 0
  std::uint64_t seed = 1;  // the same seed gives the same sequence on every machine
};

// Discrete white Gaussian noise, mean + σ·n with n from RandomStream::gaussian(): each sample is
// independent with variance σ² (σ is per sample, not a spectral density: sampled at rate fs it
// has a one-sided density 2σ²/fs). The constructor throws std::invalid_argument on a non-finite
// mean or a negative or non-finite σ; next() never allocates or throws.
class GaussianNoise {
 public:
  explicit GaussianNoise(const GaussianNoiseConfig& config)
      : config_(config), stream_(config.seed) {
    if (!std::isfinite(config.mean) || !std::isfinite(config.stddev) || config.stddev < 0.0) {
      throw std::invalid_argument("GaussianNoise: needs a finite mean and a finite stddev >= 0 "
                                  "(got " + std::to_string(config.mean) + ", " +
                                  std::to_string(config.stddev) + ")");
    }
  }

  double next() noexcept { return config_.mean + config_.stddev * stream_.gaussian(); }
  void reset() noexcept { stream_.reseed(config_.seed); }
  const GaussianNoiseConfig& config() const noexcept { return config_; }

 private:
  GaussianNoiseConfig config_;
  RandomStream stream_;
};

}  // namespace servoflow::sources
