// The primitive blocks in real graphs (DDS topics, lockstep clock, recorder), each bound to an
// independent computation on the recorded topics:
//   - graphs/examples/motor_lowpass.yaml: filters.low_pass on the estimate inside motor_pid's
//     loop. The recorded filtered estimate is the Tustin Butterworth section applied here to the
//     recorded estimate (to rounding), and the loop still tracks the cosine;
//   - graphs/examples/motor_kalman.yaml: estimator.kalman on the quantised encoder angle and the
//     applied voltage. The recorded estimate is the Kalman filter run here on the recorded
//     angle and voltage, and its speed error against the plant's truth is stated beside
//     estimator.encoder's raw finite differences and its 200 Hz filtered speed;
//   - graphs/examples/motor_kalman_loop.yaml: the same filter, publishing its prediction (no
//     direct feedthrough), closes motor_pid's loop instead of the encoder's differences;
//   - graphs/examples/motor_model.yaml: a sources.chirp voltage into plant.dc_motor and into the
//     same motor as a systems.state_space model: the model's speed is the plant's at every
//     sample, within the plant's RK4 error, and the graph's own difference (math.field,
//     math.sum) is that difference exactly.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "estimation/kalman_filter.hpp"
#include "filters/digital_filter.hpp"
#include "graph_csv.hpp"
#include "graph_run.hpp"
#include "servoflow/runner.hpp"

namespace fs = std::filesystem;

namespace {

using servoflow::test::GraphCsv;
using servoflow::test::read_graph_csv;

fs::path run(const std::string& graph, int domain, const std::vector<std::string>& topics) {
  return servoflow::test::run_example(graph, graph, domain, topics);
}

// Row of `truth` (any rate) at each stamp of `at`, joined on the exact stamp text.
std::vector<std::size_t> join(const GraphCsv& at, const GraphCsv& truth) {
  std::map<std::string, std::size_t> row;
  for (std::size_t i = 0; i < truth.t_text.size(); ++i) row[truth.t_text[i]] = i;
  std::vector<std::size_t> rows;
  for (const auto& t : at.t_text) rows.push_back(row.at(t));
  return rows;
}

TEST(PrimitivesGraph, LowPassOnTheEstimateIsTheTustinSectionAndTheLoopTracks) {
  const fs::path dir = run("motor_lowpass", 144, {"/motor/estimate", "/motor/estimate_filtered", "/motor/reference",
                                                  "/motor/plant_state"});
  const GraphCsv in = read_graph_csv(dir / "motor.estimate.csv");
  const GraphCsv out = read_graph_csv(dir / "motor.estimate_filtered.csv");
  ASSERT_EQ(in.t.size(), 3001u);
  ASSERT_EQ(out.t_text, in.t_text);
  const servoflow::filters::DigitalFilter design = servoflow::filters::discretise(
      servoflow::filters::second_order_low_pass(150.0, 0.7071067811865476), 1e-3, 150.0);
  for (const char* field : {"position.0", "velocity.0"}) {
    servoflow::filters::DigitalFilter f = design;
    double worst = 0, scale = 0;
    for (std::size_t i = 0; i < in.t.size(); ++i) {
      const double y = f.step(in.v(field, i));
      worst = std::max(worst, std::abs(out.v(field, i) - y));
      scale = std::max(scale, std::abs(y));
    }
    EXPECT_LE(worst, 1e-14 * scale) << field;
  }
  // The loop closes through the filter: within 15 mrad of the cosine during the move (measured
  // 9.8 mrad) and at the end position 1.5 s after it.
  const GraphCsv ref = read_graph_csv(dir / "motor.reference.csv");
  const GraphCsv truth = read_graph_csv(dir / "motor.plant_state.csv");
  const auto rows = join(ref, truth);
  double worst = 0;
  for (std::size_t i = 0; i < ref.t.size(); ++i)
    worst = std::max(worst, std::abs(truth.v("position.0", rows[i]) - ref.v("position.0", i)));
  std::printf("motor_lowpass: max |reference - angle| = %.2f mrad\n", 1e3 * worst);
  EXPECT_LT(worst, 0.015);
  EXPECT_NEAR(truth.v("position.0", rows.back()), 1.0, 2 * 2 * M_PI / 4096);
}

TEST(PrimitivesGraph, KalmanSpeedFromEncoderCountsBeatsFiniteDifferences) {
  const fs::path dir = run("motor_kalman", 145,
                           {"/motor/plant_state", "/motor/estimate", "/motor/raw_estimate", "/motor/angle",
                            "/motor/voltage", "/motor/kalman_estimate", "/motor/innovation"});
  const GraphCsv kalman = read_graph_csv(dir / "motor.kalman_estimate.csv");
  const GraphCsv angle = read_graph_csv(dir / "motor.angle.csv");
  const GraphCsv voltage = read_graph_csv(dir / "motor.voltage.csv");
  const GraphCsv filtered = read_graph_csv(dir / "motor.estimate.csv");
  const GraphCsv raw = read_graph_csv(dir / "motor.raw_estimate.csv");
  const GraphCsv truth = read_graph_csv(dir / "motor.plant_state.csv");
  ASSERT_EQ(kalman.t.size(), 3001u);
  ASSERT_EQ(angle.t_text, kalman.t_text);
  // The driver publishes its safe state once more at the stop: one extra voltage row.
  ASSERT_EQ(voltage.t.size(), kalman.t.size() + 1);
  ASSERT_TRUE(std::equal(kalman.t_text.begin(), kalman.t_text.end(), voltage.t_text.begin()));

  // The same filter run here on the recorded measurement and input: the model of the graph,
  // discretised by the component, started at the steady-state prior covariance like the block.
  servoflow::estimation::ContinuousKalmanModel cm;
  cm.a = Eigen::MatrixXd(3, 3);
  cm.a << 0, 1, 0, 0, -10, 4, 0, -1000, -100;
  cm.b = Eigen::MatrixXd(3, 1);
  cm.b << 0, 0, 1000;
  cm.c = Eigen::MatrixXd(1, 3);
  cm.c << 1, 0, 0;
  cm.qc = Eigen::Vector3d(0, 1.0, 1.0e4).asDiagonal();
  cm.r = Eigen::MatrixXd::Constant(1, 1, 1.96e-7);
  const servoflow::estimation::KalmanModel m = servoflow::estimation::discretise(cm, 1e-3);
  servoflow::estimation::KalmanFilter<> kf(m);
  // P0 from the Riccati recursion run to convergence (the block solves the DARE instead).
  Eigen::MatrixXd p = Eigen::MatrixXd::Identity(3, 3);
  for (int k = 0; k < 20000; ++k) {
    const double s = (m.c * p * m.c.transpose() + m.r)(0, 0);  // one measurement: S is 1 x 1
    const Eigen::MatrixXd K = p * m.c.transpose() / s;
    p = m.a * (p - K * m.c * p) * m.a.transpose() + m.q;
  }
  kf.initialise(Eigen::Vector3d::Zero(), p);
  double worst = 0;
  for (std::size_t i = 0; i < kalman.t.size(); ++i) {
    ASSERT_TRUE(kf.update(Eigen::Matrix<double, 1, 1>(angle.v("value.0", i))));
    worst = std::max(worst, std::abs(kf.state()(1) - kalman.v("velocity.0", i)));
    ASSERT_TRUE(kf.predict(Eigen::Matrix<double, 1, 1>(voltage.v("value.0", i))));
  }
  EXPECT_LT(worst, 1e-9);

  // Speed errors against the truth at the 1 kHz stamps, after the first 10 ms.
  const auto rows = join(kalman, truth);
  auto rms = [&](const GraphCsv& e) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 10; i < e.t.size(); ++i, ++n) {
      const double d = e.v("velocity.0", i) - truth.v("velocity.0", rows[i]);
      sum += d * d;
    }
    return std::sqrt(sum / n);
  };
  const double e_kalman = rms(kalman), e_filtered = rms(filtered), e_raw = rms(raw);
  std::printf("motor_kalman: RMS speed error: Kalman %.4f rad/s, encoder 200 Hz %.4f rad/s, raw finite "
              "differences %.4f rad/s\n",
              e_kalman, e_filtered, e_raw);
  // Measured: 0.089, 0.264 and 0.394 rad/s; the model-based filter needs less than half the
  // error of the filtered differences, which beat the raw ones.
  EXPECT_LT(e_kalman, 0.5 * e_filtered);
  EXPECT_LT(e_filtered, e_raw);
}

TEST(PrimitivesGraph, StateSpaceModelOfTheMotorFollowsThePlantUnderAChirp) {
  const fs::path dir =
      run("motor_model", 146, {"/motor/plant_state", "/motor/model_speed", "/motor/voltage", "/motor/model_error"});
  const GraphCsv model = read_graph_csv(dir / "motor.model_speed.csv");
  const GraphCsv error = read_graph_csv(dir / "motor.model_error.csv");
  const GraphCsv truth = read_graph_csv(dir / "motor.plant_state.csv");
  ASSERT_EQ(model.t.size(), 4001u);
  ASSERT_EQ(error.t_text, model.t_text);
  const auto rows = join(model, truth);
  double worst = 0, peak = 0;
  for (std::size_t i = 0; i < model.t.size(); ++i) {
    const double d = model.v("value.0", i) - truth.v("velocity.0", rows[i]);
    EXPECT_EQ(error.v("value.0", i), d) << model.t_text[i];  // math.field and math.sum, exactly
    worst = std::max(worst, std::abs(d));
    peak = std::max(peak, std::abs(truth.v("velocity.0", rows[i])));
  }
  std::printf("motor_model: peak speed %.3f rad/s, max |model - plant| %.3g rad/s\n", peak, worst);
  // ZOH is exact for the held voltage, so what remains is the plant's RK4 error: measured
  // 1.3e-10 rad/s at a 4.8 rad/s peak.
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(worst, 1e-10 * peak);
}

TEST(PrimitivesGraph, MotorPidClosesItsLoopThroughTheKalmanPrediction) {
  const fs::path dir = run("motor_kalman_loop", 147, {"/motor/reference", "/motor/plant_state", "/motor/kalman_estimate"});
  const GraphCsv ref = read_graph_csv(dir / "motor.reference.csv");
  const GraphCsv est = read_graph_csv(dir / "motor.kalman_estimate.csv");
  const GraphCsv truth = read_graph_csv(dir / "motor.plant_state.csv");
  ASSERT_EQ(ref.t.size(), 3001u);
  const auto rows = join(ref, truth);
  double worst = 0, speed = 0;
  for (std::size_t i = 0; i < ref.t.size(); ++i) {
    worst = std::max(worst, std::abs(truth.v("position.0", rows[i]) - ref.v("position.0", i)));
    speed = std::max(speed, std::abs(truth.v("velocity.0", rows[i]) - est.v("velocity.0", i)));
  }
  std::printf("motor_kalman_loop: max |reference - angle| = %.2f mrad, max speed error %.3f rad/s\n", 1e3 * worst,
              speed);
  // Measured: 11.6 mrad (motor_pid on the encoder's 200 Hz speed: 11.7) and 0.30 rad/s.
  EXPECT_LT(worst, 0.015);
  EXPECT_LT(speed, 0.45);
  EXPECT_NEAR(truth.v("position.0", rows.back()), 1.0, 2 * 2 * M_PI / 4096);
}

}  // namespace
