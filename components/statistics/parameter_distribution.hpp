#pragma once

#include <cstdint>
#include <limits>

#include <sources/random_stream.hpp>

namespace servoflow::statistics {

enum class DistributionKind {
  kUniform,     // a + (b - a) u, u uniform on [0, 1)
  kNormal,      // mean a, standard deviation b, optionally truncated to [lower, upper]
  kLogUniform,  // exp of a uniform on [ln a, ln b], 0 < a < b: every decade equally likely
};

// One scalar parameter's distribution in a Monte Carlo study. draw() consumes the stream in a
// fixed way (uniform, log-uniform: one uniform; normal: RandomStream's polar method, repeated
// while a truncated draw falls outside the bounds), so a seed fixes every value. Checks are the
// caller's (valid() says what is wrong); draw() never allocates or throws.
struct Distribution {
  DistributionKind kind = DistributionKind::kUniform;
  double a = 0.0;  // uniform, log-uniform: lower end; normal: mean
  double b = 1.0;  // uniform, log-uniform: upper end; normal: standard deviation
  double lower = -std::numeric_limits<double>::infinity();  // normal only: truncation
  double upper = std::numeric_limits<double>::infinity();

  static Distribution uniform(double from, double to) { return {DistributionKind::kUniform, from, to}; }
  static Distribution normal(double mean, double std) { return {DistributionKind::kNormal, mean, std}; }
  static Distribution log_uniform(double from, double to) { return {DistributionKind::kLogUniform, from, to}; }

  // "" when the parameters make sense, else what is wrong ("std must be > 0", ...).
  const char* invalid() const;
  // Probability that an untruncated normal draw lies in [lower, upper] (1 for the others).
  double kept_mass() const;
  double mean() const;      // closed forms, truncation included
  double variance() const;
  double draw(sources::RandomStream& stream) const;
};

// A normal truncated to bounds holding less than this probability is refused: rejection would
// need more than 100 draws per value on average.
constexpr double kMinKeptMass = 0.01;

// The seed of sample `index` of a study seeded `seed`: splitmix64 of both, so every sample has its
// own stream. A sample's values then depend on (seed, index) only: a run can be redone alone, and
// the first N samples of a larger study are those of the smaller one.
std::uint64_t sample_seed(std::uint64_t seed, std::uint64_t index);

}  // namespace servoflow::statistics
