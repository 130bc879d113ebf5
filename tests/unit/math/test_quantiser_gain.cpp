#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <math/gain.hpp>
#include <math/quantiser.hpp>

namespace {

using namespace servoflow::math;

double q(double x, Rounding r, double interval = 0.5, double offset = 0.0) {
  return Quantiser({interval, offset, r}).quantise(x);
}

TEST(Quantiser, RoundingRulesOnTiesAndNegatives) {
  // interval 0.5: 1.25 is exactly 2.5 intervals, a tie.
  EXPECT_EQ(q(1.25, Rounding::kNearestTiesAway), 1.5);
  EXPECT_EQ(q(-1.25, Rounding::kNearestTiesAway), -1.5);
  EXPECT_EQ(q(1.25, Rounding::kNearestTiesEven), 1.0);
  EXPECT_EQ(q(1.75, Rounding::kNearestTiesEven), 2.0);
  EXPECT_EQ(q(-1.25, Rounding::kNearestTiesEven), -1.0);
  EXPECT_EQ(q(-0.01, Rounding::kFloor), -0.5);
  EXPECT_EQ(q(-0.01, Rounding::kTowardZero), 0.0);
  EXPECT_EQ(q(0.74, Rounding::kNearestTiesAway), 0.5);
  EXPECT_EQ(q(0.76, Rounding::kNearestTiesEven), 1.0);
  // Offset levels o + n q.
  EXPECT_EQ(q(0.3, Rounding::kNearestTiesAway, 1.0, 0.1), 0.1);
  EXPECT_EQ(Quantiser({1.0, 0.0, Rounding::kFloor}).level(-2.5), -3.0);
}

TEST(Quantiser, ErrorIsBoundedByTheRule) {
  for (Rounding r : {Rounding::kNearestTiesAway, Rounding::kNearestTiesEven, Rounding::kFloor,
                     Rounding::kTowardZero}) {
    const Quantiser quant({0.01, 0.0, r});
    const bool nearest = r == Rounding::kNearestTiesAway || r == Rounding::kNearestTiesEven;
    for (double x = -3.0; x < 3.0; x += 0.000731) {
      const double e = x - quant.quantise(x);
      if (nearest) {
        EXPECT_LE(std::abs(e), 0.005 + 1e-15);
      }
      if (r == Rounding::kFloor) {
        EXPECT_TRUE(e >= -1e-15 && e < 0.01 + 1e-15);
      }
      if (r == Rounding::kTowardZero) {
        EXPECT_LT(std::abs(e), 0.01 + 1e-15);
      }
    }
  }
  EXPECT_TRUE(std::isnan(q(std::nan(""), Rounding::kFloor)));
  EXPECT_EQ(q(1e300, Rounding::kNearestTiesEven, 1.0), 1e300);
  EXPECT_THROW(Quantiser({0.0, 0.0, Rounding::kFloor}), std::invalid_argument);
}

TEST(Gain, PerChannelAndMatrix) {
  const Gain diag = Gain::per_channel(Eigen::Vector3d(2.0, -1.0, 0.5));
  Eigen::Vector3d y;
  diag.apply(Eigen::Vector3d(1.0, 2.0, 3.0), y);
  EXPECT_EQ(y, Eigen::Vector3d(2.0, -2.0, 1.5));
  EXPECT_EQ(diag.inputs(), 3);
  EXPECT_EQ(diag.as_matrix(), Eigen::Vector3d(2.0, -1.0, 0.5).asDiagonal().toDenseMatrix());

  Eigen::MatrixXd k(2, 3);
  k << 1, 2, 3, 4, 5, 6;
  const Gain m = Gain::matrix(k);
  ChannelVector out(2);
  m.apply(Eigen::Vector3d(1.0, 0.0, -1.0), out);
  EXPECT_EQ(out, Eigen::Vector2d(-2.0, -2.0));
  EXPECT_EQ(m.inputs(), 3);
  EXPECT_EQ(m.outputs(), 2);
  EXPECT_THROW(Gain::matrix(Eigen::MatrixXd::Ones(17, 2)), std::invalid_argument);
  EXPECT_THROW(Gain::per_channel(Eigen::VectorXd(0)), std::invalid_argument);
  k(1, 1) = std::nan("");
  EXPECT_THROW(Gain::matrix(k), std::invalid_argument);
}

}  // namespace
