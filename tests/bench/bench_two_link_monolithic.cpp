// The reference for "component maths as fast as a hand-written loop" (issue 14): the model of
// graphs/two_link/hybrid.yaml written as one monolithic C++ loop, no framework and no components.
// Same model (Table I arm with point masses, two Table I motors, g = 9.81), same trajectory
// (θd = a − a cos(π t/T), a = 0.5 rad, T = 1 s, held after T), same law (hybrid computed torque,
// k = [100, 16, 0] V, 24 V saturation), same rates (10 kHz control held over the period, ten
// RK4 steps of 10 µs per period) and the same ordering as the lockstep graph (the command of
// tick k drives the plant from t_k to t_k+1). Prints the loop's wall time and the max joint-1
// error, which must match the graph's (tests/plugins/test_two_link_graph.cpp records 0.00175).
//
//   build/bin/bench_two_link_monolithic [--repeat N]
// tests/bench/two_link_vs_monolithic.sh runs it alternately with the graph.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace {

// Table I.
constexpr double kL1 = 1.0, kL2 = 1.0, kM1 = 1.0, kM2 = 1.0, kG = 9.81;
constexpr double kR = 0.1, kL = 1e-3, kJm = 1e-4, kBm = 1e-3, kKm = 0.02, kKb = 0.02, kGear = 0.02;
constexpr double kVmax = 24.0;
constexpr double kKp = 100.0, kKd = 16.0;  // V/rad, V/(rad/s)
constexpr double kA = 0.5, kT = 1.0;
constexpr double kPeriod = 1e-4, kStep = 1e-5, kDuration = 2.0;
constexpr int kSubsteps = 10;

// Point masses: M11 = a1 + 2b c2, M12 = a2 + b c2, M22 = a2; G1 = g1 c1 + g2 c12, G2 = g2 c12.
constexpr double kA2 = kM2 * kL2 * kL2;
constexpr double kA1 = kM1 * kL1 * kL1 + kM2 * kL1 * kL1 + kA2;
constexpr double kB = kM2 * kL1 * kL2;
constexpr double kG1 = (kM1 * kL1 + kM2 * kL1) * kG;
constexpr double kG2 = kM2 * kL2 * kG;
constexpr double kJr = kJm / (kGear * kGear);  // reflected rotor inertia
constexpr double kBr = kBm / (kGear * kGear);  // reflected rotor damping
constexpr double kKt = kKm / kGear;            // N·m/A at the load
constexpr double kKe = kKb / kGear;            // V·s/rad at the load

struct State {
  double q[2], qd[2], i[2];
};

// ds/dt under voltages v; trigonometry once per evaluation.
void derivative(const State& s, const double v[2], State& ds) {
  const double c1 = std::cos(s.q[0]);
  const double c2 = std::cos(s.q[1]), s2 = std::sin(s.q[1]);
  const double c12 = std::cos(s.q[0] + s.q[1]);
  const double m11 = kA1 + 2.0 * kB * c2 + kJr, m12 = kA2 + kB * c2, m22 = kA2 + kJr;
  const double h = -kB * s2;
  const double rhs0 = kKt * s.i[0] - kBr * s.qd[0] - h * (2.0 * s.qd[0] * s.qd[1] + s.qd[1] * s.qd[1]) -
                      (kG1 * c1 + kG2 * c12);
  const double rhs1 = kKt * s.i[1] - kBr * s.qd[1] + h * s.qd[0] * s.qd[0] - kG2 * c12;
  const double det = m11 * m22 - m12 * m12;
  ds.q[0] = s.qd[0];
  ds.q[1] = s.qd[1];
  ds.qd[0] = (m22 * rhs0 - m12 * rhs1) / det;
  ds.qd[1] = (m11 * rhs1 - m12 * rhs0) / det;
  for (int j = 0; j < 2; ++j) ds.i[j] = (v[j] - kR * s.i[j] - kKe * s.qd[j]) / kL;
}

State axpy(const State& s, double h, const State& d) {
  State r;
  for (int j = 0; j < 2; ++j) {
    r.q[j] = s.q[j] + h * d.q[j];
    r.qd[j] = s.qd[j] + h * d.qd[j];
    r.i[j] = s.i[j] + h * d.i[j];
  }
  return r;
}

void rk4(State& s, const double v[2], double h) {
  State k1, k2, k3, k4;
  derivative(s, v, k1);
  derivative(axpy(s, 0.5 * h, k1), v, k2);
  derivative(axpy(s, 0.5 * h, k2), v, k3);
  derivative(axpy(s, h, k3), v, k4);
  const double w = h / 6.0;
  for (int j = 0; j < 2; ++j) {
    s.q[j] += w * (k1.q[j] + 2.0 * k2.q[j] + 2.0 * k3.q[j] + k4.q[j]);
    s.qd[j] += w * (k1.qd[j] + 2.0 * k2.qd[j] + 2.0 * k3.qd[j] + k4.qd[j]);
    s.i[j] += w * (k1.i[j] + 2.0 * k2.i[j] + 2.0 * k3.i[j] + k4.i[j]);
  }
}

// τ = M q̈ + C q̇ + G on the desired trajectory (Eq. 22) and its time derivative given the jerk.
void computed_torque(const double q[2], const double qd[2], const double qdd[2], const double qddd[2],
                     double tau[2], double taud[2]) {
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]);
  const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
  const double c12 = std::cos(q[0] + q[1]), s12 = std::sin(q[0] + q[1]);
  const double m11 = kA1 + 2.0 * kB * c2, m12 = kA2 + kB * c2, m22 = kA2;
  const double h = -kB * s2;
  const double wq = 2.0 * qd[0] * qd[1] + qd[1] * qd[1];
  const double g12 = kG2 * c12;
  tau[0] = m11 * qdd[0] + m12 * qdd[1] + h * wq + kG1 * c1 + g12;
  tau[1] = m12 * qdd[0] + m22 * qdd[1] - h * qd[0] * qd[0] + g12;
  // d/dt: dM/dt q̈ + M q⃛ + d(C q̇)/dt + dG/dt.
  const double dm11 = -2.0 * kB * s2 * qd[1], dm12 = -kB * s2 * qd[1];
  const double dwq = 2.0 * (qdd[0] * qd[1] + qd[0] * qdd[1] + qd[1] * qdd[1]);
  const double dg12 = -kG2 * s12 * (qd[0] + qd[1]);
  taud[0] = dm11 * qdd[0] + dm12 * qdd[1] + m11 * qddd[0] + m12 * qddd[1] -
            kB * (c2 * qd[1] * wq + s2 * dwq) - kG1 * s1 * qd[0] + dg12;
  taud[1] = dm12 * qdd[0] + m12 * qddd[0] + m22 * qddd[1] +
            kB * (c2 * qd[1] * qd[0] * qd[0] + 2.0 * s2 * qd[0] * qdd[0]) + dg12;
}

struct Result {
  double wall_s = 0.0;
  double max_err_j1 = 0.0;
  double peak_volts = 0.0;
};

Result run() {
  // Held still at q = 0: the currents balance gravity.
  State s{{0.0, 0.0}, {0.0, 0.0}, {(kG1 + kG2) / kKt, kG2 / kKt}};
  double v[2] = {0.0, 0.0};
  Result r;
  const int ticks = static_cast<int>(std::lround(kDuration / kPeriod));
  const double w = M_PI / kT;
  // Motor constants of the law: a3 = [0, -(R Bm + Km Kb)/(Jm L), -(Jm R + L Bm)/(Jm L)], u = ugain v.
  const double a32 = -(kR * kBm + kKm * kKb) / (kJm * kL), a33 = -(kJm * kR + kL * kBm) / (kJm * kL);
  const double ugain = kGear * kKm / (kJm * kL);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k <= ticks; ++k) {
    const double t = k * kPeriod;
    if (k > 0) {
      for (int n = 0; n < kSubsteps; ++n) rk4(s, v, kStep);
    }
    // Reference and its derivatives (the same on both joints).
    double pos = 2.0 * kA, vel = 0.0, acc = 0.0, jerk = 0.0;
    if (t <= kT) {
      const double c = std::cos(w * t), sn = std::sin(w * t);
      pos = kA - kA * c;
      vel = kA * w * sn;
      acc = kA * w * w * c;
      jerk = -kA * w * w * w * sn;
    }
    const double q[2] = {pos, pos}, qd[2] = {vel, vel}, qdd[2] = {acc, acc}, qddd[2] = {jerk, jerk};
    double tau[2], taud[2];
    computed_torque(q, qd, qdd, qddd, tau, taud);
    // Hybrid law per joint on the measured state (k_θ̈ = 0: the law needs no measured q̈).
    for (int j = 0; j < 2; ++j) {
      const double fb = kKp * (q[j] - s.q[j]) + kKd * (qd[j] - s.qd[j]);
      const double ff = (qddd[j] - (a32 * qd[j] + a33 * qdd[j])) / ugain;
      const double ct = kGear * (kR * tau[j] + kL * taud[j]) / kKm;
      v[j] = std::clamp(fb + ff + ct, -kVmax, kVmax);
      r.peak_volts = std::max(r.peak_volts, std::abs(v[j]));
    }
    r.max_err_j1 = std::max(r.max_err_j1, std::abs(s.q[0] - q[0]));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 1;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--repeat") == 0 && a + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++a]));
    } else {
      std::fprintf(stderr, "usage: %s [--repeat N]\n", argv[0]);
      return std::strcmp(argv[a], "--help") == 0 ? 0 : 2;
    }
  }
  std::vector<double> wall;
  Result r;
  for (int i = 0; i < repeat; ++i) {
    r = run();
    wall.push_back(r.wall_s);
  }
  std::sort(wall.begin(), wall.end());
  std::printf("two-link monolithic loop, 2 s simulated (10 kHz control, RK4 10 x 10 us):\n"
              "  wall %.4f s median (min %.4f, max %.4f) over %d runs; max joint-1 error %.6g rad,"
              " peak |v| %.3f V\n",
              wall[wall.size() / 2], wall.front(), wall.back(), repeat, r.max_err_j1, r.peak_volts);
  return 0;
}
