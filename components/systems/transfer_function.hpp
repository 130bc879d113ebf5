#pragma once

#include <complex>
#include <vector>

#include <systems/state_space.hpp>

namespace servoflow::systems {

enum class Domain {
  kContinuous,  // polynomials in s [rad/s]
  kDiscrete,    // polynomials in z, one sample per tick
};

// A single-input single-output rational transfer function num(x)/den(x), coefficients in
// descending powers (MATLAB's tf convention): {1, 3} / {1, 2, 5} is (s + 3)/(s² + 2s + 5). In z,
// the usual z⁻¹ form b0 + b1 z⁻¹ over 1 + a1 z⁻¹ is the same lists; a numerator shorter than the
// denominator means a delay ({1}/{1, −0.5} is 1/(z − 0.5): one sample late).
struct TransferFunction {
  std::vector<double> numerator;
  std::vector<double> denominator;
  Domain domain = Domain::kContinuous;
};

enum class Discretisation {
  kZeroOrderHold,  // exact for an input held over each tick (the default, see discretise)
  kTustin,         // bilinear: keeps the frequency response's shape, warps its axis
};

// num/den at a complex point by Horner's rule (x = s or z as the domain says).
std::complex<double> evaluate(const TransferFunction& tf, std::complex<double> x);
// H(j 2π f) (continuous) or H(e^{j 2π f T}) (discrete, T [s] needed only then).
std::complex<double> frequency_response(const TransferFunction& tf, double frequency_hz,
                                        double sample_period = 0.0);

// A state-space realisation in controllable canonical form: after dividing by the leading
// denominator coefficient, A has −a1..−an in its first row and ones below the diagonal,
// B = e1, C_i = b_i − b0 a_i, D = b0. Exact in exact arithmetic; companion forms grow badly
// conditioned with the order, so keep high orders as cascades. Leading exact zeros are dropped
// from both polynomials. Throws std::invalid_argument on an empty or all-zero denominator, a
// non-finite coefficient, an improper function (numerator degree above the denominator's) or an
// order above kMaxDimension. Allocates.
StateSpaceModel realise(const TransferFunction& tf);

// A discrete model for a block ticking at period T [s]: a discrete tf is realised as it is; a
// continuous one is realised and discretised by zero-order hold (default) or Tustin
// (prewarp_hz as discretise_tustin). ZOH is the default because a block's input is held between
// ticks, so ZOH reproduces the continuous system's sampled response exactly (a plant model or
// an identified transfer function); Tustin suits a filter specified by its frequency response.
// Throws std::invalid_argument as realise() and the discretisations do.
StateSpaceModel discretise(const TransferFunction& tf, double sample_period,
                           Discretisation method = Discretisation::kZeroOrderHold,
                           double prewarp_hz = 0.0);

}  // namespace servoflow::systems
