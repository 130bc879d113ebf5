// graphs/icasbot/parabola.yaml through the real runtime (plugins loaded from the build, DDS topics,
// lockstep clock, recorder), then checks on the recorded CSVs against the continuous reference
// computed here from the components (Eq. 20 by trajectory::ParabolaPath, Eqs. 4-5 by
// kinematics::CableRobot), evaluated at every 1 kHz plant sample, so a 0.2 s control step is
// judged against the path it should follow, not against its own held samples:
//   - the graph's reference and drum reference are those components' values (thin adapters);
//   - eq19 at 100 Hz tracks Eq. (20) within 1 cm with no slack cable; traditional is worse;
//   - the comparison table of the four controller variants at 100 Hz and at the paper's 0.2 s step
//     (max and RMS tracking error, mean and max drum-speed error, tension range, peak duty) is
//     printed next to the paper's figures for the report (paper: traditional ~3 cm, proposed
//     ~1 cm, mean speed error < 0.7 rad/s);
//   - on the physical drum motors (variant physical, identified from Tables 2-3, so the PWM map
//     is an approximation of the plant) at the paper's 0.2 s step: traditional worse than eq19 by
//     more than 2x, eq19 within 1.5 cm, no slack cable;
//   - a slack cable in the plant stops the run with a fault that says so;
//   - the lockstep real-time factor of the default graph is printed (never asserted).

#include <gtest/gtest.h>

#include "graph_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "kinematics/cable_robot.hpp"
#include "servoflow/runner.hpp"
#include "trajectory/parabola_path.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kGraph = std::string(SERVOFLOW_SOURCE_DIR) + "/graphs/icasbot/parabola.yaml";
constexpr double kPathEnd = 5.69;  // s, Eq. (20)

using Csv = servoflow::test::GraphCsv;
using servoflow::test::read_graph_csv;

std::string c(const char* field, int i) { return std::string(field) + "." + std::to_string(i); }

struct Metrics {
  std::string name;
  servoflow::RunReport report;
  double max_err_cm = 0, rms_err_cm = 0;      // |p - p_d(t)| over 0 <= t < 5.69, at 1 kHz
  double final_err_cm = 0;                    // |p - p_d| at the last sample (t = 5.69 s, the end pose)
  double mean_speed_err = 0, max_speed_err = 0;  // |beta_dot - beta_dot_d(t)|, rad/s, all drums
  double t_min = 1e9, t_max = -1e9;           // true tension range, N
  double peak_pwm = 0;                        // max |applied duty|
  double home_tension_err = 0;                // max |T_d(0) - m g / 6| over the cables, N
  double max_tension_diff = 0;                // max |T_d - T| (dynamics' desired vs plant's true), N
  fs::path dir;
};

// The continuous reference of the graph's defaults (Eq. 20, z down, the robot file's geometry =
// make_icasbot_geometry, drum angle 0 at home).
struct Reference {
  servoflow::trajectory::ParabolaPath path;
  servoflow::kinematics::CableRobot robot{servoflow::kinematics::make_icasbot_geometry(),
                                          servoflow::kinematics::icasbot_home_pose()};
  void at(double t, servoflow::kinematics::Vector6d& x, Eigen::Matrix<double, 6, 1>& beta,
          Eigen::Matrix<double, 6, 1>& beta_dot) const {
    const auto s = path.sample(t);
    x = s.pose;
    robot.drum_angles(s.pose, beta);
    robot.drum_rates(s.pose, s.twist, beta_dot);
  }
};

servoflow::RunOptions options(const std::string& name, const std::vector<std::string>& variants, int domain,
                              const std::vector<std::string>& sets = {}) {
  servoflow::RunOptions o;
  o.graph_file = kGraph;
  o.variants = variants;
  o.sets = sets;
  o.domain = domain;
  o.progress = false;
  o.record_dir = (fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / ("icasbot_" + name)).string();
  fs::remove_all(o.record_dir);
  o.record_topics = {"/icasbot/reference_pose", "/icasbot/plant_pose",  "/icasbot/plant_drum_state",
                     "/icasbot/drum_reference", "/icasbot/pwm",         "/icasbot/tension",
                     "/icasbot/estimated_pose", "/icasbot/drum_state"};
  return o;
}

Metrics run(const std::string& name, const std::vector<std::string>& variants, int domain,
            const std::vector<std::string>& sets = {}) {
  const servoflow::RunOptions o = options(name, variants, domain, sets);
  Metrics m;
  m.name = name;
  m.report = servoflow::run_graph(o);
  m.dir = o.record_dir;
  EXPECT_EQ(m.report.exit_code, servoflow::kExitOk) << name << ": " << m.report.message;
  EXPECT_NEAR(m.report.simulated_s, kPathEnd, 1e-9) << name;

  const Reference ref;
  const Csv pose = read_graph_csv(m.dir / "icasbot.plant_pose.csv");
  const Csv drums = read_graph_csv(m.dir / "icasbot.plant_drum_state.csv");
  EXPECT_EQ(pose.t.size(), 5691u);
  EXPECT_EQ(drums.t_text, pose.t_text);
  double sum2 = 0, speed_sum = 0;
  std::size_t n = 0, speed_n = 0;
  servoflow::kinematics::Vector6d x;
  Eigen::Matrix<double, 6, 1> beta, beta_dot;
  for (std::size_t k = 0; k < pose.t.size(); ++k) {
    const double t = pose.t[k];
    ref.at(t, x, beta, beta_dot);
    double e2 = 0;
    for (int i = 0; i < 3; ++i) e2 += std::pow(pose.v(c("pose", i), k) - x[i], 2);
    const double e = std::sqrt(e2);
    if (t < kPathEnd - 1e-9) {  // the path's samples; at 5.69 itself the reference is already held
      m.max_err_cm = std::max(m.max_err_cm, 100 * e);
      sum2 += 1e4 * e2;
      ++n;
      for (int i = 0; i < 6; ++i) {
        const double se = std::abs(drums.v(c("velocity", i), k) - beta_dot[i]);
        m.max_speed_err = std::max(m.max_speed_err, se);
        speed_sum += se;
        ++speed_n;
      }
    }
    if (k + 1 == pose.t.size()) m.final_err_cm = 100 * e;
    for (int i = 0; i < 6; ++i) {
      m.t_min = std::min(m.t_min, drums.v(c("effort", i), k));
      m.t_max = std::max(m.t_max, drums.v(c("effort", i), k));
    }
  }
  m.rms_err_cm = std::sqrt(sum2 / static_cast<double>(n));
  m.mean_speed_err = speed_sum / static_cast<double>(speed_n);
  const Csv pwm = read_graph_csv(m.dir / "icasbot.pwm.csv");
  for (int i = 0; i < 6; ++i)
    for (double u : pwm.at(c("value", i))) m.peak_pwm = std::max(m.peak_pwm, std::abs(u));
  // The desired tensions (dynamics.cable_inverse, 100 Hz) against the plant's true ones at the
  // same instants; at home every cable carries 200 g (the platform mass is chosen so).
  const Csv desired = read_graph_csv(m.dir / "icasbot.tension.csv");
  std::map<std::string, std::size_t> row_of;
  for (std::size_t k = 0; k < drums.t_text.size(); ++k) row_of[drums.t_text[k]] = k;
  for (std::size_t k = 0; k < desired.t.size(); ++k) {
    const std::size_t row = row_of.at(desired.t_text[k]);
    for (int i = 0; i < 6; ++i) {
      const double td = desired.v(c("effort", i), k);
      m.max_tension_diff = std::max(m.max_tension_diff, std::abs(td - drums.v(c("effort", i), row)));
      if (k == 0) m.home_tension_err = std::max(m.home_tension_err, std::abs(td - 0.2 * 9.81));
    }
  }
  std::printf("[ icasbot  ] %-28s max %6.4f cm  rms %6.4f cm  end %6.3f cm  speed err mean %.5f max %.3f rad/s  "
              "T %.3f..%.3f N  |Td-T| %.4f N  peak duty %.3f  (%.2f s wall)\n",
              name.c_str(), m.max_err_cm, m.rms_err_cm, m.final_err_cm, m.mean_speed_err, m.max_speed_err, m.t_min,
              m.t_max, m.max_tension_diff, m.peak_pwm, m.report.wall_s);
  return m;
}

// The blocks are thin adapters: what the graph publishes as the reference and the drum reference
// is exactly what the components give at those instants.
TEST(IcasbotGraph, ReferenceAndDrumReferenceAreTheComponentsValues) {
  const Metrics m = run("eq19_reference_check", {}, 120);
  const Reference ref;
  const Csv r = read_graph_csv(m.dir / "icasbot.reference_pose.csv");
  const Csv d = read_graph_csv(m.dir / "icasbot.drum_reference.csv");
  ASSERT_EQ(r.t.size(), 570u);  // 100 Hz over 5.69 s
  ASSERT_EQ(d.t_text, r.t_text);
  servoflow::kinematics::Vector6d x;
  Eigen::Matrix<double, 6, 1> beta, beta_dot;
  double worst_pose = 0, worst_beta = 0, worst_rate = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    ref.at(r.t[k], x, beta, beta_dot);
    for (int i = 0; i < 6; ++i) {
      worst_pose = std::max(worst_pose, std::abs(r.v(c("pose", i), k) - x[i]));
      worst_beta = std::max(worst_beta, std::abs(d.v(c("position", i), k) - beta[i]));
      worst_rate = std::max(worst_rate, std::abs(d.v(c("velocity", i), k) - beta_dot[i]));
    }
  }
  // The recorder writes 17 significant digits.
  EXPECT_LT(worst_pose, 1e-14);
  EXPECT_LT(worst_beta, 1e-12);
  EXPECT_LT(worst_rate, 1e-12);
  // The end of Eq. (20): 5 cm across, 25 cm down, and the drums pay out ~16 rad (25 cm / 1.5 cm).
  EXPECT_NEAR(r.v("pose.0", r.t.size() - 1), 0.05, 1e-15);
  EXPECT_NEAR(r.v("pose.2", r.t.size() - 1), 1.10, 1e-14);
  EXPECT_LT(d.v("position.0", d.t.size() - 1), -10.0);
  // The estimate the controllers see stays within a millimetre of the truth.
  const Csv est = read_graph_csv(m.dir / "icasbot.estimated_pose.csv");
  const Csv truth = read_graph_csv(m.dir / "icasbot.plant_pose.csv");
  std::map<std::string, std::size_t> row;
  for (std::size_t k = 0; k < truth.t.size(); ++k) row[truth.t_text[k]] = k;
  double worst_est = 0;
  for (std::size_t k = 0; k < est.t.size(); ++k)
    for (int i = 0; i < 3; ++i)
      worst_est = std::max(worst_est, std::abs(est.v(c("pose", i), k) - truth.v(c("pose", i), row.at(est.t_text[k]))));
  EXPECT_LT(worst_est, 1e-3);
  std::printf("[ icasbot  ] worst |estimated - true| position %.3g m\n", worst_est);
}

TEST(IcasbotGraph, ControllerComparisonAt100HzAndAtThePapersStep) {
  const std::vector<std::string> controllers = {"traditional", "speed_feedforward", "eq18", "eq19"};
  std::map<std::string, Metrics> at100, at5;
  for (const auto& v : controllers) at100[v] = run(v + "_100Hz", {v}, 121);
  for (const auto& v : controllers) at5[v] = run(v + "_200ms", {v, "step_200ms"}, 122);

  // The proposed law (eq19, 100 Hz) within 1 cm, no slack cable (a slack cable would have stopped
  // the run; the recorded tensions are positive throughout).
  const Metrics& best = at100["eq19"];
  EXPECT_LE(best.max_err_cm, 1.0);
  EXPECT_GT(best.t_min, 0.0);
  EXPECT_LE(best.peak_pwm, 1.0);
  // Each variant's figures as measured (lockstep runs are deterministic), within 5 %: a broken
  // term (e.g. the PWM map's torque feedforward removed: eq19 0.19 -> 0.62 cm) must not pass.
  struct Expected {
    const char* name;
    double max_cm, rms_cm, mean_speed;
  };
  const Expected expected100[] = {{"traditional", 3.3933, 2.2637, 0.53120},
                                  {"speed_feedforward", 0.6349, 0.3490, 0.12196},
                                  {"eq18", 0.2161, 0.0587, 0.04343},
                                  {"eq19", 0.1912, 0.0557, 0.04219}};
  const Expected expected5[] = {{"traditional", 3.4390, 2.2522, 0.54062},
                                {"speed_feedforward", 0.6181, 0.3269, 0.12877},
                                {"eq18", 0.1951, 0.0731, 0.06401},
                                {"eq19", 0.2022, 0.0757, 0.06838}};
  for (auto [table, rows] : {std::pair{&at100, expected100}, std::pair{&at5, expected5}})
    for (int i = 0; i < 4; ++i) {
      const Expected& e = rows[i];
      const Metrics& m = (*table)[e.name];
      EXPECT_NEAR(m.max_err_cm, e.max_cm, 0.05 * e.max_cm) << m.name;
      EXPECT_NEAR(m.rms_err_cm, e.rms_cm, 0.05 * e.rms_cm) << m.name;
      EXPECT_NEAR(m.mean_speed_err, e.mean_speed, 0.05 * e.mean_speed) << m.name;
      // The desired tensions the controller is given: 200 g per cable at home, and within the
      // measured 0.10-0.21 N of the plant's true tensions along the path (rigid cables).
      EXPECT_LT(m.home_tension_err, 5e-3) << m.name;
      EXPECT_LT(m.max_tension_diff, 0.25) << m.name;
    }
  for (auto* table : {&at100, &at5}) {
    const Metrics& trad = (*table)["traditional"];
    const Metrics& prop = (*table)["eq19"];
    EXPECT_GT(trad.max_err_cm, prop.max_err_cm) << trad.name;
    EXPECT_GT(trad.rms_err_cm, prop.rms_err_cm) << trad.name;
    EXPECT_GT(trad.mean_speed_err, prop.mean_speed_err) << trad.name;
    for (const auto& [k, m] : *table) EXPECT_GT(m.t_min, 0.0) << m.name;
  }

  std::printf("\n[ icasbot  ] Eq. (20) parabola, error |p - p_d(t)| over 0 <= t < 5.69 s at 1 kHz; speed error over all drums\n");
  std::printf("[ icasbot  ] %-18s %-6s %8s %8s %8s %9s %9s %15s %8s\n", "variant", "step", "max cm", "rms cm",
              "end cm", "mean r/s", "max r/s", "tension N", "duty");
  for (auto* table : {&at100, &at5})
    for (const auto& v : controllers) {
      const Metrics& m = (*table)[v];
      std::printf("[ icasbot  ] %-18s %-6s %8.3f %8.3f %8.3f %9.3f %9.3f %7.3f..%-7.3f %8.3f\n", v.c_str(),
                  table == &at100 ? "10ms" : "200ms", m.max_err_cm, m.rms_err_cm, m.final_err_cm, m.mean_speed_err,
                  m.max_speed_err, m.t_min, m.t_max, m.peak_pwm);
    }
  std::printf("[ icasbot  ] paper (experiment): traditional ~3 cm, proposed ~1 cm, mean speed error < 0.7 rad/s\n\n");
}

// The tables' PWM is only as good as the calibration: a motor that needs 20 % more duty than the
// tables say (plant_mismatch 1.2) is left to the feedback. Reported, and it must still track far
// better than the traditional controller does on the nominal motor.
TEST(IcasbotGraph, Eq19WithAWeakerMotorThanCalibrated) {
  const Metrics weak = run("eq19_mismatch_1.2", {}, 123, {"plant.plant_mismatch=1.2"});
  const Metrics trad = run("traditional_mismatch_1.2", {"traditional"}, 123, {"plant.plant_mismatch=1.2"});
  EXPECT_LT(weak.max_err_cm, trad.max_err_cm);
  EXPECT_GT(weak.t_min, 0.0);
}

// The paper's comparison on the physical drum motors (DC motor + gearbox + friction identified from
// Tables 2 and 3): the feedforward no longer inverts the plant exactly, as on the rig. Issue 18's
// bounds, and the measured figures within 5 % so a changed model or law does not pass silently.
TEST(IcasbotGraph, ComparisonOnThePhysicalMotorsAtThePapersStep) {
  const Metrics trad = run("traditional_physical_200ms", {"traditional", "step_200ms", "physical"}, 209);
  const Metrics eq19 = run("eq19_physical_200ms", {"eq19", "step_200ms", "physical"}, 209);
  EXPECT_GT(trad.max_err_cm, 2.0 * eq19.max_err_cm);
  EXPECT_LE(eq19.max_err_cm, 1.5);
  EXPECT_GT(trad.t_min, 0.0);
  EXPECT_GT(eq19.t_min, 0.0);
  EXPECT_NEAR(trad.max_err_cm, 3.5073, 0.05 * 3.5073);
  EXPECT_NEAR(eq19.max_err_cm, 0.2439, 0.05 * 0.2439);
  EXPECT_NEAR(eq19.mean_speed_err, 0.07197, 0.05 * 0.07197);
}

// A slack cable is a fault of the plant: the run stops and the message says which and how slack.
// Eq. (20) as printed stops from 8.8 cm/s to rest at 5.69 s; run on with the end held (hold_end),
// the feedforward flips to the holding duty at once, the geared drums brake hard and unevenly, and
// with the assumed geometry a cable goes slack within 40 ms of the stop. (The traditional PID
// brakes more gently and gets through; printed for the report.)
TEST(IcasbotGraph, SlackCableStopsTheRunWithAFault) {
  servoflow::RunOptions o = options("slack", {"hold_end"}, 124);
  o.record_dir.clear();
  const servoflow::RunReport r = servoflow::run_graph(o);
  EXPECT_EQ(r.exit_code, servoflow::kExitError);
  EXPECT_NE(r.message.find("slack cable"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("'plant'"), std::string::npos) << r.message;
  EXPECT_GT(r.simulated_s, kPathEnd);
  EXPECT_LT(r.simulated_s, kPathEnd + 0.1);
  std::printf("[ icasbot  ] eq19, hold_end: %s\n", r.message.c_str());
  servoflow::RunOptions t = options("slack_traditional", {"traditional", "hold_end"}, 124);
  t.record_dir.clear();
  const servoflow::RunReport rt = servoflow::run_graph(t);
  std::printf("[ icasbot  ] traditional, hold_end: %s\n", rt.message.c_str());
}

// The waypoint path (trajectory.waypoints) through the same graph: the recorded reference passes
// through the waypoints, and eq19 follows it (up and down, with a yaw) as closely as the parabola.
TEST(IcasbotGraph, WaypointPathIsTrackedToo) {
  const servoflow::RunOptions o = options("waypoints", {"waypoints"}, 126);
  const servoflow::RunReport rep = servoflow::run_graph(o);
  ASSERT_EQ(rep.exit_code, servoflow::kExitOk) << rep.message;
  const Csv ref = read_graph_csv(fs::path(o.record_dir) / "icasbot.reference_pose.csv");
  const Csv pose = read_graph_csv(fs::path(o.record_dir) / "icasbot.plant_pose.csv");
  std::map<std::string, std::size_t> row;
  for (std::size_t k = 0; k < pose.t.size(); ++k) row[pose.t_text[k]] = k;
  const double times[] = {0.0, 1.5, 3.5, 5.5};
  const double points[][6] = {{0.0, 0.0, 0.85, 0, 0, 0}, {0.03, 0.02, 0.92, 0, 0, 0}, {-0.02, 0.01, 1.02, 0, 0, 0.02},
                              {0.0, 0.0, 0.95, 0, 0, 0}};
  double worst = 0, worst_yaw = 0;
  int hits = 0;
  for (std::size_t k = 0; k < ref.t.size(); ++k) {
    for (int w = 0; w < 4; ++w)
      if (std::abs(ref.t[k] - times[w]) < 1e-9) {
        ++hits;
        for (int i = 0; i < 6; ++i) EXPECT_NEAR(ref.v(c("pose", i), k), points[w][i], 1e-12);
      }
    const std::size_t j = row.at(ref.t_text[k]);
    double e2 = 0;
    for (int i = 0; i < 3; ++i) e2 += std::pow(pose.v(c("pose", i), j) - ref.v(c("pose", i), k), 2);
    worst = std::max(worst, std::sqrt(e2));
    worst_yaw = std::max(worst_yaw, std::abs(pose.v("pose.5", j) - ref.v("pose.5", k)));
  }
  EXPECT_EQ(hits, 4);
  EXPECT_LT(worst, 0.01);
  std::printf("[ icasbot  ] waypoints, eq19 at 100 Hz: max position error %.3f cm, max yaw error %.4f rad\n", 100 * worst,
              worst_yaw);
}

// Lockstep real-time factor of the default graph (eq19, 100 Hz control, 1 kHz plant), with and
// without recording. Printed only: timing is never asserted in a test.
TEST(IcasbotGraph, RealTimeFactorIsReported) {
  servoflow::RunOptions o = options("rtf", {}, 125);
  o.record_dir.clear();
  o.record_topics.clear();
  double best = 0;
  for (int i = 0; i < 3; ++i) {
    const servoflow::RunReport r = servoflow::run_graph(o);
    ASSERT_EQ(r.exit_code, servoflow::kExitOk) << r.message;
    best = std::max(best, r.simulated_s / r.wall_s);
  }
  std::printf("[ icasbot  ] lockstep real-time factor, parabola.yaml eq19 (100 Hz control, 1 kHz plant), no recording: "
              "%.0fx (best of 3)\n", best);
}

}  // namespace
