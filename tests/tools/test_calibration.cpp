// The ICaSbot calibration end to end (Sections 4.1-4.2): graphs/icasbot/calibrate.yaml at both
// loads in lockstep against the sim drum motors (built from Tables 2 and 3), then `servoflow fit`,
// whose tables are compared here, independently of the tool's own --compare, with the tables
// the motors were built from: PWM predicted on a grid of speeds and both loads, and coefficients.
// Then the same round trip on the physical drum motors (motor_model: physical), whose tables come
// back only as well as the identification reproduced them. Then the tool's errors for bad input.
// DDS domains 180-189, 212.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "motor/hanging_load_drum.hpp"
#include "pwm_map/pwm_tables.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::slurp;
namespace pm = servoflow::pwm_map;

namespace {

const fs::path kSource = SERVOFLOW_SOURCE_DIR;
const fs::path kGraph = kSource / "graphs" / "icasbot" / "calibrate.yaml";
const fs::path kExperiment = kSource / "graphs" / "icasbot" / "calibrate_both_loads.yaml";
const fs::path kRobot = kSource / "graphs" / "icasbot" / "robot.yaml";
constexpr double kTau[2] = {0.015 * 0.2 * 9.81, 0.015 * 0.46 * 9.81};

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::vector<pm::PwmPolynomial> rows(const YAML::Node& t, const std::string& regime, const std::string& dir) {
  std::vector<pm::PwmPolynomial> out;
  for (const auto& r : t["pwm_tables"][regime][dir]) {
    auto v = r.as<std::vector<double>>();
    EXPECT_EQ(v.size(), 5u);
    out.push_back({v[0], v[1], v[2], v[3], v[4]});
  }
  return out;
}

// Largest |PWM_a - PWM_b| over n = from..50 rpm (step 5) at both calibration loads.
double max_pwm_difference(const pm::PwmPolynomial& a, const pm::PwmPolynomial& b, double from = 5.0) {
  double m = 0.0;
  for (double n = from; n <= 50.0 + 1e-9; n += 5.0)
    for (double tau : kTau) m = std::max(m, std::abs(a(n, tau) - b(n, tau)));
  return m;
}

// The sim motor's own transient, by a second method: the duty (fraction) at which the drum
// (components/motor, no graph, no encoder), started from rest under the hanging mass, turns at a
// mean n rpm over the first 0.2 s; bisection on the duty. -1 when it needs more than max_duty.
double sim_transient_duty(int motor, int dir, double mass, double n_rpm, double max_duty) {
  namespace mo = servoflow::motor;
  auto mean_rpm = [&](double duty) {
    mo::HangingLoadDrum d(mo::icasbot_drum_motor_params(motor), mo::HangingLoad{mass, 0.015, 9.81});
    d.step(dir * duty, 0.2);
    return std::abs(d.state().angle) / 0.2 * 60.0 / (2.0 * M_PI);
  };
  if (mean_rpm(max_duty) < n_rpm) return -1.0;
  double lo = 0.0, hi = max_duty;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mean_rpm(mid) < n_rpm ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A short sweep recorded into `dir` (3 levels up, 3 down: 6 steps of 3 s), with extra --set overrides.
int record_short(const fs::path& dir, int domain, std::vector<std::string> sets, std::string* err = nullptr) {
  std::vector<std::string> args{"run", kGraph.string(), "--record", dir.string(), "--domain", std::to_string(domain), "--no-progress",
                                "--set", "sweep.up.from=0.17", "--set", "sweep.up.to=0.21", "--set", "sweep.up.increment=0.02",
                                "--set", "sweep.down.from=0.10", "--set", "sweep.down.to=0.12", "--set",
                                "sweep.down.increment=0.01", "--set", "clock.duration=18.5s"};
  for (auto& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  Child c(args);
  const int rc = c.wait();
  if (err) *err = c.err();
  return rc;
}

}  // namespace

TEST(Calibration, SweepOnTheSimMotorsGivesBackTheTables) {
  const fs::path out = out_dir("calibration");
  const auto t0 = std::chrono::steady_clock::now();
  Child exp({"experiment", kExperiment.string(), "--out", out.string(), "--domain", "180", "--jobs", "2", "--no-progress"},
            (out / "experiment.out").string());
  ASSERT_EQ(exp.wait(), 0) << exp.err() << slurp(out / "experiment.out");
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fs::path tables = out / "tables.yaml";
  Child fit({"fit", out.string(), "--out", tables.string(), "--compare", kRobot.string(), "--steps", (out / "steps.csv").string()},
            (out / "fit.out").string());
  ASSERT_EQ(fit.wait(), 0) << fit.err() << slurp(out / "fit.out");
  const std::string report = slurp(out / "fit.out");
  std::printf("%s", report.c_str());
  EXPECT_NE(report.find("2 loads"), std::string::npos);
  EXPECT_NE(report.find("R^2"), std::string::npos);

  // --steps: every step of both runs (2 loads x 6 motors x 102 steps), and each steady-state speed
  // is Table 3's inverse at its duty and load (the motor's exact equilibrium) to the encoder's 0.05 rpm.
  {
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(out / "steps.csv");
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "run,motor,torque_Nm,duty,direction,start_s,end_s,transient_rpm,steady_rpm,settle_change_rpm");
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      rows.push_back(cells);
    }
    ASSERT_EQ(rows.size(), 2u * 6u * 102u);
    double worst = 0.0;
    int checked = 0;
    for (const auto& r : rows) {
      const int motor = std::stoi(r[1]) - 1;
      const double tau = std::stod(r[2]), duty = std::stod(r[3]), steady = std::stod(r[8]);
      const servoflow::motor::DrumMotor m(servoflow::motor::icasbot_drum_motor_params(motor));
      const double want = m.steady_state_speed(duty, tau) * 60.0 / (2.0 * M_PI);
      const double breakaway = std::abs(duty) > (duty > 0 ? pm::kIcasbotTable2[motor].up(0, tau) : pm::kIcasbotTable2[motor].down(0, tau)) / 100;
      if (!breakaway) continue;  // held by the gearbox: the drum never started
      worst = std::max(worst, std::abs(steady - want));
      ++checked;
    }
    std::printf("steady-state speeds of %d started steps vs Table 3's inverse: worst %.4f rpm\n", checked, worst);
    EXPECT_GT(checked, 1000);
    EXPECT_LT(worst, 0.06);
  }

  // The file is the robot file's pwm_tables block: it parses, and the robot file's anchors are there.
  const std::string text = slurp(tables);
  EXPECT_NE(text.find("transient: &table2"), std::string::npos);
  EXPECT_NE(text.find("steady_state: &table3"), std::string::npos);
  const YAML::Node y = YAML::LoadFile(tables.string());
  double worst_ss = 0.0, worst_ss_coef = 0.0, worst_tr = 0.0, sum_tr = 0.0, worst_tr_sim = 0.0;
  int sim_points = 0;
  for (const char* dir : {"up", "down"}) {
    const auto ss = rows(y, "steady_state", dir);
    const auto tr = rows(y, "transient", dir);
    ASSERT_EQ(ss.size(), 6u);
    ASSERT_EQ(tr.size(), 6u);
    for (std::size_t m = 0; m < 6; ++m) {
      const bool up = std::string(dir) == "up";
      const pm::PwmPolynomial& t3 = up ? pm::kIcasbotTable3[m].up : pm::kIcasbotTable3[m].down;
      const pm::PwmPolynomial& t2 = up ? pm::kIcasbotTable2[m].up : pm::kIcasbotTable2[m].down;
      worst_ss = std::max(worst_ss, max_pwm_difference(ss[m], t3));
      const double got[5] = {ss[m].d, ss[m].e, ss[m].f, ss[m].a, ss[m].b};
      const double want[5] = {t3.d, t3.e, t3.f, t3.a, t3.b};
      for (int k = 0; k < 5; ++k) worst_ss_coef = std::max(worst_ss_coef, std::abs(got[k] - want[k]) / std::abs(want[k]));
      EXPECT_EQ(tr[m].d, 0.0) << "Table 2's form is quadratic";
      // Against the sim motor's own start from rest, within the sweep's levels (0.52 up, 0.32 down).
      for (int load = 0; load < 2; ++load)
        for (double n = 5.0; n <= 50.0 + 1e-9; n += 5.0) {
          const double duty = sim_transient_duty(static_cast<int>(m), up ? 1 : -1, load ? 0.46 : 0.2, n, up ? 0.52 : 0.32);
          if (duty < 0.0) continue;
          worst_tr_sim = std::max(worst_tr_sim, std::abs(tr[m](n, kTau[load]) - 100.0 * duty));
          ++sim_points;
        }
      const double dt = max_pwm_difference(tr[m], t2);
      worst_tr = std::max(worst_tr, dt);
      sum_tr += dt;
    }
  }
  std::printf("calibration round trip (%.1f s wall for both loads, 2 x 306.5 s simulated, 2 jobs):\n"
              "  steady state vs Table 3: max |dPWM| %.4f %% on n = 5..50 rpm at both loads, worst relative coefficient %.2e\n"
              "  transient vs the sim motor's own start from rest: max |dPWM| %.3f %% (%d grid points)\n"
              "  transient vs Table 2:    max |dPWM| %.3f %% (mean of the 12 equations' maxima %.3f %%)\n",
              run_s, worst_ss, worst_ss_coef, worst_tr_sim, sim_points, worst_tr, sum_tr / 12.0);
  // Steady state: the sim motor inverts Table 3 exactly; what is left is the encoder (one count
  // over the 0.5 s window = 0.05 rpm, ~0.02 % PWM) averaged by the least squares.
  EXPECT_LT(worst_ss, 0.05);
  // Transient: the measurement (segmentation, 0.2 s window, encoder, graph timing) against a
  // direct simulation of the same motor; what is left is the quadratic form (the sim's curve is
  // not exactly quadratic) and one count over 0.2 s (0.125 rpm).
  EXPECT_GT(sim_points, 200);
  EXPECT_LT(worst_tr_sim, 2.0);  // measured 1.47 % (motor 3 up, whose curve bends most)
  // Against Table 2 itself: the sim motor is not Table 2 by construction (only Table 2's
  // intercept, its breakaway duty, is built in; its start from rest follows from the inertia and
  // Table 3), so the fit gives back Table 2 only as closely as the motor reproduces it (docs/results/icasbot.md).
  EXPECT_LT(worst_tr, 20.0);
  EXPECT_LT(sum_tr / 12.0, 7.0);
}

// The sweep on the physical motors (identified from Tables 2-3 in docs/drum-motor-physics.md): the
// fitted tables differ from the paper's by (model - table) + (fit - model). The first is the
// identification's residual per motor and direction (its accuracy table, n = 0-50 rpm, both loads,
// checked by tests/unit/motor/test_drum_motor_identification.cpp); the second is the polynomial
// through the model's non-polynomial curve plus encoder counts, measured <= 0.2 % PWM: bound +0.1 %
// steady state, +0.3 % transient. Measured worst: Table 3 0.76 %, Table 2 9.58 % (motor 3 up,
// which no monotone motor reproduces), 2.51 % without it.
TEST(Calibration, SweepOnThePhysicalMotorsGivesBackTheTablesWithinTheIdentificationsResiduals) {
  const fs::path out = out_dir("calibration_physical");
  Child exp({"experiment", kExperiment.string(), "--out", out.string(), "--domain", "212", "--jobs", "2", "--no-progress",
             "--set", "plant.motor_model=physical"},
            (out / "experiment.out").string());
  ASSERT_EQ(exp.wait(), 0) << exp.err() << slurp(out / "experiment.out");
  const fs::path tables = out / "tables.yaml";
  Child fit({"fit", out.string(), "--out", tables.string()}, (out / "fit.out").string());
  ASSERT_EQ(fit.wait(), 0) << fit.err() << slurp(out / "fit.out");
  // Identification residuals, max |dPWM| %, motors 1-6 (docs/drum-motor-physics.md, Accuracy).
  const double ident_t3[2][6] = {{0.24, 0.26, 1.04, 0.21, 0.80, 0.43}, {0.44, 0.15, 0.12, 0.28, 0.38, 0.12}};
  const double ident_t2[2][6] = {{1.13, 1.50, 9.82, 1.64, 1.74, 1.31}, {1.19, 1.55, 3.70, 2.40, 1.63, 1.15}};
  const YAML::Node y = YAML::LoadFile(tables.string());
  double worst_ss = 0.0, worst_tr = 0.0;
  for (int d = 0; d < 2; ++d) {
    const bool up = d == 0;
    const auto ss = rows(y, "steady_state", up ? "up" : "down");
    const auto tr = rows(y, "transient", up ? "up" : "down");
    ASSERT_EQ(ss.size(), 6u);
    ASSERT_EQ(tr.size(), 6u);
    for (std::size_t m = 0; m < 6; ++m) {
      const double e3 = max_pwm_difference(ss[m], up ? pm::kIcasbotTable3[m].up : pm::kIcasbotTable3[m].down);
      const double e2 = max_pwm_difference(tr[m], up ? pm::kIcasbotTable2[m].up : pm::kIcasbotTable2[m].down);
      EXPECT_LE(e3, ident_t3[d][m] + 0.1) << "Table 3, motor " << m + 1 << (up ? " up" : " down");
      EXPECT_LE(e2, ident_t2[d][m] + 0.3) << "Table 2, motor " << m + 1 << (up ? " up" : " down");
      worst_ss = std::max(worst_ss, e3);
      worst_tr = std::max(worst_tr, e2);
    }
  }
  // And the figures as measured (deterministic), so a changed model does not pass silently.
  EXPECT_NEAR(worst_ss, 0.7625, 0.01);
  EXPECT_NEAR(worst_tr, 9.5772, 0.01);
  std::printf("physical motors: fitted tables vs the paper's, worst steady state %.4f %% PWM, transient %.4f %% PWM\n",
              worst_ss, worst_tr);
}

TEST(Calibration, FitRejectsBadInput) {
  const fs::path out = out_dir("calibration_bad");
  // --help, and a usage error without --out.
  Child help({"fit", "--help"}, (out / "help.out").string());
  EXPECT_EQ(help.wait(), 0);
  EXPECT_NE(slurp(out / "help.out").find("--steady-window"), std::string::npos);
  Child usage({"fit", out.string()});
  EXPECT_EQ(usage.wait(), 2);

  // A folder without recordings.
  fs::create_directories(out / "empty");
  Child empty({"fit", (out / "empty").string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(empty.wait(), 1);
  EXPECT_NE(empty.err().find("no calibration recordings"), std::string::npos) << empty.err();

  // A recording of another graph.
  const fs::path other = out / "other";
  Child run({"run", (kSource / "graphs" / "examples" / "jog.yaml").string(), "--record", other.string(), "--domain", "186",
             "--no-progress", "--set", "clock.duration=0.1s"});
  ASSERT_EQ(run.wait(), 0) << run.err();
  Child not_cal({"fit", other.string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(not_cal.wait(), 1);
  EXPECT_NE(not_cal.err().find("not a calibration recording"), std::string::npos) << not_cal.err();

  // One load only, then too few steps (a short sweep at both loads).
  const fs::path light = out / "light", heavy = out / "heavy";
  std::string err;
  ASSERT_EQ(record_short(light, 182, {}, &err), 0) << err;
  Child one({"fit", light.string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(one.wait(), 1);
  EXPECT_NE(one.err().find("one load only"), std::string::npos) << one.err();
  ASSERT_EQ(record_short(heavy, 183, {"sweep.load_mass=0.46", "plant.mass=0.46"}, &err), 0) << err;
  Child few({"fit", light.string(), heavy.string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(few.wait(), 1);
  EXPECT_NE(few.err().find("too few steps: motor "), std::string::npos) << few.err();
  EXPECT_NE(few.err().find("usable step(s), needs "), std::string::npos) << few.err();
  EXPECT_NE(few.err().find("widen the sweep's PWM range"), std::string::npos) << few.err();

  // A folder given twice (also under another spelling) is refused, not counted twice.
  for (const std::string& again : {light.string(), (light / ".." / light.filename()).string()}) {
    Child twice({"fit", light.string(), again, heavy.string(), "--out", (out / "t.yaml").string()});
    EXPECT_EQ(twice.wait(), 2);
    EXPECT_NE(twice.err().find("fit: the recording " + again + " is given twice"), std::string::npos) << twice.err();
  }
  // --compare with a file that is not a robot file: a usage error naming the file, before any fit.
  for (const auto& [text, expect] : std::vector<std::pair<std::string, std::string>>{
           {"just a scalar\n", "expected a map holding pwm_tables"},
           {"- a list\n", "expected a map holding pwm_tables"},
           {"pwm_tables: 3\n", "expected a map holding pwm_tables.transient"},
           {"pwm_tables: {transient: [1, 2]}\n", "expected a map holding pwm_tables.transient.up"},
           {"pwm_tables: {transient: {up: 4}}\n", "pwm_tables.transient.up: expected a list of rows"},
           {"other: 1\n", "no pwm_tables"}}) {
    std::ofstream(out / "cmp.yaml") << text;
    Child cmp({"fit", light.string(), heavy.string(), "--out", (out / "t.yaml").string(), "--compare",
               (out / "cmp.yaml").string()});
    EXPECT_EQ(cmp.wait(), 2) << text << cmp.err();
    EXPECT_NE(cmp.err().find("--compare " + (out / "cmp.yaml").string()), std::string::npos) << cmp.err();
    EXPECT_NE(cmp.err().find(expect), std::string::npos) << text << cmp.err();
  }

  // Sweep and plant disagreeing on the load.
  const fs::path mismatch = out / "mismatch";
  ASSERT_EQ(record_short(mismatch, 184, {"plant.mass=0.46"}, &err), 0) << err;
  Child mm({"fit", mismatch.string(), heavy.string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(mm.wait(), 1);
  EXPECT_NE(mm.err().find("the sweep says load_mass 0.2 kg but the simulated plant carries 0.46 kg"), std::string::npos) << mm.err();

  // No rest between steps: the command flips from up to down directly.
  const fs::path norest = out / "norest";
  ASSERT_EQ(record_short(norest, 185, {"sweep.rest_duration=0"}, &err), 0) << err;
  Child nr({"fit", norest.string(), heavy.string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(nr.wait(), 1);
  EXPECT_NE(nr.err().find("mixes directions without a zero-duty rest"), std::string::npos) << nr.err();

  // An encoder counting against the motor's polarity (a wiring fault): motor 1's drum angle negated
  // in a copy of a good recording, so its lifting steps show the drum paying out.
  const fs::path reversed = out / "reversed";
  fs::copy(light, reversed, fs::copy_options::recursive);
  {
    std::ifstream in(light / "calibration.drum_state.csv");
    std::ofstream outf(reversed / "calibration.drum_state.csv");
    std::string line;
    std::getline(in, line);
    outf << line << "\n";
    const std::size_t column = 2;  // t, seq, position.0, ...
    ASSERT_EQ(line.rfind("t,seq,position.0,", 0), 0u) << line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
      if (cells[column][0] == '-') cells[column].erase(0, 1);
      else if (cells[column] != "0") cells[column] = "-" + cells[column];
      for (std::size_t i = 0; i < cells.size(); ++i) outf << (i ? "," : "") << cells[i];
      outf << "\n";
    }
  }
  Child rev({"fit", reversed.string(), heavy.string(), "--out", (out / "t.yaml").string()});
  EXPECT_EQ(rev.wait(), 1);
  EXPECT_NE(rev.err().find("sweep mixes directions: motor 1, the up step at t = 0.5 s"), std::string::npos) << rev.err();
  EXPECT_FALSE(fs::exists(out / "t.yaml")) << "nothing is written on an error";
}
