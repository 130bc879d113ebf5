#include <control/ziegler_nichols.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace servoflow::control {
namespace {

constexpr double kPi = 3.14159265358979323846;

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument(what);
}

std::string num(double x) {
  char b[48];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

void check_signal(const std::vector<double>& t, const std::vector<double>& y, const char* who) {
  require(t.size() == y.size(), std::string(who) + ": t has " + std::to_string(t.size()) + " samples, y has " +
                                    std::to_string(y.size()));
  for (std::size_t i = 1; i < t.size(); ++i)
    require(t[i] > t[i - 1], std::string(who) + ": time stamps must increase (sample " + std::to_string(i) + ")");
  for (double v : y) require(std::isfinite(v), std::string(who) + ": the signal holds a non-finite value");
}

// Least-squares slope of y over t on [i0, i1) from prefix sums (shifted by t0 for conditioning).
struct PrefixSums {
  std::vector<double> st, sy, stt, sty;
  double t0 = 0.0;
  PrefixSums(const std::vector<double>& t, const std::vector<double>& y, std::size_t begin, std::size_t end) {
    t0 = t[begin];
    const std::size_t n = end - begin;
    st.assign(n + 1, 0.0);
    sy = stt = sty = st;
    for (std::size_t k = 0; k < n; ++k) {
      const double tk = t[begin + k] - t0, yk = y[begin + k];
      st[k + 1] = st[k] + tk;
      sy[k + 1] = sy[k] + yk;
      stt[k + 1] = stt[k] + tk * tk;
      sty[k + 1] = sty[k] + tk * yk;
    }
  }
  // Local indices [a, b).
  double slope(std::size_t a, std::size_t b) const {
    const double n = static_cast<double>(b - a);
    const double s_t = st[b] - st[a], s_y = sy[b] - sy[a], s_tt = stt[b] - stt[a], s_ty = sty[b] - sty[a];
    const double den = n * s_tt - s_t * s_t;
    return den > 0.0 ? (n * s_ty - s_t * s_y) / den : 0.0;
  }
  double mean_t(std::size_t a, std::size_t b) const { return (st[b] - st[a]) / static_cast<double>(b - a) + t0; }
  double mean_y(std::size_t a, std::size_t b) const { return (sy[b] - sy[a]) / static_cast<double>(b - a); }
};

}  // namespace

const char* zn_controller_name(ZnController c) {
  switch (c) {
    case ZnController::kP: return "P";
    case ZnController::kPI: return "PI";
    case ZnController::kPID: return "PID";
  }
  return "?";
}

ZnGains zn_ultimate_gains(double ku, double pu, ZnController type) {
  require(std::isfinite(ku) && ku > 0.0, "zn_ultimate_gains: the ultimate gain Ku must be > 0 (got " + num(ku) + ")");
  require(std::isfinite(pu) && pu > 0.0, "zn_ultimate_gains: the ultimate period Pu must be > 0 s (got " + num(pu) + ")");
  ZnGains g;
  switch (type) {
    case ZnController::kP: g.kp = 0.5 * ku; break;
    case ZnController::kPI: g.kp = 0.45 * ku; g.ti = pu / 1.2; break;
    case ZnController::kPID: g.kp = 0.6 * ku; g.ti = pu / 2.0; g.td = pu / 8.0; break;
  }
  if (std::isfinite(g.ti)) g.ki = g.kp / g.ti;
  g.kd = g.kp * g.td;
  return g;
}

ZnGains zn_reaction_gains(double slope_per_unit_input, double lag, ZnController type) {
  require(std::isfinite(slope_per_unit_input) && slope_per_unit_input > 0.0,
          "zn_reaction_gains: the reaction rate R must be > 0 (got " + num(slope_per_unit_input) + ")");
  require(std::isfinite(lag) && lag > 0.0,
          "zn_reaction_gains: the apparent dead time L must be > 0 s (got " + num(lag) +
              "); a response with no lag gives unbounded Ziegler-Nichols gains");
  const double a = slope_per_unit_input * lag;
  ZnGains g;
  switch (type) {
    case ZnController::kP: g.kp = 1.0 / a; break;
    case ZnController::kPI: g.kp = 0.9 / a; g.ti = 3.0 * lag; break;
    case ZnController::kPID: g.kp = 1.2 / a; g.ti = 2.0 * lag; g.td = 0.5 * lag; break;
  }
  if (std::isfinite(g.ti)) g.ki = g.kp / g.ti;
  g.kd = g.kp * g.td;
  return g;
}

double relay_ultimate_gain(double relay_amplitude, double oscillation_amplitude) {
  require(std::isfinite(relay_amplitude) && relay_amplitude > 0.0,
          "relay_ultimate_gain: the relay amplitude d must be > 0 (got " + num(relay_amplitude) + ")");
  require(std::isfinite(oscillation_amplitude) && oscillation_amplitude > 0.0,
          "relay_ultimate_gain: the oscillation amplitude a must be > 0 (got " + num(oscillation_amplitude) + ")");
  return 4.0 * relay_amplitude / (kPi * oscillation_amplitude);
}

ReactionCurve fit_reaction_curve(const std::vector<double>& t, const std::vector<double>& y, double t_step, double du,
                                 ReactionFit method, double smoothing_s) {
  check_signal(t, y, "fit_reaction_curve");
  require(std::isfinite(du) && du != 0.0, "fit_reaction_curve: the step size du must be non-zero");
  std::size_t first = 0;
  while (first < t.size() && t[first] < t_step) ++first;
  const std::size_t post = t.size() - first;
  require(post >= 10, "fit_reaction_curve: " + std::to_string(post) +
                          " samples after the step (t >= " + num(t_step) + " s); at least 10 are needed");
  ReactionCurve r;
  r.method = method;
  if (first > 0) {
    double s = 0.0;
    for (std::size_t i = 0; i < first; ++i) s += y[i];
    r.baseline = s / static_cast<double>(first);
  } else {
    r.baseline = y[0];
  }

  const PrefixSums ps(t, y, first, t.size());
  const double span = t.back() - t[first];
  const double w = smoothing_s > 0.0 ? smoothing_s : 0.01 * span;
  // Direction of the movement: the end of the record against the baseline.
  const std::size_t tail = std::max<std::size_t>(3, post / 10);
  const double end_mean = ps.mean_y(post - tail, post);
  require(end_mean != r.baseline, "fit_reaction_curve: the output did not move after the step");
  const double dir = end_mean > r.baseline ? 1.0 : -1.0;
  require(dir * du > 0.0, "fit_reaction_curve: the output moved against the step (" + num(end_mean - r.baseline) +
                              " for du = " + num(du) + "): the loop's sign is inverted or the plant is not excited");

  // Steepest smoothed slope in the direction of movement.
  double best = 0.0;
  std::size_t best_a = 0, best_b = 0;
  std::size_t a = 0, b = 0;
  for (std::size_t i = 0; i < post; ++i) {
    const double ti = t[first + i];
    while (a < i && t[first + a] < ti - 0.5 * w) ++a;
    if (b < i + 1) b = i + 1;
    while (b < post && t[first + b] <= ti + 0.5 * w) ++b;
    std::size_t aa = a, bb = b;
    // At least 3 samples, centred where possible.
    while (bb - aa < 3) {
      if (aa > 0) --aa;
      if (bb - aa < 3 && bb < post) ++bb;
      if (aa == 0 && bb == post) break;
    }
    const double s = dir * ps.slope(aa, bb);
    if (s > best) {
      best = s;
      best_a = aa;
      best_b = bb;
    }
  }
  require(best > 0.0, "fit_reaction_curve: no positive slope found in the direction of movement");
  const double tail_slope = dir * ps.slope(post - tail, post);
  r.settled = tail_slope < 0.05 * best;
  if (r.settled) {
    r.final_value = end_mean;
    r.gain = (r.final_value - r.baseline) / du;
  }

  if (method == ReactionFit::kTangent) {
    r.slope = dir * best;
    r.t_inflection = ps.mean_t(best_a, best_b);
    r.y_inflection = ps.mean_y(best_a, best_b);
    r.reaction_rate = r.slope / du;
    r.lag = r.t_inflection - (r.y_inflection - r.baseline) / r.slope - t_step;
    if (r.settled) r.time_constant = (r.final_value - r.baseline) / r.slope;
    return r;
  }

  require(r.settled, "fit_reaction_curve: the two-point FOPDT fit needs a settled response (the output still moves "
                     "at " + num(tail_slope / best * 100) + " % of its steepest slope at the end); use the tangent fit "
                     "or a longer record");
  const double delta = r.final_value - r.baseline;
  auto crossing = [&](double fraction) {
    const double level = r.baseline + fraction * delta;
    for (std::size_t i = first + 1; i < t.size(); ++i) {
      const double y0 = dir * (y[i - 1] - level), y1 = dir * (y[i] - level);
      if (y0 < 0.0 && y1 >= 0.0) return t[i - 1] + (t[i] - t[i - 1]) * (-y0) / (y1 - y0);
    }
    throw std::invalid_argument("fit_reaction_curve: the response never crosses " + num(fraction * 100) +
                                " % of its change");
  };
  const double t28 = crossing(0.283), t63 = crossing(0.632);
  r.time_constant = 1.5 * (t63 - t28);
  r.lag = t63 - r.time_constant - t_step;
  r.reaction_rate = r.gain / r.time_constant;
  r.slope = r.reaction_rate * du;
  r.t_inflection = t_step + r.lag;
  r.y_inflection = r.baseline;
  return r;
}

OscillationAnalysis analyze_oscillation(const std::vector<double>& t, const std::vector<double>& y,
                                        const OscillationOptions& o) {
  check_signal(t, y, "analyze_oscillation");
  OscillationAnalysis out;
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= o.from && t[i] <= o.to) idx.push_back(i);
  if (idx.size() < 3) return out;

  double mean = 0.0;
  for (std::size_t i : idx) mean += y[i];
  mean /= static_cast<double>(idx.size());
  double dev = 0.0;
  for (std::size_t i : idx) dev = std::max(dev, std::abs(y[i] - mean));
  out.band = std::max(o.min_band, o.band_fraction * dev);
  const double band = out.band;

  // Extremes with hysteresis: a maximum is confirmed once the signal falls band below it.
  std::vector<double> et, ev;
  int looking = 0;  // 0 unknown, +1 for a maximum, -1 for a minimum
  double hi = y[idx[0]], lo = y[idx[0]];
  double t_hi = t[idx[0]], t_lo = t[idx[0]];
  for (std::size_t k = 1; k < idx.size(); ++k) {
    const double v = y[idx[k]], tv = t[idx[k]];
    if (v > hi) { hi = v; t_hi = tv; }
    if (v < lo) { lo = v; t_lo = tv; }
    if (looking >= 0 && v < hi - band && band > 0.0) {
      et.push_back(t_hi);
      ev.push_back(hi);
      looking = -1;
      lo = v;
      t_lo = tv;
      hi = v;  // reset; a new maximum is searched after the minimum
    } else if (looking <= 0 && v > lo + band && band > 0.0) {
      et.push_back(t_lo);
      ev.push_back(lo);
      looking = +1;
      hi = v;
      t_hi = tv;
      lo = v;
    }
  }

  const std::size_t skip = static_cast<std::size_t>(std::max(0, o.skip));
  if (et.size() > skip) {
    out.extreme_times.assign(et.begin() + static_cast<long>(skip), et.end());
    out.extreme_values.assign(ev.begin() + static_cast<long>(skip), ev.end());
  }
  const std::size_t n = out.extreme_times.size();
  for (std::size_t k = 0; k + 1 < n; ++k)
    out.half_amplitudes.push_back(0.5 * std::abs(out.extreme_values[k + 1] - out.extreme_values[k]));
  out.cycles = n >= 1 ? static_cast<int>((n - 1) / 2) : 0;
  const std::size_t m = out.half_amplitudes.size();
  if (m > 0) {
    const std::size_t last = std::min<std::size_t>(4, m);
    double s = 0.0;
    for (std::size_t k = m - last; k < m; ++k) s += out.half_amplitudes[k];
    out.amplitude = s / static_cast<double>(last);
  }
  if (n >= 3) {
    double s = 0.0;
    for (std::size_t k = 0; k + 2 < n; ++k) s += out.extreme_times[k + 2] - out.extreme_times[k];
    out.period = s / static_cast<double>(n - 2);
  }
  if (n >= 3) {
    // The last (up to 4) whole periods, at their own period: over a long record a slightly
    // drifting period would dephase a single-frequency projection.
    const std::size_t p = std::min<std::size_t>(4, (n - 1) / 2);
    const double t0 = out.extreme_times[n - 1 - 2 * p];
    const double t1 = out.extreme_times[n - 1];
    const double local_period = (t1 - t0) / static_cast<double>(p);
    if (p >= 1 && local_period > 0.0) {
      const double w = 2.0 * kPi / local_period;
      double sc = 0.0, ss = 0.0, sm = 0.0, span = 0.0;
      for (std::size_t k = 0; k + 1 < idx.size(); ++k) {  // trapezoids on [t0, t1]
        const double ta = t[idx[k]], tb = t[idx[k + 1]];
        if (tb <= t0 || ta >= t1) continue;
        const double h = std::min(tb, t1) - std::max(ta, t0);
        const double tm = 0.5 * (std::max(ta, t0) + std::min(tb, t1));
        const double ym = 0.5 * (y[idx[k]] + y[idx[k + 1]]);
        sc += ym * std::cos(w * tm) * h;
        ss += ym * std::sin(w * tm) * h;
        sm += ym * h;
        span += h;
      }
      if (span > 0.0) {
        // Remove the mean's leakage (the window is whole periods only up to sampling).
        const double mean_w = sm / span;
        double cc = 0.0, cs = 0.0;
        for (std::size_t k = 0; k + 1 < idx.size(); ++k) {
          const double ta = t[idx[k]], tb = t[idx[k + 1]];
          if (tb <= t0 || ta >= t1) continue;
          const double h = std::min(tb, t1) - std::max(ta, t0);
          const double tm = 0.5 * (std::max(ta, t0) + std::min(tb, t1));
          cc += mean_w * std::cos(w * tm) * h;
          cs += mean_w * std::sin(w * tm) * h;
        }
        out.fundamental_amplitude = 2.0 / span * std::hypot(sc - cc, ss - cs);
      }
    }
  }
  double largest = 0.0;
  for (double h : out.half_amplitudes) largest = std::max(largest, h);
  if (!out.oscillating() || largest < o.min_amplitude) {
    out.decay_ratio = 0.0;  // settled inside the band, or only noise: decayed
    return out;
  }
  // log half amplitude against the half-cycle index: slope b, ratio per period exp(2 b).
  double sx = 0, sz = 0, sxx = 0, sxz = 0;
  for (std::size_t k = 0; k < m; ++k) {
    const double x = static_cast<double>(k), z = std::log(std::max(out.half_amplitudes[k], 1e-300));
    sx += x;
    sz += z;
    sxx += x * x;
    sxz += x * z;
  }
  const double mm = static_cast<double>(m);
  const double b = (mm * sxz - sx * sz) / (mm * sxx - sx * sx);
  out.decay_ratio = std::exp(2.0 * b);
  return out;
}

UltimateSearchResult find_ultimate_gain(const LoopExperiment& run, const UltimateSearchOptions& o,
                                        const std::function<void(const LoopTrial&, int)>& progress) {
  require(o.kp_min > 0.0 && o.kp_max > o.kp_min, "find_ultimate_gain: need 0 < kp_min < kp_max");
  require(o.factor > 1.0, "find_ultimate_gain: the bracketing factor must be > 1");
  require(o.tolerance > 0.0, "find_ultimate_gain: the tolerance must be > 0");
  UltimateSearchResult r;
  const LoopTrial* lo = nullptr;  // largest stable
  const LoopTrial* hi = nullptr;  // smallest unstable
  r.trials.reserve(static_cast<std::size_t>(o.max_trials));
  double kp = std::clamp(o.initial_kp > 0.0 ? o.initial_kp : 1.0, o.kp_min, o.kp_max);
  const std::string range = "kp in [" + num(o.kp_min) + ", " + num(o.kp_max) + "]";
  while (static_cast<int>(r.trials.size()) < o.max_trials) {
    LoopTrial trial = run(kp);
    trial.kp = kp;
    r.trials.push_back(trial);
    const LoopTrial* tr = &r.trials.back();
    if (progress) progress(*tr, static_cast<int>(r.trials.size()));
    if (tr->unstable()) {
      if (!hi || kp < hi->kp) hi = tr;
    } else if (!lo || kp > lo->kp) {
      lo = tr;
    }
    if (!hi) {
      if (kp >= o.kp_max) {
        r.message = "no sustained oscillation for " + range + " (" + std::to_string(r.trials.size()) +
                    " runs): the loop still decays at kp = " + num(kp) + "; raise the upper end";
        break;
      }
      kp = std::min(kp * o.factor, o.kp_max);
      continue;
    }
    if (!lo) {
      if (kp <= o.kp_min) {
        r.message = "the loop oscillates or diverges already at kp = " + num(kp) + " (" + range +
                    "); lower the lower end, or the loop is unstable for another reason";
        break;
      }
      kp = std::max(kp / o.factor, o.kp_min);
      continue;
    }
    if (hi->kp / lo->kp - 1.0 <= o.tolerance) {
      r.found = true;
      break;
    }
    kp = std::sqrt(lo->kp * hi->kp);
  }
  if (lo) r.kp_stable = lo->kp;
  if (hi) r.kp_unstable = hi->kp;
  if (!r.found) {
    if (r.message.empty() && lo && hi) {
      // Out of trials but bracketed: still a usable estimate; say how wide the bracket is.
      r.found = true;
      r.message = "stopped after " + std::to_string(r.trials.size()) + " runs with Ku between " + num(lo->kp) +
                  " and " + num(hi->kp);
    } else if (r.message.empty()) {
      r.message = "no bracket of the ultimate gain after " + std::to_string(r.trials.size()) + " runs in " + range;
    }
    if (!r.found) return r;
  }
  const double rl = lo->oscillation.decay_ratio, rh = hi->diverged ? NAN : hi->oscillation.decay_ratio;
  if (rl > 0.0 && std::isfinite(rl) && rh > 0.0 && std::isfinite(rh) && rh > rl) {
    const double x = std::log(lo->kp) + (0.0 - std::log(rl)) * (std::log(hi->kp) - std::log(lo->kp)) /
                                              (std::log(rh) - std::log(rl));
    r.ku = std::clamp(std::exp(x), lo->kp, hi->kp);
  } else {
    r.ku = std::sqrt(lo->kp * hi->kp);
  }
  r.pu = std::isfinite(hi->oscillation.period) ? hi->oscillation.period : lo->oscillation.period;
  if (!std::isfinite(r.pu)) {
    r.found = false;
    r.message = "Ku is between " + num(lo->kp) + " and " + num(hi->kp) +
                " but no oscillation period was measured at either end (the runs may be too short)";
  }
  return r;
}

}  // namespace servoflow::control
