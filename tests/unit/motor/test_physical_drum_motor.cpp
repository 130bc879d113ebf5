// motor/physical_drum_motor.hpp against closed forms and an independent integration written here.
#include <motor/physical_drum_motor.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

using servoflow::motor::DrumFriction;
using servoflow::motor::PhysicalDrumMotor;
using servoflow::motor::PhysicalDrumMotorParams;

namespace {

// A motor like the identified ICaSbot ones (graphs/icasbot/robot.yaml), with a dead band added so
// that the bridge's part is exercised too.
PhysicalDrumMotorParams test_params() {
  PhysicalDrumMotorParams p;
  p.supply_voltage = 12.0;
  p.dead_band = 0.03;
  p.resistance = 2.1;
  p.inductance = 2.0e-3;
  p.torque_constant = 1.85e-3;
  p.gear_ratio = 175.0;
  p.efficiency_drive = 0.65;
  p.efficiency_back = 0.46;
  p.inertia = 2.9e-3;
  p.load_friction = 0.22;
  p.up = DrumFriction{0.01, 0.075, 3.7, 0.0095, 0.105, 0.29};
  p.down = DrumFriction{0.03, 0.068, 4.2, 0.0, 0.114, 0.41};
  return p;
}

// The physics again, written independently of the header: bridge, friction, gearbox.
struct Physics {
  PhysicalDrumMotorParams p;
  double ke() const { return p.gear_ratio * p.torque_constant; }
  double volts(double u) const {
    const double a = std::abs(u);
    return a <= p.dead_band ? 0.0 : (u > 0 ? 1.0 : -1.0) * p.supply_voltage * (a - p.dead_band) / (1.0 - p.dead_band);
  }
  double friction(const DrumFriction& f, double w_abs, double load) const {
    return f.coulomb + f.stribeck * std::exp(-std::pow(w_abs / f.stribeck_speed, 2)) + f.viscous * w_abs +
           p.load_friction * std::abs(load);
  }
  double gear(double i, double w) const {
    const double ideal = ke() * i;
    return ideal * w >= 0.0 ? p.efficiency_drive * ideal : ideal / p.efficiency_back;
  }
  // Drum acceleration while moving (w != 0).
  double accel(double i, double w, double load, double j) const {
    const DrumFriction& f = w > 0 ? p.up : p.down;
    return (gear(i, w) - load - (w > 0 ? 1.0 : -1.0) * friction(f, std::abs(w), load)) / j;
  }
  // Root of the steady torque balance with i = (v - Ke w) / R, by bisection on (lo, hi).
  double equilibrium(double u, double load, double lo, double hi) const {
    auto g = [&](double w) { return accel((volts(u) - ke() * w) / p.resistance, w, load, 1.0); };
    const double glo = g(lo);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      ((g(mid) > 0.0) == (glo > 0.0) ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

// Starts the drum turning in `dir` with a short strong kick (past the static friction).
void kick(PhysicalDrumMotor& m, int dir, double load) {
  m.reset();
  m.step(0.6 * dir, load, 0.1);
}

}  // namespace

TEST(PhysicalDrumMotor, SteadyStateIsTheAlgebraicEquilibrium) {
  const Physics ph{test_params()};
  PhysicalDrumMotor m(ph.p);
  double worst_sim = 0.0, worst_query = 0.0, worst_duty = 0.0;
  for (double load : {0.0294, 0.0676})
    for (double u : {0.2, 0.25, 0.32, 0.45}) {
      const double w_up = ph.equilibrium(u, load, 1e-9, 100.0);
      kick(m, +1, load);
      m.step(u, load, 4.0);
      ASSERT_FALSE(m.state().stuck);
      worst_sim = std::max(worst_sim, std::abs(m.state().speed - w_up));
      worst_query = std::max(worst_query, std::abs(m.steady_state_speed(u, load) - w_up));
      worst_duty = std::max(worst_duty, std::abs(m.steady_state_duty(w_up, +1, load) - u));
      const double w_dn = ph.equilibrium(-u, load, -100.0, -1e-9);
      kick(m, -1, load);
      m.step(-u, load, 4.0);
      ASSERT_FALSE(m.state().stuck);
      worst_sim = std::max(worst_sim, std::abs(m.state().speed - w_dn));
      worst_query = std::max(worst_query, std::abs(m.steady_state_speed(-u, load) - w_dn));
      worst_duty = std::max(worst_duty, std::abs(m.steady_state_duty(-w_dn, -1, load) + u));
      // The current it settles to is (v - Ke w) / R.
      EXPECT_NEAR(m.state().current, (ph.volts(-u) - ph.ke() * w_dn) / ph.p.resistance, 1e-6);
    }
  // 4 s is > 40 mechanical time constants; the query bisects to 1e-13.
  EXPECT_LT(worst_sim, 1e-7);
  EXPECT_LT(worst_query, 1e-9);
  EXPECT_LT(worst_duty, 1e-12);
  std::printf("steady state vs bisection of the torque balance: sim %.2g rad/s, query %.2g rad/s, duty %.2g\n",
              worst_sim, worst_query, worst_duty);
}

namespace {

// Energy terms over a run of substeps of length h (W s): bridge input, copper, gear + friction
// losses, work on the load; plus the stored energies at the end.
struct EnergyAudit {
  double input = 0, copper = 0, losses = 0, load_work = 0, stored = 0;
  double error() const { return input - copper - losses - load_work - stored; }
};

EnergyAudit audit_run(double h) {
  PhysicalDrumMotorParams p = test_params();
  p.max_substep = h;
  const Physics ph{p};
  PhysicalDrumMotor m(p);
  const double load = 0.045, j_load = 0.3 * 0.015 * 0.015;
  const double j = p.inertia + j_load;
  EnergyAudit e;
  // Up from rest, faster, slower, then reversed through a stop and down: every regime but the hold.
  const struct {
    double duty, seconds;
  } plan[] = {{0.3, 0.4}, {0.5, 0.3}, {0.2, 0.3}, {-0.25, 0.6}};
  for (const auto& seg : plan) {
    const int n = static_cast<int>(std::lround(seg.seconds / h));
    for (int k = 0; k < n; ++k) {
      const double i0 = m.state().current, w0 = m.state().speed;
      m.step(seg.duty, load, h, j_load);
      const double i1 = m.state().current, w1 = m.state().speed;
      // Trapezoid in time; the gearbox and friction losses from the speed and current at the
      // substep's end (the drum update is semi-implicit: it uses those).
      const double v = ph.volts(seg.duty);
      e.input += 0.5 * h * v * (i0 + i1);
      e.copper += 0.5 * h * p.resistance * (i0 * i0 + i1 * i1);
      // Back-EMF power Ke i w leaves the circuit; what the gearbox does not pass on is lost, and
      // the drum's friction takes its share: losses = Ke i w - T_g w + F |w| = Ke i w - (tau_L + J w_dot) w.
      if (w1 != 0.0 || w0 != 0.0) {
        const double f = ph.friction(w1 > 0 ? p.up : p.down, std::abs(w1), load);
        e.losses += h * ((ph.ke() * i1 - ph.gear(i1, w1)) * w1 + f * std::abs(w1));
      }
      e.load_work += h * load * w1;
    }
  }
  const double i = m.state().current, w = m.state().speed;
  e.stored = 0.5 * p.inductance * i * i + 0.5 * j * w * w;
  return e;
}

}  // namespace

TEST(PhysicalDrumMotor, EnergyBalanceOverARun) {
  // Bridge input = copper + gearbox and friction losses + work on the load + stored (L i^2/2 +
  // J w^2/2), to the integrator's first-order error: it must shrink ~10x with the step.
  const EnergyAudit coarse = audit_run(1e-4), fine = audit_run(1e-5);
  const double rel_coarse = std::abs(coarse.error()) / coarse.input, rel_fine = std::abs(fine.error()) / fine.input;
  std::printf("energy: input %.4f J = copper %.4f + losses %.4f + load %.4f + stored %.5f; error %.2e (h 1e-4), %.2e (h 1e-5)\n",
              fine.input, fine.copper, fine.losses, fine.load_work, fine.stored, rel_coarse, rel_fine);
  EXPECT_GT(fine.losses, 0.0);
  EXPECT_LT(rel_coarse, 1e-5);  // measured 2.6e-6
  EXPECT_LT(rel_fine, 2e-6);     // measured 6e-7
  EXPECT_LT(rel_fine, 0.3 * rel_coarse);
}

namespace {

// Classical RK4 of (i, w) while the drum turns in one direction, independent of the model's scheme.
void rk4(const Physics& ph, double& i, double& w, double duty, double load, double t, double h) {
  auto f = [&](double ii, double ww, double& di, double& dw) {
    di = (ph.volts(duty) - ph.p.resistance * ii - ph.ke() * ww) / ph.p.inductance;
    dw = ph.accel(ii, ww, load, ph.p.inertia);
  };
  const int n = static_cast<int>(std::lround(t / h));
  for (int k = 0; k < n; ++k) {
    double a1, b1, a2, b2, a3, b3, a4, b4;
    f(i, w, a1, b1);
    f(i + 0.5 * h * a1, w + 0.5 * h * b1, a2, b2);
    f(i + 0.5 * h * a2, w + 0.5 * h * b2, a3, b3);
    f(i + h * a3, w + h * b3, a4, b4);
    i += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    w += h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
  }
}

// From the moving steady state at 15 % duty, a step to 35 %: worst |w_model - w_rk4| over 0.4 s.
double step_response_error(double substep, int dir, double* step_size) {
  PhysicalDrumMotorParams p = test_params();
  p.max_substep = substep;
  const Physics ph{p};
  PhysicalDrumMotor m(p);
  const double load = 0.0294;
  kick(m, dir, load);
  m.step(0.15 * dir, load, 2.0);
  double i = m.state().current, w = m.state().speed, worst = 0.0;
  const double w0 = w;
  for (int k = 0; k < 40; ++k) {
    m.step(0.35 * dir, load, 0.01);
    rk4(ph, i, w, 0.35 * dir, load, 0.01, 1e-6);
    worst = std::max(worst, std::abs(m.state().speed - w));
  }
  *step_size = std::abs(w - w0);
  return worst;
}

}  // namespace

TEST(PhysicalDrumMotor, StepResponseMatchesAFineRk4) {
  for (int dir : {+1, -1}) {
    double size = 0.0;
    const double coarse = step_response_error(1e-4, dir, &size), fine = step_response_error(1e-5, dir, &size);
    std::printf("step 15 -> 35 %% (%s, %.2f rad/s): worst |w - w_rk4| %.2e rad/s (substep 1e-4), %.2e (1e-5)\n",
                dir > 0 ? "up" : "down", size, coarse, fine);
    EXPECT_GT(size, 3.0);
    EXPECT_LT(coarse, 1e-3 * size);
    EXPECT_LT(fine, 0.2 * coarse);  // first order: ~10x smaller
  }
}

TEST(PhysicalDrumMotor, LoweringAnOverhaulingLoadBackDrivesTheGearbox) {
  // A free-running gearbox (no Stribeck, no load friction, small static friction) and a heavy load:
  // at zero duty the bridge shorts the motor (v = 0), the load falls and drives the motor as a
  // generator, i = -Ke w / R, and the gearbox passes T_g = Ke i / eta_b. The torque balance
  // Ke^2 |w| / (R eta_b) + tau_c + c |w| = tau_L gives the closed form below.
  PhysicalDrumMotorParams p = test_params();
  p.dead_band = 0.0;
  p.load_friction = 0.0;
  p.up = DrumFriction{0.01, 0.0, 1.0, 0.004, 0.02, 0.0};
  p.down = DrumFriction{0.012, 0.0, 1.0, 0.005, 0.02, 0.0};
  const double load = 0.3;  // 2 kg on the 0.015 m drum
  const double ke = p.gear_ratio * p.torque_constant;
  for (double eta_b : {0.46, 0.8}) {
    p.efficiency_back = eta_b;
    PhysicalDrumMotor m(p);
    m.step(0.0, load, 3.0);
    const double expected = -(load - p.down.coulomb) / (ke * ke / (p.resistance * eta_b) + p.down.viscous);
    EXPECT_NEAR(m.state().speed, expected, 1e-6 * std::abs(expected)) << "eta_b " << eta_b;
    EXPECT_NEAR(m.steady_state_speed(0.0, load), expected, 1e-9 * std::abs(expected));
    EXPECT_GT(m.state().current, 0.0);  // generating: current against the motion
    // The model's own inverse agrees: holding this speed downward needs zero duty.
    EXPECT_NEAR(m.steady_state_duty(-expected, -1, load), 0.0, 1e-12);
    std::printf("back-driven at zero duty, eta_b %.2f: %.4f rad/s (closed form %.4f); with eta_d instead it would be %.4f\n",
                eta_b, m.state().speed, expected,
                -(load - p.down.coulomb) / (ke * ke * p.efficiency_drive / p.resistance + p.down.viscous));
  }
}

TEST(PhysicalDrumMotor, StictionHoldsUntilBreakawayThenKineticFrictionTakesOver) {
  const PhysicalDrumMotorParams p = test_params();
  const Physics ph{p};
  const double load = 0.0676;
  // Stalled, i = v / R and T_g = eta_d Ke v / R: it winds when T_g - tau_L > breakaway + mu_s tau_L.
  auto duty_for_torque = [&](double t_g) {
    const double v = t_g * p.resistance / (p.efficiency_drive * ph.ke());
    return (v > 0 ? 1.0 : -1.0) * (p.dead_band + (1.0 - p.dead_band) * std::abs(v) / p.supply_voltage);
  };
  const double up_start = duty_for_torque(load + p.up.breakaway + p.up.static_load_friction * load);
  const double down_start = duty_for_torque(load - p.down.breakaway - p.down.static_load_friction * load);
  for (int dir : {+1, -1}) {
    const double start = dir > 0 ? up_start : down_start;
    PhysicalDrumMotor m(p);
    m.step(start - dir * 1e-4, load, 1.0);
    EXPECT_TRUE(m.state().stuck) << dir;
    EXPECT_EQ(m.state().angle, 0.0);
    EXPECT_EQ(m.breakaway(start - dir * 1e-4, load), 0);
    EXPECT_EQ(m.breakaway(start + dir * 1e-4, load), dir);
    m.step(start + dir * 1e-4, load, 0.5);
    EXPECT_FALSE(m.state().stuck) << dir;
    EXPECT_EQ(m.state().direction, dir);
    // Once turning it keeps turning at a duty below the breakaway but above the zero-speed kinetic
    // level (hysteresis) ...
    const double hold = m.steady_state_duty(0.0, dir, load);
    ASSERT_LT(dir * hold, dir * start);
    const double between = 0.5 * (hold + start);
    m.step(between, load, 3.0);
    EXPECT_FALSE(m.state().stuck);
    EXPECT_NEAR(m.state().speed, m.steady_state_speed(between, load), 1e-7);
    // ... and below the kinetic level it stops and is held, the angle frozen.
    m.step(hold - dir * 0.01, load, 2.0);
    EXPECT_TRUE(m.state().stuck);
    const double angle = m.state().angle;
    m.step(hold - dir * 0.01, load, 1.0);
    EXPECT_EQ(m.state().angle, angle);
    std::printf("%s: breakaway duty %.4f, kinetic zero-speed duty %.4f (load %.4f N m)\n", dir > 0 ? "up" : "down", start,
                hold, load);
  }
}

TEST(PhysicalDrumMotor, DeadBandGivesNoVoltage) {
  const PhysicalDrumMotorParams p = test_params();
  const PhysicalDrumMotor m(p);
  EXPECT_EQ(m.voltage(0.02), 0.0);
  EXPECT_EQ(m.voltage(-0.03), 0.0);
  EXPECT_NEAR(m.voltage(1.0), 12.0, 1e-12);
  EXPECT_NEAR(m.voltage(-0.515), -6.0, 1e-12);
  EXPECT_NEAR(m.duty_for_voltage(m.voltage(0.4)), 0.4, 1e-15);
  EXPECT_EQ(m.voltage(std::nan("")), 0.0);
}

TEST(PhysicalDrumMotor, RejectsBadParametersAndSurvivesBadInput) {
  auto bad = [](auto edit) {
    PhysicalDrumMotorParams p = test_params();
    edit(p);
    return p;
  };
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.resistance = 0.0; })}, std::invalid_argument);
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.inertia = -1.0; })}, std::invalid_argument);
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.efficiency_back = 0.0; })}, std::invalid_argument);
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.efficiency_drive = 1.2; })}, std::invalid_argument);
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.dead_band = 1.0; })}, std::invalid_argument);
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.up.coulomb = -0.01; })}, std::invalid_argument);
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.down.stribeck_speed = 0.0; })}, std::invalid_argument);
  // A Stribeck drop so steep that the steady speed would fall with duty somewhere.
  EXPECT_THROW(PhysicalDrumMotor{bad([](auto& p) { p.up.stribeck = 0.5, p.up.stribeck_speed = 1.0; })},
               std::invalid_argument);
  PhysicalDrumMotor m(test_params());
  m.step(0.5, 0.03, 0.3);
  m.step(std::nan(""), 0.03, 0.5);
  EXPECT_TRUE(std::isfinite(m.state().angle));
  EXPECT_TRUE(m.state().stuck);  // no voltage: braked and held
  const auto before = m.state();
  m.step(0.5, std::nan(""), 0.1);
  m.step(0.5, 0.03, -1.0);
  EXPECT_EQ(m.state().angle, before.angle);
}
