// Ziegler-Nichols rules, experiment analysis and the ultimate-gain search against closed forms:
// G(s) = 1/(s+1)^3 under P control (Ku = 8, Pu = 2 pi / sqrt 3) and its step response
// (inflection at t = 2), a pure first-order-plus-dead-time step response (K, L, T), and an ideal
// relay around that FOPDT plant (exact limit cycle and the describing-function prediction).

#include <cmath>
#include <cstdio>
#include <deque>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <control/relay.hpp>
#include <control/ziegler_nichols.hpp>

namespace {

using namespace servoflow::control;

constexpr double kPi = 3.14159265358979323846;

// Closed loop u = kp (1 - y) around 1/(s+1)^3, RK4 with u continuous (no sampling).
void third_order_p_loop(double kp, double dt, double duration, std::vector<double>& t, std::vector<double>& e) {
  double x[3] = {0, 0, 0};
  auto f = [&](const double* s, double* ds) {
    const double u = kp * (1.0 - s[2]);
    ds[0] = -s[0] + u;
    ds[1] = -s[1] + s[0];
    ds[2] = -s[2] + s[1];
  };
  t.clear();
  e.clear();
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k <= n; ++k) {
    t.push_back(k * dt);
    e.push_back(1.0 - x[2]);
    double k1[3], k2[3], k3[3], k4[3], s[3];
    f(x, k1);
    for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5 * dt * k1[i];
    f(s, k2);
    for (int i = 0; i < 3; ++i) s[i] = x[i] + 0.5 * dt * k2[i];
    f(s, k3);
    for (int i = 0; i < 3; ++i) s[i] = x[i] + dt * k3[i];
    f(s, k4);
    for (int i = 0; i < 3; ++i) x[i] += dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
}

TEST(ZieglerNichols, UltimateRules) {
  const double ku = 8.0, pu = 2.0;
  const ZnGains p = zn_ultimate_gains(ku, pu, ZnController::kP);
  EXPECT_DOUBLE_EQ(p.kp, 4.0);
  EXPECT_EQ(p.ki, 0.0);
  EXPECT_EQ(p.kd, 0.0);
  const ZnGains pi = zn_ultimate_gains(ku, pu, ZnController::kPI);
  EXPECT_DOUBLE_EQ(pi.kp, 3.6);
  EXPECT_DOUBLE_EQ(pi.ti, 2.0 / 1.2);
  EXPECT_DOUBLE_EQ(pi.ki, 3.6 * 1.2 / 2.0);
  const ZnGains pid = zn_ultimate_gains(ku, pu, ZnController::kPID);
  EXPECT_DOUBLE_EQ(pid.kp, 4.8);
  EXPECT_DOUBLE_EQ(pid.ki, 4.8);          // 1.2 Ku / Pu
  EXPECT_DOUBLE_EQ(pid.kd, 4.8 * 0.25);   // 0.075 Ku Pu
  EXPECT_THROW(zn_ultimate_gains(0.0, 1.0, ZnController::kP), std::invalid_argument);
  EXPECT_THROW(zn_ultimate_gains(1.0, -1.0, ZnController::kP), std::invalid_argument);
}

TEST(ZieglerNichols, ReactionRules) {
  // R = 0.5 per s, L = 0.4 s: a = 0.2.
  const ZnGains p = zn_reaction_gains(0.5, 0.4, ZnController::kP);
  EXPECT_DOUBLE_EQ(p.kp, 5.0);
  const ZnGains pi = zn_reaction_gains(0.5, 0.4, ZnController::kPI);
  EXPECT_DOUBLE_EQ(pi.kp, 4.5);
  EXPECT_DOUBLE_EQ(pi.ti, 1.2);
  const ZnGains pid = zn_reaction_gains(0.5, 0.4, ZnController::kPID);
  EXPECT_DOUBLE_EQ(pid.kp, 6.0);
  EXPECT_DOUBLE_EQ(pid.ti, 0.8);
  EXPECT_DOUBLE_EQ(pid.td, 0.2);
  EXPECT_DOUBLE_EQ(pid.ki, 7.5);
  EXPECT_DOUBLE_EQ(pid.kd, 1.2);
  EXPECT_THROW(zn_reaction_gains(0.5, 0.0, ZnController::kPID), std::invalid_argument);
  EXPECT_DOUBLE_EQ(relay_ultimate_gain(1.0, 4.0 / kPi), 1.0);
  EXPECT_THROW(relay_ultimate_gain(1.0, 0.0), std::invalid_argument);
}

TEST(ZieglerNichols, OscillationOfADampedSine) {
  const double w = 3.0, sigma = 0.1;
  std::vector<double> t, y;
  for (int k = 0; k <= 30000; ++k) {
    t.push_back(k * 1e-3);
    y.push_back(0.7 + 2.0 * std::exp(-sigma * t.back()) * std::sin(w * t.back()));
  }
  OscillationOptions o;
  o.band_fraction = 0.01;
  const OscillationAnalysis a = analyze_oscillation(t, y, o);
  ASSERT_TRUE(a.oscillating());
  EXPECT_NEAR(a.period, 2 * kPi / w, 1e-3);
  // Extremes of e^{-sigma t} sin(w t) are one period apart and shrink by e^{-sigma P}.
  EXPECT_NEAR(a.decay_ratio, std::exp(-sigma * 2 * kPi / w), 2e-3);
  // Growing and constant.
  for (auto& v : y) v = 0;
  for (std::size_t k = 0; k < t.size(); ++k) y[k] = std::exp(0.05 * t[k]) * std::sin(w * t[k]);
  EXPECT_NEAR(analyze_oscillation(t, y, o).decay_ratio, std::exp(0.05 * 2 * kPi / w), 2e-3);
  for (std::size_t k = 0; k < t.size(); ++k) y[k] = 0.3 * std::cos(w * t[k]);
  const OscillationAnalysis c = analyze_oscillation(t, y, o);
  EXPECT_NEAR(c.decay_ratio, 1.0, 1e-6);
  EXPECT_NEAR(c.amplitude, 0.3, 1e-5);
  EXPECT_NEAR(c.fundamental_amplitude, 0.3, 1e-3);
  // A signal that settles: no oscillation, decay ratio 0.
  for (std::size_t k = 0; k < t.size(); ++k) y[k] = std::exp(-t[k]);
  const OscillationAnalysis s = analyze_oscillation(t, y, o);
  EXPECT_FALSE(s.oscillating());
  EXPECT_EQ(s.decay_ratio, 0.0);
}

TEST(ZieglerNichols, UltimateGainOfThirdOrderLag) {
  // 1/(s+1)^3: phase -180 deg at w = sqrt(3), |G| = 1/8 there.
  int runs = 0;
  UltimateSearchOptions so;
  so.initial_kp = 1.0;
  so.tolerance = 0.002;
  const UltimateSearchResult r = find_ultimate_gain(
      [&](double kp) {
        ++runs;
        std::vector<double> t, e;
        third_order_p_loop(kp, 0.01, 60.0, t, e);
        LoopTrial trial;
        trial.oscillation = analyze_oscillation(t, e);
        return trial;
      },
      so);
  ASSERT_TRUE(r.found) << r.message;
  std::printf("1/(s+1)^3: Ku = %.5f (exact 8), Pu = %.5f (exact %.5f), %d runs, bracket [%.5f, %.5f]\n", r.ku, r.pu,
              2 * kPi / std::sqrt(3.0), runs, r.kp_stable, r.kp_unstable);
  EXPECT_NEAR(r.ku, 8.0, 0.04);
  EXPECT_NEAR(r.pu, 2 * kPi / std::sqrt(3.0), 0.01);
  EXPECT_LE(r.kp_stable, 8.0);
  EXPECT_GE(r.kp_unstable, 8.0);
  EXPECT_LE(runs, 20);
}

TEST(ZieglerNichols, SearchSaysWhatRangeItTried) {
  UltimateSearchOptions so;
  so.initial_kp = 1.0;
  so.kp_min = 0.5;
  so.kp_max = 4.0;
  // Never oscillates.
  const UltimateSearchResult r = find_ultimate_gain([](double) { return LoopTrial{}; }, so);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.message.find("[0.5, 4]"), std::string::npos) << r.message;
  EXPECT_EQ(r.trials.size(), 3u);  // 1, 2, 4
  // Always diverges.
  const UltimateSearchResult d = find_ultimate_gain(
      [](double) {
        LoopTrial t;
        t.diverged = true;
        return t;
      },
      so);
  EXPECT_FALSE(d.found);
  EXPECT_NE(d.message.find("already at kp = 0.5"), std::string::npos) << d.message;
}

TEST(ZieglerNichols, ReactionCurveOfThirdOrderLag) {
  // y = 1 - e^{-t} (1 + t + t^2/2): inflection at t = 2, y = 1 - 5 e^{-2}, slope 2 e^{-2}.
  std::vector<double> t, y;
  const double t_step = 1.0, du = 2.0;
  for (int k = 0; k <= 26000; ++k) {
    const double tk = k * 1e-3, s = tk - t_step;
    t.push_back(tk);
    y.push_back(s <= 0 ? 0.5 : 0.5 + du * (1.0 - std::exp(-s) * (1.0 + s + 0.5 * s * s)));
  }
  const ReactionCurve r = fit_reaction_curve(t, y, t_step, du);
  const double slope = 2 * std::exp(-2.0), yi = 1 - 5 * std::exp(-2.0);
  EXPECT_TRUE(r.settled);
  EXPECT_NEAR(r.baseline, 0.5, 1e-12);
  EXPECT_NEAR(r.gain, 1.0, 1e-3);
  EXPECT_NEAR(r.reaction_rate, slope, 1e-3 * slope);
  EXPECT_NEAR(r.t_inflection, t_step + 2.0, 0.01);
  EXPECT_NEAR(r.lag, 2.0 - yi / slope, 2e-3);       // 0.8055
  EXPECT_NEAR(r.time_constant, 1.0 / slope, 5e-3);  // 3.6945
  const ZnGains g = zn_reaction_gains(r.reaction_rate, r.lag, ZnController::kPID);
  EXPECT_NEAR(g.kp, 1.2 / (slope * (2.0 - yi / slope)), 0.02);
}

TEST(ZieglerNichols, ReactionCurveOfFopdt) {
  const double K = 2.0, L = 0.5, T = 1.5, t_step = 1.0, du = -0.5;
  std::vector<double> t, y;
  for (int k = 0; k <= 15000; ++k) {
    const double tk = k * 1e-3, s = tk - t_step - L;
    t.push_back(tk);
    y.push_back(s <= 0 ? 0.0 : K * du * (1.0 - std::exp(-s / T)));
  }
  const ReactionCurve r = fit_reaction_curve(t, y, t_step, du, ReactionFit::kTangent, 0.005);
  EXPECT_NEAR(r.lag, L, 5e-3);
  EXPECT_NEAR(r.time_constant, T, 0.01);
  EXPECT_NEAR(r.gain, K, 1e-3);
  EXPECT_NEAR(r.reaction_rate, K / T, 0.01);
  const ReactionCurve s = fit_reaction_curve(t, y, t_step, du, ReactionFit::kTwoPoint);
  EXPECT_NEAR(s.lag, L, 2e-3);
  EXPECT_NEAR(s.time_constant, T, 1e-3);
  EXPECT_NEAR(s.gain, K, 1e-3);
  // An integrating response (a ramp after the lag): R and L only.
  for (std::size_t k = 0; k < t.size(); ++k) y[k] = std::max(0.0, t[k] - t_step - L) * 3.0 * du;
  const ReactionCurve i = fit_reaction_curve(t, y, t_step, du, ReactionFit::kTangent, 0.005);
  EXPECT_FALSE(i.settled);
  EXPECT_NEAR(i.reaction_rate, 3.0, 1e-3);
  EXPECT_NEAR(i.lag, L, 1e-3);
  EXPECT_THROW(fit_reaction_curve(t, y, t_step, du, ReactionFit::kTwoPoint), std::invalid_argument);
  EXPECT_THROW(fit_reaction_curve(t, y, t_step, -du), std::invalid_argument);  // moved against the step
}

TEST(ZieglerNichols, RelayOnFopdtMatchesExactLimitCycleAndDescribingFunction) {
  const double K = 2.0, L = 0.5, T = 1.5, d = 1.0, dt = 1e-4;
  // Relay on e = 0 - y, dead time on the plant input (a FIFO of past relay outputs).
  Relay relay(d, 0.0);
  const int delay = static_cast<int>(std::lround(L / dt));
  std::deque<double> pipe(static_cast<std::size_t>(delay), 0.0);
  const double q = std::exp(-dt / T);
  double x = 0.0;
  std::vector<double> t, e;
  for (int k = 0; k <= 300000; ++k) {
    t.push_back(k * dt);
    e.push_back(-x);
    pipe.push_back(relay.step(-x));
    const double u = pipe.front();
    pipe.pop_front();
    x = q * x + (1.0 - q) * K * u;  // exact for a held input
  }
  OscillationOptions o;
  o.from = 10.0;
  const OscillationAnalysis a = analyze_oscillation(t, e, o);
  ASSERT_TRUE(a.oscillating());
  // Exact limit cycle of an ideal relay around K e^{-Ls}/(Ts+1): a = K d (1 - e^{-L/T}),
  // half period T ln(2 e^{L/T} - 1).
  const double a_exact = K * d * (1.0 - std::exp(-L / T));
  const double p_exact = 2.0 * T * std::log(2.0 * std::exp(L / T) - 1.0);
  EXPECT_NEAR(a.amplitude, a_exact, 2e-3 * a_exact);
  EXPECT_NEAR(a.period, p_exact, 1e-3 * p_exact);
  EXPECT_NEAR(a.decay_ratio, 1.0, 1e-3);
  // Describing function: the loop oscillates where the plant's phase is -180 deg, with
  // Ku = 1/|G| there; the relay's estimate 4 d / (pi a) is that to within the method's error
  // (the higher harmonics the DF neglects), a few per cent for this L/T.
  double w = 1.0;
  for (int i = 0; i < 100; ++i) {  // Newton on w L + atan(w T) = pi
    const double f = w * L + std::atan(w * T) - kPi, df = L + T / (1 + w * w * T * T);
    w -= f / df;
  }
  const double ku_df = std::sqrt(1 + w * w * T * T) / K, pu_df = 2 * kPi / w;
  const double ku_relay = relay_ultimate_gain(d, a.fundamental_amplitude);
  const double ku_peak = relay_ultimate_gain(d, a.amplitude);
  std::printf("relay on FOPDT: a = %.5f (exact %.5f), fundamental %.5f, P = %.5f (exact %.5f); Ku relay %.4f "
              "(from the peak %.4f) vs DF %.4f, Pu DF %.4f\n",
              a.amplitude, a_exact, a.fundamental_amplitude, a.period, p_exact, ku_relay, ku_peak, ku_df, pu_df);
  // The fundamental of the plant's response to the relay's square wave is 4 d / pi |G(j w_relay)|.
  const double w_relay = 2 * kPi / a.period;
  EXPECT_NEAR(ku_relay, std::sqrt(1 + w_relay * w_relay * T * T) / K, 2e-3 * ku_relay);
  EXPECT_NEAR(ku_relay, ku_df, 0.05 * ku_df);
  EXPECT_LT(ku_peak, ku_relay);  // the peak carries the harmonics
  EXPECT_NEAR(a.period, pu_df, 0.05 * pu_df);
}

TEST(Relay, HysteresisKeepsItsSide) {
  Relay r(2.0, 0.1);
  EXPECT_EQ(r.step(0.0, 1.0), 3.0);  // first step: + for 0
  EXPECT_EQ(r.step(-0.05), 2.0);     // inside the band: still +
  EXPECT_EQ(r.step(-0.2), -2.0);
  EXPECT_EQ(r.step(0.05), -2.0);
  EXPECT_EQ(r.step(0.11), 2.0);
}

}  // namespace
