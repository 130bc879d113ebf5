// The DC motor's frequency response measured by a graph and an experiment metric, and the
// sources.playback block replaying a recording:
//   - graphs/examples/motor_bode.yaml drives plant.dc_motor open loop with a Schroeder multi-sine
//     through driver.sim; graphs/examples/motor_bode_experiment.yaml's frequency_response_error
//     metric estimates ω/V at the 16 lines (components/identification). Each line is checked
//     against two independent computations of the motor's response from motor.yaml's m1: the
//     ZOH discretisation by the matrix exponential (components/systems), which is what a voltage
//     held over 1 ms ticks gives exactly, and the analytic H(s) = 4000/(s² + 110 s + 5000) sampled
//     behind the hold by Poisson's sum over its aliases. Both leave the plant's RK4 error only;
//     the metric's error against H(jω) e^(−jωT/2) is then the hold's, predicted by the same sum;
//   - graphs/examples/motor_playback.yaml replays the recorded voltage into the same plant: its
//     state repeats the original run's at every 10 kHz sample.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <filesystem>
#include <string>

#include "graph_csv.hpp"
#include "graph_run.hpp"
#include "servoflow/experiment.hpp"
#include "systems/transfer_function.hpp"

namespace fs = std::filesystem;

namespace {

using servoflow::test::read_graph_csv;
constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 1e-3;

fs::path run(const std::string& graph, const std::string& out, int domain, const std::vector<std::string>& sets) {
  return servoflow::test::run_example(graph, out, domain, {"/motor/voltage", "/motor/plant_state"}, sets);
}

// C (zI − A)⁻¹ B of the motor's speed discretised by ZOH at T, at z = e^{j 2π f T}.
std::complex<double> zoh_response(double f) {
  const servoflow::systems::StateSpaceModel m =
      servoflow::systems::discretise({{4000.0}, {1.0, 110.0, 5000.0}, servoflow::systems::Domain::kContinuous}, kT);
  const std::complex<double> z = std::polar(1.0, 2 * kPi * f * kT);
  const Eigen::MatrixXcd zi_a = z * Eigen::MatrixXcd::Identity(m.a.rows(), m.a.cols()) - m.a.cast<std::complex<double>>();
  const Eigen::VectorXcd x = zi_a.partialPivLu().solve(m.b.cast<std::complex<double>>().col(0));
  return (m.c.cast<std::complex<double>>() * x)(0);
}

// The motor's speed per volt, from motor.yaml's m1 (load side): N Km / ((L s + R)(Jm s + Bm) + Km Kb).
std::complex<double> motor(double w) { return 4000.0 / std::complex<double>(5000.0 - w * w, 110.0 * w); }

// The sampled response of H behind a zero-order hold by Poisson's sum over the aliases
// ω_k = ω + 2πk/T: Σ_k H(jω_k) (1 − e^{−jω_k T})/(jω_k T). The terms fall as 1/k³: |k| <= 20000
// leaves under 1e-13 relative.
std::complex<double> poisson_response(double w) {
  const std::complex<double> hold_numerator = 1.0 - std::polar(1.0, -w * kT);
  std::complex<double> sum = 0.0;
  for (int k = -20000; k <= 20000; ++k) {
    const double wk = w + 2 * kPi * k / kT;
    sum += motor(wk) * hold_numerator / std::complex<double>(0.0, wk * kT);
  }
  return sum;
}

TEST(FrequencyResponseGraph, MeasuredMotorResponseMatchesItsTransferFunction) {
  const fs::path dir = run("motor_bode", "motor_bode", 150, {});
  const servoflow::ExperimentSpec spec =
      servoflow::load_experiment(SERVOFLOW_SOURCE_DIR "/graphs/examples/motor_bode_experiment.yaml");
  ASSERT_EQ(spec.metrics.size(), 3u);
  const auto lines = servoflow::measure_frequency_response(spec.metrics[0], dir.string());
  ASSERT_EQ(lines.size(), 16u);
  double worst_zoh = 0, worst_poisson = 0, worst_model = 0, worst_model_20 = 0;
  for (const auto& l : lines) {
    const double w = 2 * kPi * l.frequency_hz;
    const std::complex<double> h = motor(w);
    EXPECT_NEAR(std::abs(l.model - h * std::polar(1.0, -w * kT / 2)), 0.0, 1e-15 * std::abs(h)) << l.frequency_hz;
    // Both independent ZOH responses leave only the plant's RK4 error (1.4e-10 at 100 Hz).
    const double zoh = std::abs(l.measured - zoh_response(l.frequency_hz)) / std::abs(l.measured);
    const std::complex<double> sampled = poisson_response(w);
    const double poisson = std::abs(l.measured - sampled) / std::abs(l.measured);
    // The metric's error against H e^{-jωT/2} is the hold's: 1 − sinc(ωT/2) plus the aliases.
    const double model = std::abs(l.measured - l.model) / std::abs(l.model);
    const double predicted = std::abs(sampled - l.model) / std::abs(l.model);
    std::printf("%6.1f Hz  |H| %.6e  arg %8.3f deg  zoh %.1e  poisson %.1e  model %.3e (predicted %.3e)\n",
                l.frequency_hz, std::abs(l.measured), std::arg(l.measured) * 180 / kPi, zoh, poisson, model, predicted);
    EXPECT_LE(zoh, 5e-10) << l.frequency_hz;
    EXPECT_LE(poisson, 5e-10) << l.frequency_hz;
    EXPECT_NEAR(model, predicted, 5e-10) << l.frequency_hz;
    EXPECT_GT(l.coherence, 1.0 - 1e-12) << l.frequency_hz;  // noiseless
    worst_zoh = std::max(worst_zoh, zoh);
    worst_poisson = std::max(worst_poisson, poisson);
    worst_model = std::max(worst_model, model);
    if (l.frequency_hz <= 20) worst_model_20 = std::max(worst_model_20, model);
  }
  std::printf("worst: zoh %.2e  poisson %.2e  model %.4e (<= 20 Hz: %.4e)\n", worst_zoh, worst_poisson, worst_model,
              worst_model_20);

  const std::vector<servoflow::MetricValue> v = servoflow::evaluate_metrics(spec, dir.string());
  ASSERT_TRUE(v[0].ok) << v[0].error;
  ASSERT_TRUE(v[1].ok) << v[1].error;
  ASSERT_TRUE(v[2].ok) << v[2].error;
  EXPECT_EQ(v[0].value, worst_model);
  EXPECT_EQ(v[0].samples, 16u);
  EXPECT_EQ(v[1].value, worst_model_20);
  EXPECT_EQ(v[1].samples, 11u);
  EXPECT_LT(v[2].value, 24.0);  // the driver never saturates: the motor stays linear
  std::printf("peak voltage %.4f V\n", v[2].value);
}

TEST(FrequencyResponseGraph, PlaybackOfTheRecordedVoltageRepeatsThePlantState) {
  const fs::path original = run("motor_bode", "playback_original", 156, {"clock.duration=3s"});
  const fs::path replay = run("motor_playback", "playback_replay", 156,
                              {"clock.duration=3s", "playback.recording=" + original.string()});
  const auto a = read_graph_csv(original / "motor.plant_state.csv");
  const auto b = read_graph_csv(replay / "motor.plant_state.csv");
  const auto va = read_graph_csv(original / "motor.voltage.csv");
  const auto vb = read_graph_csv(replay / "motor.voltage.csv");
  // The original's last row repeats 3 s with the driver's safe state (0 V), which playback skips.
  ASSERT_EQ(va.t.size(), 3002u);
  ASSERT_EQ(va.t_text[3000], va.t_text[3001]);
  ASSERT_EQ(vb.t.size(), 3001u);
  ASSERT_EQ(a.t_text, b.t_text);
  ASSERT_EQ(a.t.size(), 30001u);
  double worst_v = 0, worst = 0;
  for (std::size_t i = 0; i < vb.t.size(); ++i) {
    ASSERT_EQ(va.t_text[i], vb.t_text[i]);
    worst_v = std::max(worst_v, std::abs(va.v("value.0", i) - vb.v("value.0", i)));
  }
  for (const char* f : {"position.0", "velocity.0", "acceleration.0", "effort.0"})
    for (std::size_t i = 0; i < a.t.size(); ++i) worst = std::max(worst, std::abs(a.v(f, i) - b.v(f, i)));
  std::printf("playback: voltage %.3e V, plant state %.3e\n", worst_v, worst);
  EXPECT_EQ(worst_v, 0.0);  // the CSV's shortest round-trip text reads back exactly
  EXPECT_LE(worst, 1e-12);
  // The state moved (the comparison is not of two zeros).
  EXPECT_GT(*std::max_element(a.at("velocity.0").begin(), a.at("velocity.0").end()), 0.1);
}

}  // namespace
