// Metrics of an experiment, computed from one run's recording.

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "diagnostics.hpp"
#include "identification/multisine_response.hpp"
#include "servoflow/experiment.hpp"
#include "servoflow/recording.hpp"

namespace servoflow {

namespace {

ExperimentWhere key_or_entry(const MetricSpec& m, const std::string& key) {
  auto it = m.key_where.find(key);
  return it != m.key_where.end() ? it->second : m.where;
}

// Accumulates over every (sample, field) pair that takes part.
struct Accumulator {
  MetricKind kind;
  double threshold;
  std::size_t n = 0;
  double max_abs = 0, sum = 0, sum_abs = 0, sum_sq = 0;
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  bool hit = false;
  bool nan = false;

  void add(double v) {
    if (std::isnan(v)) nan = true;
    ++n;
    double a = std::abs(v);
    max_abs = std::max(max_abs, a);
    sum += v;
    sum_abs += a;
    sum_sq += v * v;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    if (a >= threshold) hit = true;
  }
  double value() const {
    if (nan) return std::numeric_limits<double>::quiet_NaN();
    const double N = static_cast<double>(n);
    switch (kind) {
      case MetricKind::max_abs_error:
      case MetricKind::max_norm_error:
      case MetricKind::max_path_distance:
      case MetricKind::max_abs: return max_abs;
      case MetricKind::rms_error:
      case MetricKind::rms_norm_error:
      case MetricKind::rms_path_distance: return std::sqrt(sum_sq / N);
      case MetricKind::mean_abs_error: return sum_abs / N;
      case MetricKind::mean: return sum / N;
      case MetricKind::min: return lo;
      case MetricKind::max: return hi;
      case MetricKind::any_abs_at_least: return hit ? 1.0 : 0.0;
      case MetricKind::frequency_response_error: break;  // evaluated apart, from the lines
    }
    return 0;
  }
};

// Points of a recording in the space of some of its fields, one per row inside the window
// (a path: repeated points, e.g. of a held reference, once).
std::vector<std::vector<double>> points_in(const TopicRecording& r, const std::vector<int>& columns,
                                           const TimeWindow& window, bool as_path) {
  std::vector<std::vector<double>> out;
  for (std::size_t i = 0; i < r.rows(); ++i) {
    if (!window.contains(r.t_ns[i])) continue;
    std::vector<double> p;
    for (int c : columns) p.push_back(r.values[static_cast<std::size_t>(c)][i]);
    if (!as_path || out.empty() || out.back() != p) out.push_back(std::move(p));
  }
  return out;
}

// Distance from x to the polyline through path (at least one point): the smallest distance to
// any of its segments, each the projection of x clamped to the segment. O(path size) per point.
double distance_to_polyline(const std::vector<std::vector<double>>& path, const std::vector<double>& x) {
  const std::size_t d = x.size();
  auto dist2 = [&](const std::vector<double>& a, const std::vector<double>& b, double s) {
    double sum = 0;  // |a + s (b - a) - x|^2
    for (std::size_t k = 0; k < d; ++k) {
      double v = a[k] + s * (b[k] - a[k]) - x[k];
      sum += v * v;
    }
    return sum;
  };
  double best = dist2(path[0], path[0], 0.0);
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const auto& a = path[i];
    const auto& b = path[i + 1];
    double num = 0, den = 0;
    for (std::size_t k = 0; k < d; ++k) {
      num += (x[k] - a[k]) * (b[k] - a[k]);
      den += (b[k] - a[k]) * (b[k] - a[k]);
    }
    double s = den > 0 ? std::clamp(num / den, 0.0, 1.0) : 0.0;
    best = std::min(best, dist2(a, b, s));
  }
  return std::sqrt(best);
}

bool is_path_metric(MetricKind k) {
  return k == MetricKind::max_path_distance || k == MetricKind::rms_path_distance;
}

constexpr double kPi = 3.14159265358979323846;

}  // namespace

std::complex<double> model_response(const MetricSpec& m, double frequency_hz) {
  const std::complex<double> s(0.0, 2.0 * kPi * frequency_hz);
  auto horner = [&](const std::vector<double>& c) {
    std::complex<double> v = 0.0;
    for (double a : c) v = v * s + a;
    return v;
  };
  return horner(m.numerator) / horner(m.denominator) * std::exp(-s * m.delay);
}

std::vector<FrequencyLine> measure_frequency_response(const MetricSpec& m, const std::string& run_dir) {
  const TopicRecording in = read_topic(run_dir, m.reference);
  const TopicRecording out = read_topic(run_dir, m.topic);
  const std::vector<double>& u_all = in.column(m.reference_fields.at(0));
  const std::vector<double>& y_all = out.column(m.fields.at(0));
  // The output at each input stamp inside the window (the metrics' join), from the first input
  // stamp that has an output sample. Of input rows sharing a stamp the first counts: the later
  // ones are re-publications (a driver's safe state when the run stops).
  std::vector<double> u, y;
  std::vector<std::int64_t> t;
  std::size_t j = 0;
  for (std::size_t i = 0; i < in.rows(); ++i) {
    while (j < out.rows() && out.t_ns[j] <= in.t_ns[i]) ++j;
    if (j == 0 || !m.window.contains(in.t_ns[i]) || (!t.empty() && in.t_ns[i] == t.back())) continue;
    u.push_back(u_all[i]);
    y.push_back(y_all[j - 1]);
    t.push_back(in.t_ns[i]);
  }
  if (t.size() < 2) throw RecordingError(m.reference + ": fewer than 2 samples joined with " + m.topic);
  const std::int64_t step = t[1] - t[0];
  for (std::size_t i = 2; i < t.size(); ++i)
    if (t[i] - t[i - 1] != step)
      throw RecordingError(m.reference + ": stamps are not uniform (" + std::to_string(step) + " ns, then " +
                           std::to_string(t[i] - t[i - 1]) + " ns at row " + std::to_string(i) +
                           "): the DFT of whole periods needs one sample period");
  identification::MultisineResponseConfig c;
  c.sample_period = static_cast<double>(step) * 1e-9;
  const double samples = m.period / c.sample_period;
  if (std::abs(samples - std::round(samples)) > 1e-6)
    throw RecordingError("period " + std::to_string(m.period) + " s is not a whole number of " +
                         std::to_string(c.sample_period) + " s samples");
  c.period_samples = static_cast<int>(std::lround(samples));
  c.skip_periods = m.skip_periods;
  c.line_frequencies_hz = m.frequencies;
  std::vector<FrequencyLine> lines;
  for (const auto& e : identification::estimate_multisine_response(u, y, c))
    lines.push_back({e.frequency_hz, e.response, model_response(m, e.frequency_hz), e.standard_error, e.coherence});
  return lines;
}

std::vector<MetricValue> evaluate_metrics(const ExperimentSpec& spec, const std::string& run_dir) {
  std::map<std::string, std::shared_ptr<TopicRecording>> cache;
  std::map<std::string, std::string> read_error;
  auto topic = [&](const std::string& name) -> const TopicRecording* {
    if (cache.count(name)) return cache[name].get();
    if (read_error.count(name)) return nullptr;
    try {
      cache[name] = std::make_shared<TopicRecording>(read_topic(run_dir, name));
      return cache[name].get();
    } catch (const RecordingError& e) {
      read_error[name] = e.what();
      return nullptr;
    }
  };

  std::vector<MetricValue> out;
  for (const MetricSpec& m : spec.metrics) {
    MetricValue v;
    auto fail = [&](const std::string& key, const std::string& message) {
      v.ok = false;
      v.error = spec.diagnostic(key_or_entry(m, key), "metrics." + m.name + "." + key, message);
    };
    if (m.kind == MetricKind::frequency_response_error) {
      try {
        v.ok = true;
        for (const FrequencyLine& l : measure_frequency_response(m, run_dir)) {
          if (l.frequency_hz > m.max_frequency) continue;
          v.value = std::max(v.value, std::abs(l.measured - l.model) / std::abs(l.model));
          ++v.samples;
        }
        if (v.samples == 0) fail("max_frequency", "no line at or below max_frequency");
      } catch (const std::exception& e) {  // a recording or identification error
        fail("topic", e.what());
      }
      out.push_back(std::move(v));
      continue;
    }
    const TopicRecording* t = topic(m.topic);
    const TopicRecording* r = is_error_metric(m.kind) ? topic(m.reference) : nullptr;
    Accumulator acc{m.kind, m.threshold};
    const bool norm = m.kind == MetricKind::max_norm_error || m.kind == MetricKind::rms_norm_error;
    const bool path = is_path_metric(m.kind);
    std::vector<int> columns, reference_columns;  // path metrics: the fields' indices
    std::vector<double> norm_sq;  // per joined sample: sum over fields of the squared error
    std::vector<std::int64_t> norm_t;
    if (!t) {
      fail("topic", read_error[m.topic]);
    } else if (is_error_metric(m.kind) && !r) {
      fail("reference", read_error[m.reference]);
    } else {
      v.ok = true;
      for (std::size_t f = 0; f < m.fields.size() && v.ok; ++f) {
        const std::string& field = m.fields[f];
        if (t->field_index(field) < 0) {
          fail(m.key_where.count("field") ? "field" : "fields",
               m.topic + " has no field '" + field + "'; " + valid_list(field, t->fields));
          break;
        }
        if (is_error_metric(m.kind)) {
          const std::string& rf = m.reference_fields[f];
          if (r->field_index(rf) < 0) {
            std::string key = m.key_where.count("reference_field")    ? "reference_field"
                              : m.key_where.count("reference_fields") ? "reference_fields"
                                                                      : "reference";
            fail(key, m.reference + " has no field '" + rf + "'; " + valid_list(rf, r->fields));
            break;
          }
          if (path) {
            columns.push_back(t->field_index(field));
            reference_columns.push_back(r->field_index(rf));
            continue;
          }
          ErrorSeries e = tracking_error(*t, field, *r, rf);
          if (norm) {  // every field is joined on the same reference samples
            if (norm_sq.empty()) {
              norm_sq.assign(e.error.size(), 0.0);
              norm_t = e.t_ns;
            }
            for (std::size_t i = 0; i < e.error.size() && i < norm_sq.size(); ++i) norm_sq[i] += e.error[i] * e.error[i];
            continue;
          }
          for (std::size_t i = 0; i < e.t_ns.size(); ++i)
            if (m.window.contains(e.t_ns[i])) acc.add(m.scale * e.error[i]);
        } else {
          const std::vector<double>& c = t->column(field);
          for (std::size_t i = 0; i < c.size(); ++i)
            if (m.window.contains(t->t_ns[i])) acc.add(m.scale * c[i]);
        }
      }
      if (v.ok && path) {
        const auto curve = points_in(*r, reference_columns, m.window, true);
        if (!curve.empty())
          for (const auto& x : points_in(*t, columns, m.window, false)) acc.add(m.scale * distance_to_polyline(curve, x));
      }
      if (v.ok && norm)
        for (std::size_t i = 0; i < norm_sq.size(); ++i)
          if (m.window.contains(norm_t[i])) acc.add(m.scale * std::sqrt(norm_sq[i]));
      if (v.ok && acc.n == 0)
        fail(m.window.from > -1e300 || m.window.to < 1e300 ? "window" : "topic",
             path ? "no samples of " + m.topic + " and " + m.reference + " inside the window"
             : is_error_metric(m.kind) ? "no sample of " + m.reference + " has a sample of " + m.topic +
                                             " at or before it inside the window"
                                       : "no samples of " + m.topic + " inside the window");
    }
    if (v.ok) {
      v.value = acc.value();
      v.samples = acc.n;
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace servoflow
