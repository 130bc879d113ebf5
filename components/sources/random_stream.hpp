#pragma once

#include <cstdint>
#include <random>

namespace servoflow::sources {

// A reproducible stream of random numbers: std::mt19937_64 (whose output sequence for a given
// seed the C++ standard fixes exactly) with this project's own distributions, because the
// standard library's std::uniform_real_distribution / std::normal_distribution algorithms differ
// between implementations. uniform() takes the top 53 bits of one draw: k·2⁻⁵³, k in [0, 2⁵³),
// every value exact. gaussian() is Marsaglia's polar method (two uniforms in (−1, 1), rejected
// outside the unit disc, sqrt(−2 ln s / s)), which returns two normals per accepted pair; the
// second is kept for the next call. The uniforms are bit-identical on every platform; the normals
// also use std::log and std::sqrt: sqrt is exact by IEEE 754, log is not, so the normals are
// bit-identical wherever the C library's log returns the same value (the same libm) and may
// otherwise differ in the last bits. No allocation; nothing throws. Not thread-safe.
class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) noexcept : engine_(seed) {}

  void reseed(std::uint64_t seed) noexcept {
    engine_.seed(seed);
    has_spare_ = false;
  }
  // Uniform on [0, 1).
  double uniform() noexcept { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal (mean 0, variance 1).
  double gaussian() noexcept;
  std::uint64_t raw() noexcept { return engine_(); }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace servoflow::sources
