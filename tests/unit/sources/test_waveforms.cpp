#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include <sources/ramp.hpp>
#include <sources/sine.hpp>
#include <sources/square.hpp>
#include <sources/step.hpp>

namespace {

using namespace servoflow::sources;

constexpr double kPi = 3.14159265358979323846;

TEST(Step, SwitchesAtItsOwnInstant) {
  const Step step({0.5, -1.0, 2.0});
  EXPECT_EQ(step.value(0.0), -1.0);
  EXPECT_EQ(step.value(std::nextafter(0.5, 0.0)), -1.0);
  EXPECT_EQ(step.value(0.5), 2.0);
  EXPECT_EQ(step.value(100.0), 2.0);
  EXPECT_EQ(step.value(std::nan("")), -1.0);
  EXPECT_THROW(Step({0.0, std::nan(""), 1.0}), std::invalid_argument);
}

TEST(Ramp, ContinuousAtTheStartThenLinear) {
  const Ramp ramp({1.0, 3.0, 0.5});
  EXPECT_EQ(ramp.value(0.0), 0.5);
  EXPECT_EQ(ramp.value(1.0), 0.5);
  EXPECT_DOUBLE_EQ(ramp.value(1.25), 0.5 + 0.75);
  EXPECT_DOUBLE_EQ(ramp.value(11.0), 30.5);
  EXPECT_THROW(Ramp({0.0, INFINITY, 0.0}), std::invalid_argument);
}

TEST(Sine, ClosedFormValues) {
  const Sine sine({2.0, 5.0, 0.3, 1.0});
  // Tolerance: the reference's own rounding, about eps·2π f t (the argument reaches 94 rad).
  for (double t : {0.0, 0.013, 0.1, 0.77, 3.0}) {
    EXPECT_NEAR(sine.value(t), 1.0 + 2.0 * std::sin(2 * kPi * 5.0 * t + 0.3), 1e-13);
  }
}

TEST(Sine, PhaseStaysExactOverLongRuns) {
  // t = 10⁶ + 1/4 s at 1 Hz: a quarter cycle after a whole number of cycles, sin = 1. The naive
  // sin(2π f t) is off by up to half an ulp of 2π·10⁶ (4.7e-10) here; the reduced phase is exact.
  const Sine sine({1.0, 1.0, 0.0, 0.0});
  EXPECT_NEAR(sine.value(1e6 + 0.25), 1.0, 1e-15);
  EXPECT_NEAR(sine.value(1e6 + 0.5), 0.0, 1e-15);
  EXPECT_THROW(Sine({1.0, -1.0, 0.0, 0.0}), std::invalid_argument);
}

TEST(Square, LevelsEdgesAndDuty) {
  const Square sq({1.5, 4.0, 0.25, 0.0, 0.5});  // period 0.25 s, high for 62.5 ms
  EXPECT_EQ(sq.value(0.0), 2.0);
  EXPECT_EQ(sq.value(0.0625 - 1e-12), 2.0);
  EXPECT_EQ(sq.value(0.0625), -1.0);
  EXPECT_EQ(sq.value(0.25), 2.0);     // the next rising edge belongs to its instant
  EXPECT_EQ(sq.value(-0.01), -1.0);   // last part of the previous period
  // Fraction of time high over whole periods equals the duty to the grid's resolution.
  int high = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) high += sq.value(2.0 * (i + 0.5) / n) > 0.5 ? 1 : 0;
  EXPECT_NEAR(static_cast<double>(high) / n, 0.25, 1.0 / n);
}

TEST(Square, PhaseShiftsTheWaveLeft) {
  const Square sq({1.0, 1.0, 0.5, kPi, 0.0});  // half a cycle ahead: starts low
  EXPECT_EQ(sq.value(0.1), -1.0);
  EXPECT_EQ(sq.value(0.6), 1.0);
  EXPECT_THROW(Square({1.0, 1.0, 1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(Square({1.0, 0.0, 0.5, 0.0, 0.0}), std::invalid_argument);
}

}  // namespace
