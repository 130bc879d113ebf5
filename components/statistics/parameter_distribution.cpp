#include <statistics/parameter_distribution.hpp>

#include <algorithm>
#include <cmath>

namespace servoflow::statistics {

namespace {

constexpr double kInvSqrt2 = 0.70710678118654752440;
constexpr double kInvSqrt2Pi = 0.39894228040143267794;

double phi(double x) { return std::isinf(x) ? 0.0 : kInvSqrt2Pi * std::exp(-0.5 * x * x); }
double cdf(double x) { return 0.5 * std::erfc(-x * kInvSqrt2); }

// Standardised bounds of a truncated normal; alpha*phi(alpha) is 0 at infinity.
struct Standardised {
  double alpha, beta, z;
};
Standardised standardised(const Distribution& d) {
  const double alpha = (d.lower - d.a) / d.b, beta = (d.upper - d.a) / d.b;
  return {alpha, beta, cdf(beta) - cdf(alpha)};
}
double x_phi(double x) { return std::isinf(x) ? 0.0 : x * phi(x); }

}  // namespace

const char* Distribution::invalid() const {
  if (!std::isfinite(a) || !std::isfinite(b)) return "its parameters must be finite numbers";
  switch (kind) {
    case DistributionKind::kUniform:
      return a < b ? "" : "needs from < to";
    case DistributionKind::kLogUniform:
      if (!(a > 0.0)) return "needs from > 0 (a log-uniform draws exp of a uniform on [ln from, ln to])";
      return a < b ? "" : "needs from < to";
    case DistributionKind::kNormal:
      if (!(b > 0.0)) return "needs std > 0";
      if (std::isnan(lower) || std::isnan(upper) || !(lower < upper)) return "needs min < max";
      if (kept_mass() < kMinKeptMass) return "its min..max keep less than 1 % of the normal's probability";
      return "";
  }
  return "unknown distribution";
}

double Distribution::kept_mass() const {
  if (kind != DistributionKind::kNormal) return 1.0;
  return standardised(*this).z;
}

double Distribution::mean() const {
  switch (kind) {
    case DistributionKind::kUniform: return 0.5 * (a + b);
    case DistributionKind::kLogUniform: return (b - a) / (std::log(b) - std::log(a));
    case DistributionKind::kNormal: {
      const Standardised s = standardised(*this);
      return a + b * (phi(s.alpha) - phi(s.beta)) / s.z;
    }
  }
  return 0.0;
}

double Distribution::variance() const {
  switch (kind) {
    case DistributionKind::kUniform: return (b - a) * (b - a) / 12.0;
    case DistributionKind::kLogUniform: {
      const double l = std::log(b) - std::log(a), m = mean();
      return (b * b - a * a) / (2.0 * l) - m * m;
    }
    case DistributionKind::kNormal: {
      const Standardised s = standardised(*this);
      const double r = (phi(s.alpha) - phi(s.beta)) / s.z;
      return b * b * (1.0 + (x_phi(s.alpha) - x_phi(s.beta)) / s.z - r * r);
    }
  }
  return 0.0;
}

double Distribution::draw(sources::RandomStream& stream) const {
  switch (kind) {
    case DistributionKind::kUniform:
      return a + (b - a) * stream.uniform();
    case DistributionKind::kLogUniform: {
      const double la = std::log(a), lb = std::log(b);
      return std::clamp(std::exp(la + (lb - la) * stream.uniform()), a, b);  // exp may round past b
    }
    case DistributionKind::kNormal:
      for (;;) {
        const double x = a + b * stream.gaussian();
        if (x >= lower && x <= upper) return x;
      }
  }
  return a;
}

std::uint64_t sample_seed(std::uint64_t seed, std::uint64_t index) {
  auto mix = [](std::uint64_t z) {  // splitmix64's finaliser
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  };
  return mix(mix(seed + 0x9e3779b97f4a7c15ull) + 0x9e3779b97f4a7c15ull * (index + 1));
}

}  // namespace servoflow::statistics
