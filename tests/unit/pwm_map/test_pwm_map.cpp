#include <pwm_map/pwm_map.hpp>
#include <pwm_map/table_fit.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

using namespace servoflow::pwm_map;

namespace {

// The paper's printed coefficients {d, e, f, a, b}, extracted from the paper's text by a separate
// script (not copied from pwm_tables.hpp), in the order: Table 2 up 1-6, Table 2 down 1-6,
// Table 3 up 1-6, Table 3 down 1-6.
constexpr double kPrinted[24][5] = {
    {0.0, 0.00327, 0.27908, 108.55, 8.59},   {0.0, 0.00344, 0.30371, 108.81, 8.13},
    {0.0, 0.00357, 0.27498, 113.21, 8.16},   {0.0, 0.00384, 0.28683, 101.55, 8.38},
    {0.0, 0.00278, 0.32256, 111.13, 8.08},   {0.0, 0.00412, 0.22306, 125.65, 7.78},
    {0.0, 0.00313, 0.23742, -49.74, 9.17},   {0.0, 0.0045, 0.16908, -41.45, 10.07},
    {0.0, 0.00387, 0.21694, -56.99, 9.8},    {0.0, 0.00439, 0.23088, -47.15, 9.17},
    {0.0, 0.00349, 0.25659, -43.78, 9.53},   {0.0, 0.00366, 0.21438, -43.52, 8.7},
    {0.00011, -0.00884, 0.41651, 103.62, 6.9}, {0.00013, -0.00978, 0.41734, 116.58, 6.75},
    {0.00029, -0.01975, 0.73202, 103.62, 9.63}, {0.00011, -0.00777, 0.36483, 110.1, 6.72},
    {0.00014, -0.01197, 0.48955, 129.53, 5.63}, {0.00012, -0.00978, 0.42073, 108.8, 6.0},
    {0.00011, -0.009, 0.38213, -64.76, 7.87},   {8e-05, -0.00619, 0.28112, -51.81, 8.34},
    {6e-05, -0.00509, 0.28136, -64.76, 8.04},   {8e-05, -0.00582, 0.30402, -83.16, 8.55},
    {0.00011, -0.00902, 0.37596, -51.81, 7.66}, {6e-05, -0.0042, 0.24346, -57.0, 7.47},
};

const double* printed(PwmRegime regime, Direction dir, int motor) {
  return kPrinted[(regime == PwmRegime::kSteadyState ? 12 : 0) + (dir == Direction::kDown ? 6 : 0) + motor];
}

double eq12(const double* c, double n_rpm, double tau) {
  return c[0] * n_rpm * n_rpm * n_rpm + c[1] * n_rpm * n_rpm + c[2] * n_rpm + c[3] * tau + c[4];
}

constexpr double kRpmToRadPerSec = 2.0 * M_PI / 60.0;

}  // namespace

TEST(PwmMap, ReproducesTables2And3) {
  const PwmMap map;
  ASSERT_EQ(map.motor_count(), 6u);
  int checked = 0;
  for (PwmRegime regime : {PwmRegime::kTransient, PwmRegime::kSteadyState})
    for (Direction dir : {Direction::kUp, Direction::kDown})
      for (int m = 0; m < 6; ++m)
        for (double n : {0.0, 5.0, 17.5, 30.0, 49.0})
          for (double tau : {0.0294, 0.045, 0.0676}) {
            if (dir == Direction::kDown && n == 0.0) continue;  // zero speed is "up" by definition
            const double beta_dot = (dir == Direction::kUp ? 1.0 : -1.0) * n * kRpmToRadPerSec;
            const PwmCommand c = map.evaluate(m, beta_dot, tau, regime);
            const double expected = eq12(printed(regime, dir, m), n, tau);
            ASSERT_TRUE(c.valid);
            EXPECT_EQ(c.direction, dir);
            EXPECT_NEAR(c.percent, expected, 1e-12) << "motor " << m + 1 << " n " << n << " tau " << tau;
            EXPECT_NEAR(c.fraction, expected / 100.0, 1e-14);
            EXPECT_NEAR(c.signed_fraction, (dir == Direction::kUp ? 1 : -1) * expected / 100.0, 1e-14);
            EXPECT_FALSE(c.clamped());
            ++checked;
          }
  EXPECT_EQ(checked, 2 * 6 * (15 + 12));  // 2 regimes x 6 motors x (5x3 up + 4x3 down)
  // A value to read against the paper by eye: motor 1 holding the 200 g reference load.
  EXPECT_NEAR(map.evaluate(0, 0.0, 0.0294, PwmRegime::kSteadyState).percent, 103.62 * 0.0294 + 6.9, 1e-12);
}

TEST(PwmMap, DirectionFollowsTheSignOfTheSpeed) {
  const PwmMap map;
  const double w = 20.0 * kRpmToRadPerSec;
  const PwmCommand up = map.evaluate(2, w, 0.04, PwmRegime::kSteadyState);
  const PwmCommand down = map.evaluate(2, -w, 0.04, PwmRegime::kSteadyState);
  EXPECT_EQ(up.direction, Direction::kUp);
  EXPECT_EQ(down.direction, Direction::kDown);
  EXPECT_GT(up.signed_fraction, 0.0);
  EXPECT_LT(down.signed_fraction, 0.0);
  EXPECT_NEAR(up.speed_rpm, 20.0, 1e-12);
  EXPECT_NEAR(down.speed_rpm, 20.0, 1e-12);  // magnitude in both directions
  // Downward, a heavier load needs less PWM (gravity helps), as the paper describes.
  EXPECT_LT(map.evaluate(2, -w, 0.0676, PwmRegime::kSteadyState).percent,
            map.evaluate(2, -w, 0.0294, PwmRegime::kSteadyState).percent);
}

TEST(PwmMap, ClampsAndFlagsOutsideTheFit) {
  const PwmMap map;
  const double* c = printed(PwmRegime::kSteadyState, Direction::kUp, 0);
  PwmCommand r = map.evaluate(0, 80.0 * kRpmToRadPerSec, 0.0294, PwmRegime::kSteadyState);
  EXPECT_TRUE(r.speed_clamped);
  EXPECT_FALSE(r.pwm_clamped);
  EXPECT_NEAR(r.speed_rpm, 50.0, 1e-12);
  EXPECT_NEAR(r.percent, eq12(c, 50.0, 0.0294), 1e-12);

  r = map.evaluate(0, 10.0 * kRpmToRadPerSec, 1.0, PwmRegime::kSteadyState);  // 1 N m: far too heavy
  EXPECT_TRUE(r.pwm_clamped);
  EXPECT_TRUE(r.torque_outside_fit);
  EXPECT_DOUBLE_EQ(r.percent, 100.0);
  EXPECT_DOUBLE_EQ(r.fraction, 1.0);
  EXPECT_GT(r.unclamped_percent, 100.0);

  r = map.evaluate(0, -1.0 * kRpmToRadPerSec, 0.5, PwmRegime::kSteadyState);  // heavy load, going down
  EXPECT_TRUE(r.pwm_clamped);
  EXPECT_DOUBLE_EQ(r.percent, 0.0);
  EXPECT_LT(r.unclamped_percent, 0.0);

  r = map.evaluate(0, 10.0 * kRpmToRadPerSec, 0.04, PwmRegime::kSteadyState);
  EXPECT_FALSE(r.clamped());
  EXPECT_FALSE(r.torque_outside_fit);

  EXPECT_FALSE(map.evaluate(6, 0.0, 0.03, PwmRegime::kSteadyState).valid);
  EXPECT_FALSE(map.evaluate(0, std::nan(""), 0.03, PwmRegime::kSteadyState).valid);
}

TEST(PwmMap, RejectsInconsistentTables) {
  PwmMapConfig c = icasbot_pwm_map_config();
  c.transient.pop_back();
  EXPECT_THROW(PwmMap{c}, std::invalid_argument);
}

namespace {

std::vector<LoadSweep> sweeps_from(const double* c, std::initializer_list<double> torques, double noise_std,
                                   std::mt19937_64* rng) {
  std::vector<LoadSweep> out;
  std::normal_distribution<double> noise(0.0, noise_std);
  for (double tau : torques) {
    LoadSweep s;
    s.torque = tau;
    for (double n = 2.0; n <= 48.0; n += 2.0) s.samples.push_back({n, eq12(c, n, tau) + (rng ? noise(*rng) : 0.0)});
    out.push_back(s);
  }
  return out;
}

}  // namespace

TEST(TableFit, RoundTripRecoversEveryPrintedEquation) {
  double worst = 0.0;
  for (int row = 0; row < 24; ++row) {
    const double* c = kPrinted[row];
    const bool transient = row < 12;
    TableFitOptions opt;
    opt.speed_degree = transient ? 2 : 3;
    const TableFitResult fit = fit_pwm_equation(sweeps_from(c, {0.0294, 0.0676}, 0.0, nullptr), opt);
    const double got[5] = {fit.equation.d, fit.equation.e, fit.equation.f, fit.equation.a, fit.equation.b};
    for (int k = 0; k < 5; ++k) {
      EXPECT_NEAR(got[k], c[k], 1e-9) << "row " << row << " coefficient " << k;
      worst = std::max(worst, std::abs(got[k] - c[k]));
    }
    EXPECT_NEAR(fit.r_squared, 1.0, 1e-12);
    EXPECT_LT(fit.max_abs_residual, 1e-10);
    ASSERT_EQ(fit.per_load.size(), 2u);
    EXPECT_NEAR(fit.per_load[0].intercept, c[3] * 0.0294 + c[4], 1e-9);  // Eq. (16)
    EXPECT_NEAR(fit.per_load[1].intercept, c[3] * 0.0676 + c[4], 1e-9);  // Eq. (17)
  }
  std::printf("table fit round trip: max coefficient error %.3g over 24 equations\n", worst);
  // A cubic fit of a quadratic table recovers d = 0.
  TableFitOptions cubic;
  const TableFitResult t2 = fit_pwm_equation(sweeps_from(kPrinted[0], {0.0294, 0.0676}, 0.0, nullptr), cubic);
  EXPECT_NEAR(t2.equation.d, 0.0, 1e-12);
}

TEST(TableFit, ReportsQualityOfNoisyAndThreeLoadFits) {
  std::mt19937_64 rng(99);
  const double* c = printed(PwmRegime::kSteadyState, Direction::kUp, 0);
  const TableFitResult fit = fit_pwm_equation(sweeps_from(c, {0.0294, 0.0676}, 0.3, &rng));
  EXPECT_LT(fit.r_squared, 1.0);
  EXPECT_GT(fit.r_squared, 0.99);
  EXPECT_GT(fit.max_abs_residual, 0.1);
  EXPECT_LT(fit.max_abs_residual, 1.5);
  EXPECT_NEAR(fit.equation.a, c[3], 15.0);
  std::printf("noisy fit (0.3 %% noise): R^2 %.5f, max residual %.3f %%, a = %.2f (true %.2f)\n", fit.r_squared,
              fit.max_abs_residual, fit.equation.a, c[3]);

  // Three loads on a torque-linear table: the line of Eq. (15) is exact, residual ~ 0.
  const TableFitResult three = fit_pwm_equation(sweeps_from(c, {0.0294, 0.045, 0.0676}, 0.0, nullptr));
  EXPECT_LT(three.intercept_max_residual, 1e-10);
  EXPECT_NEAR(three.equation.a, c[3], 1e-8);
}

TEST(TableFit, RejectsUnderdeterminedInput) {
  const double* c = printed(PwmRegime::kSteadyState, Direction::kUp, 0);
  EXPECT_THROW(fit_pwm_equation(sweeps_from(c, {0.0294}, 0.0, nullptr)), std::invalid_argument);
  EXPECT_THROW(fit_pwm_equation(sweeps_from(c, {0.0294, 0.0294}, 0.0, nullptr)), std::invalid_argument);
  std::vector<LoadSweep> mixed = sweeps_from(c, {0.0294, 0.0676}, 0.0, nullptr);
  mixed[1].samples[0].speed_rpm = -5.0;
  EXPECT_THROW(fit_pwm_equation(mixed), std::invalid_argument);
  std::vector<LoadSweep> few = {{0.0294, {{10, 12}, {20, 15}}}, {0.0676, {{10, 16}}}};
  EXPECT_THROW(fit_pwm_equation(few), std::invalid_argument);
}
