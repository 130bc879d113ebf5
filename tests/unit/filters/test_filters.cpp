#include <cmath>
#include <complex>
#include <functional>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <filters/analog_filter.hpp>
#include <filters/biquad.hpp>
#include <filters/digital_filter.hpp>

#include "../kinematics/alloc_counter.hpp"

namespace {

using namespace servoflow::filters;
using Complex = std::complex<double>;
using Analog = std::function<Complex(double /*ω rad/s*/)>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 1e-3;  // 1 kHz
const Complex kJ(0.0, 1.0);

// The analog frequency whose response the Tustin filter (constant K) shows at f [Hz].
double warped_omega(double k, double f) { return k * std::tan(kPi * f * kT); }

// The discrete response at the prewarp frequency equals the closed-form analog one to 1e-12
// (relative, or absolute below |H| = 0.1: a full notch's zero comes out as ~1e-14), and at every
// other frequency it equals the analog one at the warped frequency.
void expect_tustin_response(const DigitalFilter& d, const Analog& analog, double prewarp_hz) {
  const double k = tustin_constant(kT, prewarp_hz);
  const Complex at_prewarp = analog(2 * kPi * prewarp_hz);
  EXPECT_LE(std::abs(d.frequency_response(prewarp_hz) - at_prewarp),
            1e-12 * std::max(std::abs(at_prewarp), 0.1))
      << "prewarp " << prewarp_hz;
  for (double f : {0.5, 3.0, 17.0, 60.0, 123.0, 250.0, 333.0, 480.0, 499.0}) {
    const Complex expected = analog(warped_omega(k, f));
    EXPECT_LE(std::abs(d.frequency_response(f) - expected),
              1e-12 * std::max(std::abs(expected), 1e-3))
        << f << " Hz";
  }
}

TEST(Filters, FirstOrderResponsesAreTheBilinearMapOfTheClosedForms) {
  const double fc = 40.0, wc = 2 * kPi * fc;
  expect_tustin_response(discretise(first_order_low_pass(fc), kT, fc),
                         [&](double w) { return wc / (kJ * w + wc); }, fc);
  expect_tustin_response(discretise(first_order_high_pass(fc), kT, fc),
                         [&](double w) { return kJ * w / (kJ * w + wc); }, fc);
  // Without prewarping the match at fc is off by the warping, tan(π fc T)/(π fc T) − 1 = 1.7 %.
  const DigitalFilter plain = discretise(first_order_low_pass(fc), kT, 0.0);
  EXPECT_GT(std::abs(std::abs(plain.frequency_response(fc)) - std::sqrt(0.5)), 1e-3);
}

TEST(Filters, SecondOrderResponses) {
  const double fn = 25.0, wn = 2 * kPi * fn, zeta = 0.3;
  auto den = [&](double w) { return -w * w + 2 * zeta * wn * kJ * w + wn * wn; };
  expect_tustin_response(discretise(second_order_low_pass(fn, zeta), kT, fn),
                         [&](double w) { return wn * wn / den(w); }, fn);
  expect_tustin_response(discretise(second_order_high_pass(fn, zeta), kT, fn),
                         [&](double w) { return -w * w / den(w); }, fn);
  // At ωn the low-pass is 1/(2jζ): gain 1/(2ζ), phase −90°, exactly after prewarping.
  const Complex h = discretise(second_order_low_pass(fn, zeta), kT, fn).frequency_response(fn);
  EXPECT_NEAR(std::abs(h), 1 / (2 * zeta), 1e-12);
  EXPECT_NEAR(std::arg(h), -kPi / 2, 1e-12);
}

TEST(Filters, StepResponseOfTheFirstOrderLowPass) {
  // H(z) = b0 (1 + z⁻¹)/(1 − p z⁻¹), p = (K − ωc)/(K + ωc), b0 = ωc/(K + ωc): the unit step
  // gives y[n] = 1 − (1 − b0) pⁿ exactly.
  const double fc = 10.0, wc = 2 * kPi * fc, k = tustin_constant(kT, fc);
  DigitalFilter d = discretise(first_order_low_pass(fc), kT, fc);
  const double p = (k - wc) / (k + wc), b0 = wc / (k + wc);
  for (int n = 0; n < 2000; ++n) {
    EXPECT_NEAR(d.step(1.0), 1.0 - (1.0 - b0) * std::pow(p, n), 1e-14) << n;
  }
  // And it tracks the continuous 1 − e^{−ωc t} to O((ωc T)²): within 2e-3 here.
  d.reset();
  for (int n = 0; n < 300; ++n) {
    EXPECT_NEAR(d.step(1.0), 1.0 - std::exp(-wc * (n + 0.5) * kT), 2e-3) << n;
  }
}

TEST(Filters, SecondOrderStepOvershootApproachesTheClosedForm) {
  // Continuous overshoot exp(−πζ/√(1−ζ²)); Tustin's error is O((ωn T)²) = O(1e-3) at
  // fn/fs = 1/200 (measured 6e-5, bound (ωn T)²/4).
  const double zeta = 0.2;
  DigitalFilter d = discretise(second_order_low_pass(5.0, zeta), kT, 5.0);
  double peak = 0.0;
  for (int n = 0; n < 1000; ++n) peak = std::max(peak, d.step(1.0));
  const double wt = 2 * kPi * 5.0 * kT;
  EXPECT_NEAR(peak - 1.0, std::exp(-kPi * zeta / std::sqrt(1 - zeta * zeta)), wt * wt / 4);
  for (int n = 0; n < 5000; ++n) d.step(1.0);
  EXPECT_NEAR(d.step(1.0), 1.0, 1e-12);
}

TEST(Filters, DcGainsArePreservedExactly) {
  EXPECT_NEAR(discretise(first_order_low_pass(30.0), kT, 30.0).dc_gain(), 1.0, 1e-14);
  EXPECT_NEAR(discretise(first_order_high_pass(30.0), kT, 30.0).dc_gain(), 0.0, 1e-14);
  EXPECT_NEAR(discretise(notch(50.0, 5.0, 0.0), kT, 50.0).dc_gain(), 1.0, 1e-14);
  EXPECT_NEAR(discretise(lead_lag(3.0, 5.0, 50.0), kT, 15.8).dc_gain(), 3.0, 1e-13);
  EXPECT_NEAR(discretise(butterworth_low_pass(7, 80.0), kT, 80.0).dc_gain(), 1.0, 1e-13);
  EXPECT_NEAR(discretise(butterworth_high_pass(4, 80.0), kT, 80.0).dc_gain(), 0.0, 1e-13);
}

TEST(Filters, ButterworthIsMinus3DbAtTheCutoffAndMonotonic) {
  const double fc = 60.0;
  for (int order = 1; order <= 10; ++order) {
    const DigitalFilter lp = discretise(butterworth_low_pass(order, fc), kT, fc);
    const DigitalFilter hp = discretise(butterworth_high_pass(order, fc), kT, fc);
    EXPECT_NEAR(std::abs(lp.frequency_response(fc)), std::sqrt(0.5), 1e-12) << order;
    EXPECT_NEAR(std::abs(hp.frequency_response(fc)), std::sqrt(0.5), 1e-12) << order;
    // |H|² = 1/(1 + (ω/ωc)^(2N)) on the warped axis.
    const double k = tustin_constant(kT, fc), wc = 2 * kPi * fc;
    double previous_lp = 2.0, previous_hp = -1.0;
    for (int i = 1; i < 1000; ++i) {
      const double f = 0.5 * i;  // up to 499.5 Hz
      const double r = std::pow(warped_omega(k, f) / wc, 2 * order);
      const double mag_lp = std::abs(lp.frequency_response(f));
      const double mag_hp = std::abs(hp.frequency_response(f));
      EXPECT_NEAR(mag_lp, 1 / std::sqrt(1 + r), 1e-11) << order << " " << f;
      EXPECT_NEAR(mag_hp, std::sqrt(r / (1 + r)), 1e-11) << order << " " << f;
      // Monotonic to rounding: in the pass band a high order's |H| is 1 to within a few 1e-15,
      // the rounding of evaluating N/2 sections.
      EXPECT_LE(mag_lp, previous_lp + 1e-14) << order << " " << f;
      EXPECT_GE(mag_hp, previous_hp - 1e-14) << order << " " << f;
      previous_lp = mag_lp;
      previous_hp = mag_hp;
    }
    EXPECT_LT(std::abs(lp.frequency_response(500.0)), 1e-12);  // s = ∞ ↦ z = −1
    EXPECT_EQ(lp.sections().size(), static_cast<std::size_t>((order + 1) / 2));
  }
}

TEST(Filters, NotchDepthAndBandwidth) {
  const double f0 = 50.0, q = 4.0, w0 = 2 * kPi * f0;
  for (double depth : {0.0, 0.1, 0.5}) {
    const DigitalFilter d = discretise(notch(f0, q, depth), kT, f0);
    EXPECT_NEAR(std::abs(d.frequency_response(f0)), depth, 1e-12) << depth;
    const double z = 0.5 / q;
    const auto analog = [&](double w) {
      return (-w * w + 2 * depth * z * w0 * kJ * w + w0 * w0) /
             (-w * w + 2 * z * w0 * kJ * w + w0 * w0);
    };
    expect_tustin_response(d, analog, f0);
  }
  // Full notch: −3 dB at ω0 (sqrt(1 + 1/(4Q²)) ∓ 1/(2Q)), a band ω0/Q wide, seen by the discrete
  // filter at the frequencies that warp onto them.
  const DigitalFilter d = discretise(notch(f0, q, 0.0), kT, f0);
  const double k = tustin_constant(kT, f0);
  for (double sign : {-1.0, 1.0}) {
    const double w = w0 * (std::sqrt(1 + 1 / (4 * q * q)) + sign / (2 * q));
    const double f = std::atan(w / k) / (kPi * kT);
    EXPECT_NEAR(std::abs(d.frequency_response(f)), std::sqrt(0.5), 1e-12);
  }
}

TEST(Filters, LeadLagMaximumPhase) {
  const double fz = 5.0, fp = 50.0, fm = std::sqrt(fz * fp), alpha = fp / fz;
  const DigitalFilter d = discretise(lead_lag(2.0, fz, fp), kT, fm);
  const double phase_max = std::asin((alpha - 1) / (alpha + 1));
  EXPECT_NEAR(std::arg(d.frequency_response(fm)), phase_max, 1e-12);
  EXPECT_NEAR(std::abs(d.frequency_response(fm)), 2.0 * std::sqrt(alpha), 1e-11);
  EXPECT_LT(std::arg(d.frequency_response(fm * 0.99)), phase_max);
  EXPECT_LT(std::arg(d.frequency_response(fm * 1.01)), phase_max);
  const double wz = 2 * kPi * fz, wp = 2 * kPi * fp;
  const auto analog = [&](double w) { return 2.0 * (1.0 + kJ * w / wz) / (1.0 + kJ * w / wp); };
  expect_tustin_response(d, analog, fm);
}

TEST(Filters, SteadyStateStartsAtTheDcEquilibrium) {
  std::vector<DigitalFilter> filters = {
      discretise(butterworth_low_pass(5, 30.0), kT, 30.0),
      discretise(second_order_high_pass(10.0, 0.5), kT, 10.0),
      discretise(notch(50.0, 2.0, 0.2), kT, 50.0),
      discretise(lead_lag(-1.5, 20.0, 2.0), kT, 6.3),
  };
  for (DigitalFilter& d : filters) {
    ASSERT_TRUE(d.set_steady_state(2.5));
    for (int n = 0; n < 100; ++n) EXPECT_NEAR(d.step(2.5), 2.5 * d.dc_gain(), 1e-12);
    d.reset();
    for (int n = 0; n < 5; ++n) EXPECT_EQ(d.step(0.0), 0.0);
  }
  // An integrator (pole at z = 1) has no equilibrium.
  DigitalFilter integrator({BiquadCoefficients{1.0, 0.0, 0.0, -1.0, 0.0}}, kT);
  EXPECT_FALSE(integrator.set_steady_state(1.0));
}

TEST(Filters, NanInputLeavesNoTrace) {
  DigitalFilter a = discretise(butterworth_low_pass(4, 20.0), kT, 20.0);
  DigitalFilter b = a;
  for (int n = 0; n < 50; ++n) {
    const double x = std::sin(0.1 * n);
    if (n == 20) {
      EXPECT_TRUE(std::isnan(a.step(std::nan(""))));
    }
    EXPECT_EQ(a.step(x), b.step(x));
  }
}

TEST(Filters, BadDesignsThrow) {
  EXPECT_THROW(tustin_constant(kT, 500.0), std::invalid_argument);  // at Nyquist
  EXPECT_THROW(tustin_constant(0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(butterworth_low_pass(0, 10.0), std::invalid_argument);
  EXPECT_THROW(butterworth_low_pass(17, 10.0), std::invalid_argument);
  EXPECT_THROW(first_order_low_pass(-1.0), std::invalid_argument);
  EXPECT_THROW(notch(50.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(lead_lag(0.0, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(tustin(AnalogSection{1.0, 0.0, 0.0, 0.0, 1.0, 1.0}, 2000.0), std::invalid_argument);
}

TEST(Filters, StepDoesNotAllocate) {
  DigitalFilter d = discretise(butterworth_low_pass(8, 20.0), kT, 20.0);
  servoflow_test::AllocationCounter counter;
  double sum = 0.0;
  for (int n = 0; n < 1000; ++n) sum += d.step(1.0);
  d.set_steady_state(1.0);
  d.reset();
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(sum, 0.0);
}

}  // namespace
