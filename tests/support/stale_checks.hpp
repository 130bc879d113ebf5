#pragma once
// What the safety and network tests read from a run that went stale: the stale message's
// numbers, and whether the driver's recorded output reached zero within its bound. Shared by
// tests/safety and tests/net (a pulled cable is a stale input too).

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "../hil/process.hpp"
#include "../runtime/test_util.hpp"

namespace servoflow::test::stale {

constexpr double kPeriod = 1e-3;  // motor_pid's driver and pid

// The stale message's numbers: when judged, when last heard (run time of the reader), the bound.
struct Stale {
  bool found = false;
  double at = 0, heard = 0, max_age = 0;
};
inline Stale parse_stale(const std::string& err) {
  std::smatch m;
  Stale s;
  if (!std::regex_search(err, m, std::regex(R"(went stale at t = ([0-9.]+) s: its last sample \(seq \d+\) arrived [0-9.]+ ms before, at t = (-?[0-9.]+) s of this run; max_age ([0-9.]+) ms)")))
    return s;
  s.found = true;
  s.at = std::stod(m[1]);
  s.heard = std::stod(m[2]);
  s.max_age = std::stod(m[3]) * 1e-3;
  return s;
}

// A run the machine stalled past a driver's bound stops with the loop-gap fault before the fault a
// test injects can act (86 ms stalls happen at normal priority on a loaded 2-vCPU VM): that test
// cannot judge it.
template <class P> bool stalled(const P& p) { return p.err().find("is in its safe state: the loop stalled for") != std::string::npos; }
#define SKIP_IF_STALLED(p) \
  if (stalled(p)) GTEST_SKIP() << "the machine stalled the run past its freshness bound:\n" << (p).err()

// Rows of a recorded column, (t, value).
inline std::vector<std::pair<double, double>> column(const Csv& c, const std::string& name) {
  std::vector<std::pair<double, double>> out;
  const int k = c.column(name);
  for (const auto& r : c.rows) out.emplace_back(r[0], r[static_cast<std::size_t>(k)]);
  return out;
}

// Largest spacing of recorded rows within [from, to]: > 2 periods means the process skipped ticks there.
inline double largest_step(const std::vector<std::pair<double, double>>& rows, double from, double to) {
  double worst = 0, prev = -1;
  for (const auto& [t, v] : rows) {
    (void)v;
    if (t < from || t > to) continue;
    if (prev >= 0) worst = std::max(worst, t - prev);
    prev = t;
  }
  return worst;
}

// The driver's output went to zero within 2 of its periods after the bound, stayed there, and held
// a non-zero value before. Returns false (with a reason) when the reader was starved around it.
inline bool check_zero_within_bound(const std::vector<std::pair<double, double>>& out, const Stale& s, std::string& starved,
                             double until = 1e9) {
  // Only the ticks after the bound ran out decide how soon the driver acted.
  if (largest_step(out, s.heard + s.max_age - kPeriod, s.at) > 2 * kPeriod + 1e-9) {
    starved = "the reader's own loop skipped ticks after the bound ran out";
    return false;
  }
  double first_zero = -1, held = 0;
  for (const auto& [t, v] : out) {
    if (t <= s.heard) {
      held = v;
      continue;
    }
    if (t > until) break;
    if (first_zero < 0 && v == 0.0) first_zero = t;
    if (first_zero >= 0) {
      EXPECT_EQ(v, 0.0) << "non-zero output after the safe state, at t = " << t;
    }
  }
  std::printf("last sample heard at t = %.4f s, bound %.1f ms, judged stale at %.4f s, output zero from %.4f s "
              "(%.1f ms after the last sample; held %.4g before)\n",
              s.heard, s.max_age * 1e3, s.at, first_zero, (first_zero - s.heard) * 1e3, held);
  EXPECT_NE(held, 0.0) << "the output was already zero: nothing to show";
  EXPECT_GE(first_zero, 0) << "the output never went to zero";
  EXPECT_LE(first_zero - s.heard, s.max_age + 2 * kPeriod + 1e-9)
      << "zero at t = " << first_zero << ", last sample heard at t = " << s.heard;
  return true;
}

}  // namespace servoflow::test::stale
