#pragma once

#include <cmath>

namespace servoflow::sources {

inline constexpr double kTwoPi = 6.28318530717958647692;

// sin(2π·cycles + phase) with the whole cycles removed first: 2π·cycles itself would lose the
// fractional part for long runs (after 10⁶ cycles a double keeps ~1e-10 of a cycle, 2π·cycles
// rounded as one number keeps less), so the phase stays accurate for any t.
inline double sin_of_cycles(double cycles, double phase) noexcept {
  const double fraction = cycles - std::floor(cycles);
  return std::sin(kTwoPi * fraction + phase);
}

}  // namespace servoflow::sources
