#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include <trajectory/cosine_profile.hpp>

namespace {

using servoflow::trajectory::CosineProfile;
using servoflow::trajectory::CosineProfileConfig;

constexpr double kPi = 3.14159265358979323846;

CosineProfile paper_profile() {
  // Two-link paper: a = 0.5 rad, T = 1 s.
  return CosineProfile(CosineProfileConfig{0.5, 1.0, 0.0, 0.0});
}

TEST(CosineProfile, EndpointsAndMidpointMatchThePaperFormula) {
  const auto p = paper_profile();
  EXPECT_DOUBLE_EQ(p.sample(0.0).position, 0.0);
  EXPECT_DOUBLE_EQ(p.sample(0.0).velocity, 0.0);
  EXPECT_NEAR(p.sample(0.5).position, 0.5, 1e-15);
  EXPECT_NEAR(p.sample(1.0).position, 1.0, 1e-15);
  // Peak velocity a·π/T at T/2.
  EXPECT_NEAR(p.sample(0.5).velocity, 0.5 * kPi, 1e-14);
  EXPECT_NEAR(p.sample(0.5).acceleration, 0.0, 1e-14);
  // The acceleration steps at the ends of the cosine profile: ±a·π²/T² ≈ ±4.93 rad/s².
  EXPECT_NEAR(p.sample(0.0).acceleration, 4.934802200544679, 1e-12);
  EXPECT_NEAR(p.sample(1.0).acceleration, -4.934802200544679, 1e-12);
  EXPECT_NEAR(p.sample(0.25).position, 0.5 - 0.5 * std::sqrt(0.5), 1e-15);
}

TEST(CosineProfile, HeldBeforeStartAndAfterEnd) {
  const auto p = paper_profile();
  for (double t : {-1.0, -1e-9}) {
    const auto s = p.sample(t);
    EXPECT_EQ(s.position, 0.0);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
  for (double t : {1.0 + 1e-9, 1.5, 2.0, 100.0}) {
    const auto s = p.sample(t);
    EXPECT_DOUBLE_EQ(s.position, 1.0);
    EXPECT_EQ(s.velocity, 0.0);
    EXPECT_EQ(s.acceleration, 0.0);
  }
  EXPECT_DOUBLE_EQ(p.final_position(), 1.0);
}

TEST(CosineProfile, DerivativesAgreeWithCentralDifferences) {
  const CosineProfile p(CosineProfileConfig{0.3, 0.7, 0.2, -0.1});
  const double h = 1e-5;
  for (double t = 0.21; t < 0.89; t += 0.037) {
    const auto s = p.sample(t);
    const double v_fd = (p.sample(t + h).position - p.sample(t - h).position) / (2 * h);
    const double a_fd = (p.sample(t + h).velocity - p.sample(t - h).velocity) / (2 * h);
    EXPECT_NEAR(s.velocity, v_fd, 1e-8) << "t=" << t;
    EXPECT_NEAR(s.acceleration, a_fd, 1e-7) << "t=" << t;
  }
}

// The jerk feeds the hybrid controller's feedforward and dτ/dt: check it against a central
// difference of the acceleration, its closed-form peak −a(π/T)³ at the midpoint, and that it is
// 0 where the profile is held.
TEST(CosineProfile, JerkAgreesWithCentralDifferenceAndClosedForm) {
  const CosineProfile p(CosineProfileConfig{0.3, 0.7, 0.2, -0.1});
  const double h = 1e-5;
  for (double t = 0.21; t < 0.89; t += 0.037) {
    const double j_fd = (p.sample(t + h).acceleration - p.sample(t - h).acceleration) / (2 * h);
    EXPECT_NEAR(p.sample(t).jerk, j_fd, 1e-5 * (1.0 + std::abs(j_fd))) << "t=" << t;
  }
  const auto paper = paper_profile();
  EXPECT_NEAR(paper.sample(0.5).jerk, -0.5 * kPi * kPi * kPi, 1e-12);  // -15.50 rad/s³
  EXPECT_NEAR(paper.sample(0.0).jerk, 0.0, 1e-15);
  EXPECT_EQ(paper.sample(-0.1).jerk, 0.0);
  EXPECT_EQ(paper.sample(1.5).jerk, 0.0);
}

TEST(CosineProfile, StartTimeAndOffsetShiftTheCurve) {
  const auto base = paper_profile();
  const CosineProfile shifted(CosineProfileConfig{0.5, 1.0, 2.5, 0.25});
  EXPECT_DOUBLE_EQ(shifted.sample(2.0).position, 0.25);
  EXPECT_DOUBLE_EQ(shifted.final_position(), 1.25);
  EXPECT_DOUBLE_EQ(shifted.end_time(), 3.5);
  for (double t = 0.0; t <= 1.0; t += 0.125) {
    EXPECT_NEAR(shifted.sample(t + 2.5).position, base.sample(t).position + 0.25, 1e-14);
    EXPECT_NEAR(shifted.sample(t + 2.5).velocity, base.sample(t).velocity, 1e-13);
    EXPECT_NEAR(shifted.sample(t + 2.5).acceleration, base.sample(t).acceleration, 1e-12);
  }
}

TEST(CosineProfile, NegativeAmplitudeMovesDown) {
  const CosineProfile p(CosineProfileConfig{-0.5, 2.0, 0.0, 1.0});
  EXPECT_NEAR(p.sample(2.0).position, 0.0, 1e-15);
  EXPECT_LT(p.sample(1.0).velocity, 0.0);
}

TEST(CosineProfile, NanTimeGivesHeldStartNotNan) {
  const auto s = paper_profile().sample(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(s.position, 0.0);
  EXPECT_EQ(s.velocity, 0.0);
  EXPECT_EQ(s.acceleration, 0.0);
}

TEST(CosineProfile, RejectsBadConfig) {
  EXPECT_THROW(CosineProfile(CosineProfileConfig{0.5, 0.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(CosineProfile(CosineProfileConfig{0.5, -1.0, 0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW(CosineProfile(CosineProfileConfig{std::nan(""), 1.0, 0.0, 0.0}),
               std::invalid_argument);
  EXPECT_THROW(CosineProfile(CosineProfileConfig{0.5, std::numeric_limits<double>::infinity(),
                                                 0.0, 0.0}),
               std::invalid_argument);
}

}  // namespace
