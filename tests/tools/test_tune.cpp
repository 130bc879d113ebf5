// `servoflow tune` as a child process, against a second method:
//   - graphs/examples/motor_pid.yaml: Ku and Pu of the kp search and of the relay against the
//     frequency response of the DC motor model (motor.yaml's m1) with the loop's sampling delay;
//     the reaction curve's R and L against the motor's speed gain and the ramp's lag;
//   - the ICaSbot speed loop (parabola.yaml, eq18, the paper's 0.2 s step): Ku and Pu against the
//     sampled (zero-order hold) model of one drum linearised at its operating speed from Table 3,
//     with the gains printed next to the paper's Table 4; a bounded runtime;
//   - the same loop on the physical drum motors (variant physical): Ku, Pu as measured;
//   - the errors: node not found (lists the PID nodes), not a PID, no oscillation in the kp range.
// DDS domains 190-199, 214.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "servoflow/recording.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
using servoflow::test::Child;
using servoflow::test::slurp;

namespace {

constexpr double kPi = 3.14159265358979323846;
const fs::path kSource = fs::path(SERVOFLOW_SOURCE_DIR);

fs::path out_dir(const std::string& name) {
  fs::path d = fs::path(SERVOFLOW_TEST_OUTPUT_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// tune.csv: method -> column -> value.
std::map<std::string, std::map<std::string, double>> read_tune_csv(const fs::path& file) {
  std::map<std::string, std::map<std::string, double>> out;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<std::string> cells;
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    for (std::size_t i = 2; i < cells.size() && i < header.size(); ++i) out[cells[0]][header[i]] = std::stod(cells[i]);
    out[cells[0]]["ok"] = cells[1] == "ok" ? 1 : 0;
  }
  return out;
}

TEST(Tune, MotorPidAgainstTheMotorsFrequencyResponse) {
  const fs::path out = out_dir("tune_motor_pid");
  const auto t0 = std::chrono::steady_clock::now();
  Child c({"tune", (kSource / "graphs/examples/motor_pid.yaml").string(), "--loop", "pid", "--domain", "190", "--out",
           out.string(), "--no-progress"},
          (out / "stdout.txt").string());
  ASSERT_EQ(c.wait(std::chrono::seconds(60)), 0) << c.err() << slurp(out / "stdout.txt");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto r = read_tune_csv(out / "tune.csv");

  // motor.yaml m1 (load side angle = gear_ratio x rotor angle) from volts to load angle:
  //   G(s) = r Km / (s ((Jm s + Bm)(L s + R) + Km Kb)),
  // with the loop's delay: the 1 kHz command is held (half a period) and the 10 kHz plant takes it
  // at its next step (0.1 ms): e^{-0.6 ms s}. Ku = 1/|G| where the phase is -180 deg.
  const double R = 0.1, L = 1e-3, Km = 0.02, Kb = 0.02, J = 1e-4, B = 1e-3, gear = 0.02, delay = 0.6e-3;
  auto G = [&](double w) {
    const std::complex<double> s(0, w);
    return gear * Km / (s * ((J * s + B) * (L * s + R) + Km * Kb)) * std::exp(-s * delay);
  };
  double lo = 1, hi = 1000;  // the phase falls from -90 deg through -180 deg between these
  for (int i = 0; i < 200; ++i) {
    const double w = std::sqrt(lo * hi);
    const double ph = std::arg(G(w));  // in (-pi, pi]: -180 deg is reached when it flips to +
    (ph < 0 ? lo : hi) = w;
  }
  const double wu = std::sqrt(lo * hi), ku = 1.0 / std::abs(G(wu)), pu = 2 * kPi / wu;
  std::printf("motor_pid: model Ku = %.2f V/rad, Pu = %.4f s; kp search Ku = %.2f, Pu = %.4f; relay Ku = %.2f, "
              "Pu = %.4f; reaction R = %.4f rad/s/V, L = %.4f s; %.1f s wall\n",
              ku, pu, r.at("ultimate").at("ku"), r.at("ultimate").at("pu"), r.at("relay").at("ku"),
              r.at("relay").at("pu"), r.at("reaction").at("reaction_rate"), r.at("reaction").at("lag"), wall);
  EXPECT_NEAR(r.at("ultimate").at("ku"), ku, 0.05 * ku);
  EXPECT_NEAR(r.at("ultimate").at("pu"), pu, 0.05 * pu);
  EXPECT_NEAR(r.at("relay").at("ku"), ku, 0.08 * ku);
  EXPECT_NEAR(r.at("relay").at("pu"), pu, 0.08 * pu);
  // Open loop: the ramp's slope per volt is the motor's speed gain r Km / (Bm R + Km Kb), and the
  // tangent to the ramp meets the baseline after the sum of the lags, D'(0)/D(0) of
  // D(s) = (Jm s + Bm)(L s + R) + Km Kb.
  const double speed_gain = gear * Km / (B * R + Km * Kb);
  const double ramp_lag = (J * R + B * L) / (B * R + Km * Kb);
  EXPECT_NEAR(r.at("reaction").at("reaction_rate"), speed_gain, 0.02 * speed_gain);
  EXPECT_NEAR(r.at("reaction").at("lag"), ramp_lag, 0.15 * ramp_lag);
  // ZN PID from the kp search: kp = 0.6 Ku, ki = 1.2 Ku / Pu, kd = 0.075 Ku Pu.
  const auto& u = r.at("ultimate");
  EXPECT_NEAR(u.at("kp"), 0.6 * u.at("ku"), 1e-9 * u.at("ku"));
  EXPECT_NEAR(u.at("ki"), 1.2 * u.at("ku") / u.at("pu"), 1e-9 * u.at("ki"));
  EXPECT_NEAR(u.at("kd"), 0.075 * u.at("ku") * u.at("pu"), 1e-9 * u.at("kd"));
  const std::string text = slurp(out / "stdout.txt");
  EXPECT_NE(text.find("PID kp [V/rad]"), std::string::npos) << text;
  EXPECT_NE(text.find("PID ki [V/(rad*s)]"), std::string::npos) << text;
  for (const char* f : {"tune.md", "ultimate.png", "relay.png", "reaction.png", "runs/relay/motor.estimate.csv"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
}

// On the physical drum motors the kp search ends where a cable goes slack (kp >= 0.1855 at
// t = 0.40 s, a fault counted as unstable) just above the last decaying run (0.1835, decay 0.85):
// Ku 0.1845, Pu 0.90 s, as measured, within the search's 2 % bracket and 5 % on the period.
TEST(Tune, IcasbotSpeedLoopOnThePhysicalMotorsAtThePapersStep) {
  const fs::path out = out_dir("tune_icasbot_physical");
  Child c({"tune", (kSource / "graphs/icasbot/parabola.yaml").string(), "--loop", "controller.speed", "--variant",
           "eq18", "--variant", "step_200ms", "--variant", "physical", "--method", "ultimate", "--domain", "214", "--out",
           out.string(), "--no-progress"},
          (out / "stdout.txt").string());
  const int rc = c.wait(std::chrono::seconds(60));
  const std::string text = slurp(out / "stdout.txt");
  ASSERT_EQ(rc, 0) << c.err() << text;
  const auto r = read_tune_csv(out / "tune.csv");
  ASSERT_EQ(r.at("ultimate").at("ok"), 1);
  EXPECT_NEAR(r.at("ultimate").at("ku"), 0.1845, 0.02 * 0.1845);
  EXPECT_NEAR(r.at("ultimate").at("pu"), 0.90, 0.05 * 0.90);
  EXPECT_NE(text.find("slack cable"), std::string::npos) << "the boundary is a slack cable: " << text;
}

TEST(Tune, IcasbotSpeedLoopAtThePapersStep) {
  const fs::path out = out_dir("tune_icasbot");
  const auto t0 = std::chrono::steady_clock::now();
  Child c({"tune", (kSource / "graphs/icasbot/parabola.yaml").string(), "--loop", "controller.speed", "--variant",
           "eq18", "--variant", "step_200ms", "--domain", "191", "--reaction-duration", "1", "--out", out.string(),
           "--no-progress"},
          (out / "stdout.txt").string());
  const int rc = c.wait(std::chrono::seconds(60));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string text = slurp(out / "stdout.txt");
  ASSERT_EQ(rc, 0) << c.err() << text;
  std::printf("%s(%.1f s wall)\n", text.c_str(), wall);
  const auto r = read_tune_csv(out / "tune.csv");
  ASSERT_EQ(r.at("ultimate").at("ok"), 1);

  // One drum (motor 1, paying out along the descending parabola), linearised at its mean speed:
  // Table 3's down row PWM[%] = d n^3 + e n^2 + f n + a tau + b gives a speed gain
  // Kv = 100 / (dPWM/dn) rpm per unit duty and a time constant tau = J |a| / (dPWM/dn * 60 / 2 pi)
  // (components/motor/drum_motor.hpp); under P control sampled at T = 0.2 s with a zero-order hold,
  // Kv (b1 z + b0) / ((z - 1)(z - a)), a = e^{-T/tau}, b1 = T - tau (1 - a), b0 = tau (1 - a) - a T,
  // the poles reach the unit circle at k Kv b0 = 1 - a, at the angle cos(theta) = ((1 + a) - k Kv b1) / 2.
  const servoflow::TopicRecording ref =
      servoflow::read_topic((out / "runs" / "ultimate_01").string(), "/icasbot/drum_reference");
  double mean_speed = 0;
  for (double v : ref.column("velocity.0")) mean_speed += std::abs(v);
  mean_speed /= static_cast<double>(ref.rows());
  const double n = mean_speed * 60 / (2 * kPi);
  const double d = 0.00011, e = -0.009, f = 0.38213, a_tau = -64.76, J = 3.0e-3, T = 0.2;  // robot.yaml
  const double slope = 3 * d * n * n + 2 * e * n + f;  // % per rpm
  const double kv = 100.0 / slope * 2 * kPi / 60;      // rad/s per unit duty
  const double tau = J * std::abs(a_tau) / (slope * 60 / (2 * kPi));
  const double a = std::exp(-T / tau), b1 = T - tau * (1 - a), b0 = tau * (1 - a) - a * T;
  const double ku = (1 - a) / b0 / kv;
  const double theta = std::acos(((1 + a) - ku * kv * b1) / 2), pu = 2 * kPi / theta * T;
  std::printf("ICaSbot motor 1 at %.1f rpm: Kv = %.1f rad/s per duty, tau = %.3f s; sampled model Ku = %.4f, "
              "Pu = %.3f s; tune: Ku = %.4f, Pu = %.3f s\n",
              n, kv, tau, ku, pu, r.at("ultimate").at("ku"), r.at("ultimate").at("pu"));
  EXPECT_NEAR(r.at("ultimate").at("ku"), ku, 0.25 * ku);
  EXPECT_NEAR(r.at("ultimate").at("pu"), pu, 0.15 * pu);
  // Table 4 is printed next to the gains, in the block's units.
  EXPECT_NE(text.find("paper Table 4"), std::string::npos) << text;
  EXPECT_NE(text.find("PID kp [fraction/rad]"), std::string::npos) << text;
}

TEST(Tune, ClearErrors) {
  const std::string graph = (kSource / "graphs/examples/motor_pid.yaml").string();
  {
    Child c({"tune", graph, "--loop", "pdi", "--domain", "192"});
    EXPECT_EQ(c.wait(std::chrono::seconds(30)), 2);
    EXPECT_NE(c.err().find("has no node 'pdi'; its PID nodes: pid (control.pid)"), std::string::npos) << c.err();
  }
  {
    Child c({"tune", graph, "--loop", "plant", "--domain", "192"});
    EXPECT_EQ(c.wait(std::chrono::seconds(30)), 2);
    EXPECT_NE(c.err().find("node 'plant' runs plant.dc_motor, not a PID"), std::string::npos) << c.err();
  }
  {
    Child c({"tune", graph, "--loop", "pid", "--channel", "3", "--domain", "192"});
    EXPECT_EQ(c.wait(std::chrono::seconds(30)), 2);
    EXPECT_NE(c.err().find("has channels 0..0"), std::string::npos) << c.err();
  }
  {
    const fs::path out = out_dir("tune_no_oscillation");
    Child c({"tune", graph, "--loop", "pid", "--method", "ultimate", "--kp-start", "1", "--kp-max", "8", "--domain",
             "192", "--duration", "3", "--no-progress"},
            (out / "stdout.txt").string());
    EXPECT_EQ(c.wait(std::chrono::seconds(30)), 1);
    const std::string text = slurp(out / "stdout.txt");
    EXPECT_NE(text.find("no sustained oscillation for kp in [0.001, 8]"), std::string::npos) << text;
  }
}

}  // namespace
