// PwmRegimeTracker: Table 2 for exactly transient_duration after each start from rest (leaving the
// rest band, or a sign change between steps), Table 3 otherwise and at rest; and
// pwm_tables_from_rows reproduces the paper's tables from the robot file's row layout.
#include <pwm_map/pwm_regime.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace servoflow::pwm_map;

TEST(PwmRegimeTracker, TransientForTheFirstIntervalAfterAStartFromRest) {
  PwmRegimeTracker t(PwmRegimeConfig{0.2, 1e-3});
  EXPECT_EQ(t.update(0.00, 0.0), PwmRegime::kSteadyState);  // at rest: the hold duty of Table 3
  EXPECT_EQ(t.update(0.01, 0.5), PwmRegime::kTransient);    // start at t = 0.01
  EXPECT_EQ(t.start_time(), 0.01);
  EXPECT_EQ(t.direction(), 1);
  EXPECT_EQ(t.update(0.20, 0.6), PwmRegime::kTransient);    // 0.19 s after the start
  EXPECT_EQ(t.update(0.21, 0.6), PwmRegime::kSteadyState);  // 0.2 s after: Table 3
  EXPECT_EQ(t.update(1.00, 0.7), PwmRegime::kSteadyState);
  // A sign change between two steps is a stop and a restart.
  EXPECT_EQ(t.update(1.01, -0.2), PwmRegime::kTransient);
  EXPECT_EQ(t.direction(), -1);
  EXPECT_EQ(t.update(1.30, -0.2), PwmRegime::kSteadyState);
  // Back to rest, then a new start.
  EXPECT_EQ(t.update(2.00, 5e-4), PwmRegime::kSteadyState);
  EXPECT_EQ(t.direction(), 0);
  EXPECT_EQ(t.update(2.50, -1.0), PwmRegime::kTransient);
  EXPECT_EQ(t.start_time(), 2.50);
  EXPECT_EQ(t.update(2.60, std::nan("")), PwmRegime::kSteadyState);  // NaN counts as rest
  t.reset();
  EXPECT_EQ(t.direction(), 0);
}

TEST(PwmRegimeTracker, AtTheCoarseControlStepTheTransientCoversOneStep) {
  // At the paper's 0.2 s control step, Table 2 applies to exactly the step that starts the motion.
  PwmRegimeTracker t;
  EXPECT_EQ(t.update(0.0, 0.3), PwmRegime::kTransient);
  EXPECT_EQ(t.update(0.2, 0.3), PwmRegime::kSteadyState);
}

TEST(PwmRegimeTracker, RejectsBadConfig) {
  EXPECT_THROW(PwmRegimeTracker(PwmRegimeConfig{-0.1, 1e-3}), std::invalid_argument);
  EXPECT_THROW(PwmRegimeTracker(PwmRegimeConfig{0.2, -1.0}), std::invalid_argument);
}

TEST(PwmTablesFromRows, ReproducesThePapersTables) {
  std::vector<std::vector<double>> up, down, up2, down2;
  for (const auto& m : kIcasbotTable3) {
    up.push_back({m.up.d, m.up.e, m.up.f, m.up.a, m.up.b});
    down.push_back({m.down.d, m.down.e, m.down.f, m.down.a, m.down.b});
  }
  for (const auto& m : kIcasbotTable2) {  // Table 2's quadratic rows in their 4-number form
    up2.push_back({m.up.e, m.up.f, m.up.a, m.up.b});
    down2.push_back({m.down.e, m.down.f, m.down.a, m.down.b});
  }
  const auto t3 = pwm_tables_from_rows(up, down, "steady_state");
  const auto t2 = pwm_tables_from_rows(up2, down2, "transient");
  ASSERT_EQ(t3.size(), 6u);
  ASSERT_EQ(t2.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    for (double n : {0.0, 10.0, 45.0}) {
      EXPECT_EQ(t3[i].up(n, 0.03), kIcasbotTable3[i].up(n, 0.03));
      EXPECT_EQ(t3[i].down(n, 0.03), kIcasbotTable3[i].down(n, 0.03));
      EXPECT_EQ(t2[i].up(n, 0.05), kIcasbotTable2[i].up(n, 0.05));
      EXPECT_EQ(t2[i].down(n, 0.05), kIcasbotTable2[i].down(n, 0.05));
    }
  }
  // Motor 1 upward, Table 3 at 20 rpm and 200 g (0.0294 N*m), by hand:
  EXPECT_NEAR(t3[0].up(20.0, 0.0294), 0.00011 * 8000 - 0.00884 * 400 + 0.41651 * 20 + 103.62 * 0.0294 + 6.9, 1e-12);
}

TEST(PwmTablesFromRows, ErrorsNameTheRow) {
  try {
    pwm_tables_from_rows({{1, 2, 3, 4, 5}, {1, 2, 3}}, {{1, 2, 3, 4, 5}, {1, 2, 3, 4, 5}}, "tables.x");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("tables.x.up[1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(pwm_tables_from_rows({{1, 2, 3, 4, 5}}, {}, "t"), std::invalid_argument);
  EXPECT_THROW(pwm_tables_from_rows({}, {}, "t"), std::invalid_argument);
}
