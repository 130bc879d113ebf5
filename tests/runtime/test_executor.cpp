// Executor semantics, end to end through the real runtime, plugins and DDS: values, schedule,
// multi-rate latching, faults and safe state, determinism, and the motor_pid example's tracking.
// Every test uses its own DDS domain so tests running in parallel do not hear each other.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "servoflow/runner.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace servoflow;
using servoflow::test::read_csv;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("servoflow_exec_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

fs::path write_graph(const fs::path& dir, const std::string& text) {
  fs::path f = dir / "graph.yaml";
  std::ofstream(f) << text;
  return f;
}

RunReport run(const fs::path& graph, const fs::path& record, int domain, std::vector<std::string> variants = {},
              std::vector<std::string> sets = {}) {
  RunOptions o;
  o.graph_file = graph.string();
  o.record_dir = record.string();
  o.domain = domain;
  o.progress = false;
  o.variants = std::move(variants);
  o.sets = std::move(sets);
  return run_graph(o);
}

TEST(Executor, ValuesFlowInScheduleOrderWithinAnInstant) {
  fs::path d = temp_dir("ramp");
  fs::path g = write_graph(d, R"(
include: [)" SERVOFLOW_SOURCE_DIR R"(/tests/runtime/graphs/definitions.yaml]
clock: {mode: lockstep, period: 1ms, duration: 0.5s}
nodes:
  g: {plugin: test.gain, rate: 500Hz, params: {gain: "${robot.gain}"}, inputs: {in: /x}, outputs: {out: /y}}
  src: {plugin: test.source, params: {slope: 2.0, offset: "${robot.offset}"}, outputs: {out: /x}}
)");
  RunReport r = run(g, d / "rec", 71);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  auto y = read_csv(d / "rec" / "y.csv");
  ASSERT_EQ(y.header, (std::vector<std::string>{"t", "seq", "value.0"}));
  ASSERT_EQ(y.rows.size(), 251u);  // 0, 2 ms, ..., 500 ms
  for (std::size_t i = 0; i < y.rows.size(); ++i) {
    double t = y.rows[i][0];
    EXPECT_EQ(y.rows[i][1], static_cast<double>(i + 1));
    EXPECT_DOUBLE_EQ(y.rows[i][2], 3.0 * (0.25 + 2.0 * t)) << "the writer runs before its reader in the same instant";
  }
  EXPECT_TRUE(fs::exists(d / "rec" / "run.yaml"));
}

TEST(Executor, BlocksWithoutFeedthroughSeeTheStartOfTheInstant) {
  fs::path d = temp_dir("latch");
  fs::path g = write_graph(d, R"(
clock: {mode: lockstep, period: 1ms, duration: 5ms}
nodes:
  src: {plugin: test.source, params: {slope: 1000.0, offset: 1.0}, outputs: {out: /x}}
  hold: {plugin: test.delay, rate: 10kHz, inputs: {in: /x}, outputs: {out: /h}}
)");
  RunReport r = run(g, d / "rec", 72);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  auto h = read_csv(d / "rec" / "h.csv");
  ASSERT_EQ(h.rows.size(), 51u);
  for (const auto& row : h.rows) {
    double t = row[0];
    int tick = static_cast<int>(std::lround(t * 1e4));
    // The source (1 kHz) published at every whole ms strictly before t: 1 + 1000 * that time.
    double expected = tick == 0 ? 0.0 : 1.0 + std::floor((tick - 1) / 10.0) * 1e-3 * 1000.0;
    EXPECT_DOUBLE_EQ(row[2], expected) << "t = " << t;
  }
}

const char* kFaultGraph = R"(
clock: {mode: lockstep, period: 1ms, duration: 1s}
nodes:
  src: {plugin: test.source, params: {slope: 10.0, offset: 1.0}, outputs: {out: /x}}
  f: {plugin: test.fault, params: {at: 0.1}, inputs: {in: /x}, outputs: {out: /c}}
  drv: {plugin: driver.sim, params: {min: -100, max: 100}, inputs: {command: /c}, outputs: {applied: /v}}
variants:
  throws: {nodes: {f: {plugin: test.throw, params: {at: 0.1}}}}
  nan: {nodes: {f: {plugin: test.nan, params: {at: 0.2}}}}
)";

void expect_safe_final_row(const fs::path& csv, double stop_t) {
  auto v = read_csv(csv);
  ASSERT_GE(v.rows.size(), 2u);
  const auto& last = v.rows.back();
  EXPECT_EQ(last[2], 0.0) << "the driver's last published command is its safe state";
  EXPECT_NEAR(last[0], stop_t, 1.5e-3);
  EXPECT_NE(v.rows[v.rows.size() - 2][2], 0.0) << "and it was driving before the stop";
}

TEST(Executor, NodeFaultStopsTheRunAndZeroesDrivers) {
  fs::path d = temp_dir("fault");
  RunReport r = run(write_graph(d, kFaultGraph), d / "rec", 73);
  EXPECT_EQ(r.exit_code, kExitError);
  EXPECT_NE(r.message.find("node 'f' faulted at t = 0.1"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("test fault"), std::string::npos) << r.message;
  expect_safe_final_row(d / "rec" / "v.csv", 0.1);
}

TEST(Executor, ExceptionFromStepFaultsTheNode) {
  fs::path d = temp_dir("throw");
  RunReport r = run(write_graph(d, kFaultGraph), d / "rec", 74, {"throws"});
  EXPECT_EQ(r.exit_code, kExitError);
  EXPECT_NE(r.message.find("node 'f' threw from step(): test exception"), std::string::npos) << r.message;
  expect_safe_final_row(d / "rec" / "v.csv", 0.1);
}

TEST(Executor, NanReachingADriverStopsBeforeItIsApplied) {
  fs::path d = temp_dir("nan");
  RunReport r = run(write_graph(d, kFaultGraph), d / "rec", 75, {"nan"});
  EXPECT_EQ(r.exit_code, kExitError);
  EXPECT_NE(r.message.find("NaN/Inf reached driver 'drv' on input 'command' (/c)"), std::string::npos) << r.message;
  expect_safe_final_row(d / "rec" / "v.csv", 0.2);
  auto v = read_csv(d / "rec" / "v.csv");
  for (const auto& row : v.rows) EXPECT_TRUE(std::isfinite(row[2]));
}

const fs::path kMotorPid = fs::path(SERVOFLOW_SOURCE_DIR) / "graphs/examples/motor_pid.yaml";

TEST(Executor, LockstepRunsAreByteIdentical) {
  fs::path d = temp_dir("determinism");
  ASSERT_EQ(run(kMotorPid, d / "a", 76).exit_code, 0);
  ASSERT_EQ(run(kMotorPid, d / "b", 76).exit_code, 0);
  int files = 0;
  for (const auto& e : fs::directory_iterator(d / "a")) {
    if (e.path().extension() != ".csv") continue;
    ++files;
    EXPECT_EQ(servoflow::test::slurp(e.path()), servoflow::test::slurp(d / "b" / e.path().filename()))
        << e.path().filename();
  }
  EXPECT_EQ(files, 6);
}

// Tolerances of the example: during the move (a = 0.5 rad, T = 1 s, from t = 0.5 s) the PID lags
// the reference; measured 0.0117 rad, allowed 0.015. After t = 3 s the error is encoder-limited:
// allowed 2 counts of the 4096-count encoder (3.07e-3 rad).
TEST(Executor, MotorPidTracksItsProfile) {
  fs::path d = temp_dir("motor_pid");
  ASSERT_EQ(run(kMotorPid, d, 77).exit_code, 0);
  auto ref = read_csv(d / "motor.reference.csv");
  auto truth = read_csv(d / "motor.plant_state.csv");
  auto volts = read_csv(d / "motor.voltage.csv");
  ASSERT_EQ(ref.rows.size(), 10001u);
  ASSERT_EQ(truth.rows.size(), 100001u);
  double max_move = 0, max_rest = 0;
  for (std::size_t i = 0; i < ref.rows.size(); ++i) {
    double t = ref.rows[i][0];
    double e = std::abs(ref.rows[i][2] - truth.rows[i * 10][2]);
    ASSERT_DOUBLE_EQ(truth.rows[i * 10][0], t);
    (t < 3.0 ? max_move : max_rest) = std::max(t < 3.0 ? max_move : max_rest, e);
  }
  EXPECT_LT(max_move, 0.015);
  EXPECT_LT(max_rest, 2 * 2 * M_PI / 4096);
  EXPECT_GT(max_move, 1e-3) << "a PID on an encoder does lag: a zero error would mean the test reads the wrong file";
  for (const auto& row : volts.rows) EXPECT_LE(std::abs(row[2]), 24.0);
}

TEST(Executor, RealtimeRunReportsPerGroupStatistics) {
  RunOptions o;
  o.graph_file = kMotorPid.string();
  o.mode = "realtime";
  o.duration_s = 0.2;
  o.domain = 78;
  o.progress = false;
  RunReport r = run_graph(o);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  ASSERT_EQ(r.groups.size(), 2u);
  // Every instant was either run or, when the loop was a whole tick late, skipped and counted.
  std::int64_t t10k = 0, t1k = 0;
  for (const auto& g : r.groups) (g.rate_hz > 5000 ? t10k : t1k) = g.ticks + g.skipped;
  EXPECT_EQ(t10k, 2001);
  EXPECT_EQ(t1k, 201);
  EXPECT_GE(r.wall_s, 0.2) << "realtime follows the wall clock";
}

}  // namespace

// A guard on a driver (docs/safety.md), in lockstep: a ramp through test.driver reaches the
// saturation level at t = 0.5 s; 90 of the 100 steps of the window are saturated at 0.589 s.
TEST(Executor, SaturationGuardStopsTheRunNamingTheChannelAndTheTime) {
  fs::path d = temp_dir("guard");
  const fs::path g = write_graph(d, R"(
clock: {mode: lockstep, period: 1ms, duration: 2s}
nodes:
  src: {plugin: test.source, outputs: {out: /x}}
  drv:
    plugin: test.driver
    inputs: {in: /x}
    outputs: {out: /v}
    guards: {saturation: {level: 0.4999, window: 0.1s, fraction: 0.9}}
)");
  RunReport r = run(g, d / "rec", 205);
  EXPECT_EQ(r.exit_code, kExitError);
  EXPECT_NE(r.message.find("guard saturation of driver 'drv': channel 0 at |applied| >= 0.4999 for 0.09 s of the last "
                           "0.1 s (90 %, limit 90 %); last value 0.589"),
            std::string::npos)
      << r.message;
  expect_safe_final_row(d / "rec" / "v.csv", 0.589);
}
