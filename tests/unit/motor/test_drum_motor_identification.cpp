// motor/drum_motor_identification.hpp and motor/least_squares.hpp: the project's Levenberg-Marquardt
// on a problem with a known answer, then the identification of the six ICaSbot drum motors from
// Tables 2 and 3: deterministic, equal to graphs/icasbot/robot.yaml's drum_motors_physical, and
// within the residual bounds below.
#include <motor/drum_motor_identification.hpp>
#include <motor/least_squares.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace servoflow;
using motor::DrumMotorIdentification;
using motor::PhysicalDrumMotor;
using motor::PhysicalDrumMotorParams;
using pwm_map::kRadPerSecToRpm;

TEST(LeastSquares, RecoversAnExponentialThroughBoxTransforms) {
  // y = A exp(-k t) + C sampled exactly; k bounded to [0.1, 10] through the transform.
  const double a = 2.5, k = 1.7, c = -0.3;
  std::vector<double> t, y;
  for (int i = 0; i <= 40; ++i) t.push_back(0.1 * i), y.push_back(a * std::exp(-k * 0.1 * i) + c);
  const motor::BoxTransform kb{0.1, 10.0};
  auto residual = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd r(static_cast<Eigen::Index>(t.size()));
    for (std::size_t i = 0; i < t.size(); ++i) r[i] = x[0] * std::exp(-kb.to_param(x[1]) * t[i]) + x[2] - y[i];
    return r;
  };
  Eigen::VectorXd x0(3);
  x0 << 1.0, kb.to_free(0.5), 0.0;
  const auto res = motor::levenberg_marquardt(residual, x0);
  EXPECT_TRUE(res.converged);
  EXPECT_NEAR(res.x[0], a, 1e-7);
  EXPECT_NEAR(kb.to_param(res.x[1]), k, 1e-7);
  EXPECT_NEAR(res.x[2], c, 1e-7);
  EXPECT_LT(res.cost, 1e-16);
  EXPECT_NEAR(kb.to_param(kb.to_free(3.3)), 3.3, 1e-12);
}

namespace {

// The six identifications, computed once for the tests below (~3 s).
const std::array<DrumMotorIdentification, 6>& identified() {
  static const std::array<DrumMotorIdentification, 6> ids = [] {
    std::array<DrumMotorIdentification, 6> out;
    for (int i = 0; i < 6; ++i)
      out[static_cast<std::size_t>(i)] = motor::identify_drum_motor(pwm_map::kIcasbotTable3[static_cast<std::size_t>(i)],
                                                                    pwm_map::kIcasbotTable2[static_cast<std::size_t>(i)]);
    return out;
  }();
  return ids;
}

// The robot file's drum_motors_physical block, read line by line: "key: number" scalars and
// "key:" followed by "- [a, b, ...]" rows. (The components build has no YAML library; the block's
// layout is fixed and printed by block_text below.)
struct PhysicalBlock {
  std::map<std::string, double> scalars;
  std::map<std::string, std::vector<std::vector<double>>> rows;
};

PhysicalBlock read_block(const std::string& path) {
  std::ifstream in(path);
  PhysicalBlock b;
  std::string line, list;
  bool inside = false;
  while (std::getline(in, line)) {
    const std::string text = line.substr(0, line.find('#'));
    if (text.find_first_not_of(' ') == std::string::npos) continue;
    if (!inside) {
      inside = text.rfind("drum_motors_physical:", 0) == 0;
      continue;
    }
    if (text[0] != ' ') break;  // the next top-level key
    const auto first = text.find_first_not_of(' ');
    if (text[first] == '-') {
      std::string nums = text.substr(text.find('[') + 1, text.find(']') - text.find('[') - 1);
      std::replace(nums.begin(), nums.end(), ',', ' ');
      std::istringstream ss(nums);
      std::vector<double> r;
      for (double v; ss >> v;) r.push_back(v);
      b.rows[list].push_back(r);
      continue;
    }
    const auto colon = text.find(':');
    const std::string key = text.substr(first, colon - first), value = text.substr(colon + 1);
    if (value.find_first_not_of(' ') == std::string::npos) list = key;
    else b.scalars[key] = std::stod(value);
  }
  return b;
}

std::string block_text() {
  std::string m = "  motor:\n", u = "  up:\n", d = "  down:\n";
  char buf[256];
  for (int i = 0; i < 6; ++i) {
    const auto& p = identified()[static_cast<std::size_t>(i)].params;
    std::snprintf(buf, sizeof buf, "    - [%.6g, %.6g, %.6g, %.6g]   # motor %d\n", p.resistance, p.torque_constant, p.inertia,
                  p.load_friction, i + 1);
    m += buf;
    for (int dir : {1, -1}) {
      const auto& f = p.friction(dir);
      std::snprintf(buf, sizeof buf, "    - [%.6g, %.6g, %.6g, %.6g, %.6g, %.6g]   # motor %d\n",
                    f.coulomb < 1e-9 ? 0.0 : f.coulomb, f.stribeck, f.stribeck_speed, f.viscous, f.breakaway,
                    f.static_load_friction, i + 1);
      (dir > 0 ? u : d) += buf;
    }
  }
  return m + u + d;
}

void expect_close(double got, double committed, const std::string& what) {
  // The file prints 6 significant digits; coulomb at its lower bound (0) prints as 0.
  EXPECT_NEAR(got, committed, 1e-5 * std::abs(committed) + 1e-9) << what;
}

}  // namespace

TEST(DrumMotorIdentification, ReproducesTheRobotFilesParameters) {
  const PhysicalBlock b = read_block(SERVOFLOW_SOURCE_DIR "/graphs/icasbot/robot.yaml");
  ASSERT_EQ(b.rows.count("motor"), 1u) << "no drum_motors_physical.motor rows in robot.yaml";
  const motor::IdentificationOptions o;
  EXPECT_EQ(b.scalars.at("supply_voltage"), o.fixed.supply_voltage);
  EXPECT_EQ(b.scalars.at("gear_ratio"), o.fixed.gear_ratio);
  EXPECT_EQ(b.scalars.at("inductance"), o.fixed.inductance);
  EXPECT_EQ(b.scalars.at("efficiency_drive"), o.fixed.efficiency_drive);
  EXPECT_EQ(b.scalars.at("efficiency_back"), o.fixed.efficiency_back);
  EXPECT_EQ(b.scalars.at("dead_band"), o.fixed.dead_band);
  const auto committed = motor::physical_drum_motors_from_rows(o.fixed, b.rows.at("motor"), b.rows.at("up"),
                                                               b.rows.at("down"), "drum_motors_physical");
  ASSERT_EQ(committed.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    const auto& got = identified()[static_cast<std::size_t>(i)].params;
    const auto& want = committed[static_cast<std::size_t>(i)];
    const std::string at = "motor " + std::to_string(i + 1) + " ";
    expect_close(got.resistance, want.resistance, at + "resistance");
    expect_close(got.torque_constant, want.torque_constant, at + "torque_constant");
    expect_close(got.inertia, want.inertia, at + "inertia");
    expect_close(got.load_friction, want.load_friction, at + "load_friction");
    for (int dir : {1, -1}) {
      const auto &g = got.friction(dir), &w = want.friction(dir);
      const std::string d = at + (dir > 0 ? "up." : "down.");
      expect_close(g.coulomb, w.coulomb, d + "coulomb");
      expect_close(g.stribeck, w.stribeck, d + "stribeck");
      expect_close(g.stribeck_speed, w.stribeck_speed, d + "stribeck_speed");
      expect_close(g.viscous, w.viscous, d + "viscous");
      expect_close(g.breakaway, w.breakaway, d + "breakaway");
      expect_close(g.static_load_friction, w.static_load_friction, d + "static_load_friction");
    }
  }
  if (HasFailure()) std::printf("identified (paste into robot.yaml's drum_motors_physical):\n%s", block_text().c_str());
  // Deterministic: a second run gives the same bits.
  const auto again = motor::identify_drum_motor(pwm_map::kIcasbotTable3[0], pwm_map::kIcasbotTable2[0]);
  EXPECT_EQ(again.params.resistance, identified()[0].params.resistance);
  EXPECT_EQ(again.params.up.breakaway, identified()[0].params.up.breakaway);
}

namespace {

// Largest PWM by which Table 2 asks LESS than Table 3 at the same speed and load (0 to max rpm):
// a drum that speeds up monotonically to its steady speed has a 0.2 s mean below its steady
// speed, so it needs at least Table 3's PWM for a mean of n: such a gap is a floor under any
// model's Table 2 residual (less the model's own Table 3 error).
double table2_below_table3(int motor, int dir) {
  const auto& t2 = dir > 0 ? pwm_map::kIcasbotTable2[static_cast<std::size_t>(motor)].up
                           : pwm_map::kIcasbotTable2[static_cast<std::size_t>(motor)].down;
  const auto& t3 = dir > 0 ? pwm_map::kIcasbotTable3[static_cast<std::size_t>(motor)].up
                           : pwm_map::kIcasbotTable3[static_cast<std::size_t>(motor)].down;
  double gap = 0.0;
  for (double tau : {pwm_map::kTableTorqueLow, pwm_map::kTableTorqueHigh})
    for (double n = 0.0; n <= 50.0; n += 0.5) gap = std::max(gap, t3(n, tau) - t2(n, tau));
  return gap;
}

}  // namespace

TEST(DrumMotorIdentification, ResidualsAgainstTablesTwoAndThree) {
  // Bounds, per direction, from the fit: the measured maxima (printed) rounded up by ~15 % so a
  // change of model or fit that reproduces the tables worse fails. Table 3: 10 parameters for 4
  // cubic curves, so near-exact (<= 1.2 % PWM, <= 2.1 rpm). Table 2: Table 3 fixes most of the
  // model and 5 parameters remain; a start from rest jumps at the breakaway, which a smooth
  // quadratic cannot, so <= 2.8 % PWM / 5.7 rpm. Except motor 3, whose Table 2 up row asks less
  // PWM than its Table 3 row (by 3.8 %): no monotone start can follow it, the floor of
  // table2_below_table3 holds, and the shared J drags its down row too; its bounds are the
  // measured values rounded up.
  std::printf("motor dir | T3 |dPWM| max/mean %% | T3 |dn| max/mean rpm | T2 |dPWM| max/mean %% | T2 |dn| max/mean rpm | T2<T3 gap %%\n");
  for (int i = 0; i < 6; ++i) {
    const auto& id = identified()[static_cast<std::size_t>(i)];
    for (int dir : {1, -1}) {
      const auto& r = dir > 0 ? id.up : id.down;
      const double gap = table2_below_table3(i, dir);
      std::printf("  %d  %-4s | %5.2f / %5.2f | %5.2f / %5.2f | %5.2f / %5.2f | %5.2f / %5.2f | %5.2f\n", i + 1,
                  dir > 0 ? "up" : "down", r.steady_pwm_max, r.steady_pwm_mean, r.steady_speed_max, r.steady_speed_mean,
                  r.transient_pwm_max, r.transient_pwm_mean, r.transient_speed_max, r.transient_speed_mean, gap);
      EXPECT_LT(r.steady_pwm_max, 1.2) << "motor " << i + 1 << " dir " << dir;
      EXPECT_LT(r.steady_speed_max, 2.1) << "motor " << i + 1 << " dir " << dir;
      if (i == 2) {  // motor 3: J is shared by its directions and pulled by the up row
        EXPECT_GE(r.transient_pwm_max, (dir > 0 ? gap : 0.0) - r.steady_pwm_max) << "motor 3 dir " << dir;
        EXPECT_LT(r.transient_pwm_max, dir > 0 ? 11.3 : 4.3) << "motor 3 dir " << dir;
        EXPECT_LT(r.transient_speed_max, dir > 0 ? 16.0 : 10.7) << "motor 3 dir " << dir;
      } else {
        EXPECT_LT(gap, 0.5) << "motor " << i + 1 << " dir " << dir;
        EXPECT_LT(r.transient_pwm_max, 2.8) << "motor " << i + 1 << " dir " << dir;
        EXPECT_LT(r.transient_speed_max, 5.7) << "motor " << i + 1 << " dir " << dir;
      }
    }
  }
  EXPECT_GT(table2_below_table3(2, +1), 3.0);  // motor 3 up: Table 2 under Table 3 by > 3 % PWM
}

TEST(DrumMotorIdentification, TimeConstantsAndTheDatasheet) {
  // Linearised about a moving equilibrium: tau_m = J / (eta_d Ke^2 / R + dF/dw). Checked against
  // the simulated 63 % rise of a small duty step at 20 rpm, then printed with Table 1's figures.
  std::printf("motor | L/R ms | tau_m ms at 0 / 10 / 27 / 50 rpm (up) | 12 V no-load rpm, A | 12 V stall N m, A\n");
  for (int i = 0; i < 6; ++i) {
    const PhysicalDrumMotorParams& p = identified()[static_cast<std::size_t>(i)].params;
    const PhysicalDrumMotor model(p);
    const double ke = p.emf_constant(), damping = p.efficiency_drive * ke * ke / p.resistance;
    auto tau_m = [&](double rpm) { return p.inertia / (damping + p.up.kinetic_slope(rpm / kRadPerSecToRpm)); };
    // Simulated: 20 rpm at 200 g, then +0.2 % duty.
    PhysicalDrumMotor m(p);
    const double load = pwm_map::kTableTorqueLow, w0 = 20.0 / kRadPerSecToRpm;
    const double u0 = model.steady_state_duty(w0, +1, load), u1 = u0 + 0.002;
    m.step(0.6, load, 0.1);
    m.step(u0, load, 3.0);
    const double w_start = m.state().speed, w_end = model.steady_state_speed(u1, load);
    double t = 0.0;
    while (m.state().speed - w_start < (1.0 - std::exp(-1.0)) * (w_end - w_start) && t < 2.0) {
      m.step(u1, load, 1e-4);
      t += 1e-4;
    }
    EXPECT_NEAR(t, tau_m(20.0), 0.03 * tau_m(20.0) + 2e-4) << "motor " << i + 1;
    const double no_load = model.steady_state_speed(1.0, 0.0);
    const double i_no_load = (12.0 - ke * no_load) / p.resistance;
    const double i_stall = 12.0 / p.resistance;
    std::printf("  %d   | %5.2f | %5.1f / %5.1f / %5.1f / %5.1f (sim at 20 rpm %5.1f) | %5.0f, %4.2f | %4.2f, %4.2f\n", i + 1,
                1e3 * p.inductance / p.resistance, 1e3 * tau_m(0.0), 1e3 * tau_m(10.0), 1e3 * tau_m(27.0), 1e3 * tau_m(50.0),
                1e3 * t, no_load * kRadPerSecToRpm, i_no_load, p.efficiency_drive * ke * i_stall, i_stall);
    // Table 1: 150 rpm, 0.3 A, 1.7 N m, 1.2 A. The tables' motor is faster and weaker per volt than
    // that (see docs/drum-motor-physics.md); check the order of magnitude only.
    EXPECT_GT(no_load * kRadPerSecToRpm, 150.0);
    EXPECT_LT(no_load * kRadPerSecToRpm, 450.0);
    EXPECT_GT(p.efficiency_drive * ke * i_stall, 0.5 * 1.7);
    EXPECT_LT(p.efficiency_drive * ke * i_stall, 1.7);
  }
  // The fitted inertias: 2.7-3.1e-3 kg m^2 at the drum (0.9-1.0 g cm^2 at the rotor).
  for (const auto& id : identified()) {
    EXPECT_GT(id.params.inertia, 1e-3);
    EXPECT_LT(id.params.inertia, 5e-3);
  }
}
