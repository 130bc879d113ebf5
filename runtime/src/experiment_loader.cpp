// Experiment files: parsed strictly, every problem collected (as the graph loader does) so a
// user fixes a file in one pass.

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "experiment_parser.hpp"
#include "graph_spec.hpp"
#include "servoflow/experiment.hpp"
#include "yaml_file.hpp"

namespace fs = std::filesystem;

namespace servoflow {

const char* metric_kind_name(MetricKind kind) {
  switch (kind) {
    case MetricKind::max_abs_error: return "max_abs_error";
    case MetricKind::rms_error: return "rms_error";
    case MetricKind::mean_abs_error: return "mean_abs_error";
    case MetricKind::max_abs: return "max_abs";
    case MetricKind::min: return "min";
    case MetricKind::max: return "max";
    case MetricKind::mean: return "mean";
    case MetricKind::any_abs_at_least: return "any_abs_at_least";
    case MetricKind::max_norm_error: return "max_norm_error";
    case MetricKind::rms_norm_error: return "rms_norm_error";
    case MetricKind::max_path_distance: return "max_path_distance";
    case MetricKind::rms_path_distance: return "rms_path_distance";
    case MetricKind::frequency_response_error: return "frequency_response_error";
  }
  return "?";
}

bool is_error_metric(MetricKind kind) {
  return kind == MetricKind::max_abs_error || kind == MetricKind::rms_error || kind == MetricKind::mean_abs_error ||
         kind == MetricKind::max_norm_error || kind == MetricKind::rms_norm_error ||
         kind == MetricKind::max_path_distance || kind == MetricKind::rms_path_distance ||
         kind == MetricKind::frequency_response_error;  // its reference is the input
}

const char* plot_kind_name(PlotKind kind) {
  switch (kind) {
    case PlotKind::time: return "time";
    case PlotKind::error: return "error";
    case PlotKind::xy: return "xy";
    case PlotKind::box: return "box";
    case PlotKind::scatter: return "scatter";
    case PlotKind::bode: return "bode";
  }
  return "?";
}

std::string ExperimentSpec::diagnostic(ExperimentWhere where, const std::string& key, const std::string& message) const {
  Diagnostic d{{file, where.line, where.column}, "", key, message};
  return d.format();
}

const RunSpec* ExperimentSpec::find_run(const std::string& n) const {
  for (const auto& r : runs)
    if (r.name == n) return &r;
  return nullptr;
}

namespace {

const std::vector<std::string> kTopKeys = {"experiment", "description", "graph",   "variants",    "sets",      "runs",
                                           "metrics",    "plots",       "sweep", "monte_carlo", "recordings"};
const std::vector<std::string> kRunKeys = {"name", "description", "variants", "sets", "paper"};
const std::vector<std::string> kMetricKinds = {"max_abs_error", "rms_error", "mean_abs_error", "max_abs",
                                               "min", "max", "mean", "any_abs_at_least",
                                               "max_norm_error", "rms_norm_error", "max_path_distance",
                                               "rms_path_distance", "frequency_response_error"};  // in MetricKind's order
const std::vector<std::string> kMetricKeys = {"name", "kind", "topic", "field", "fields", "reference", "reference_field",
                                              "reference_fields", "unit", "description", "threshold", "scale", "window", "worst",
                                              "frequencies", "period", "skip_periods", "numerator", "denominator",
                                              "delay", "max_frequency"};
const std::vector<std::string> kResponseKeys = {"frequencies", "period", "skip_periods", "numerator", "denominator",
                                                "delay", "max_frequency"};
const std::vector<std::string> kPlotKinds = {"time", "error", "xy", "box", "scatter", "bode"};  // in PlotKind's order
const std::vector<std::string> kPlotKeys = {"name", "kind", "title", "topic", "field", "fields", "labels", "reference",
                                            "reference_field", "reference_fields", "reference_label", "x_field", "y_field", "runs",
                                            "xlabel", "ylabel", "unit", "window"};
const std::vector<std::string> kWindowKeys = {"from", "to"};
const std::vector<std::string> kBodeKeys = {"name", "kind", "title", "metric", "panel", "runs", "xlabel", "ylabel"};

using experiment_yaml::contains;
using experiment_yaml::safe_name;
using experiment_yaml::where_of;

class Parser : public experiment_yaml::ExperimentParser {
 public:
  using ExperimentParser::ExperimentParser;

  void sets(const YAML::Node& n, const std::string& key, std::vector<std::string>& out) {
    if (!strings(n, key, out)) return;
    std::size_t i = 0;
    for (const auto& s : out) {
      auto eq = s.find('=');
      auto dot = s.find('.');
      const YAML::Node at = n.IsSequence() ? n[i] : n;
      ++i;
      if (eq == std::string::npos || dot == std::string::npos || dot > eq)
        error(at, key, "'" + s + "': expected node.param=value (or clock.key=value), as for servoflow run --set");
    }
  }

  void window(const YAML::Node& n, const std::string& key, TimeWindow& w) {
    if (!n.IsMap()) {
      error(n, key, "expected a map {from: seconds, to: seconds}, found " + describe(n));
      return;
    }
    check_keys(n, key + ".", kWindowKeys, "a window");
    if (n["from"]) number(n["from"], key + ".from", w.from);
    if (n["to"]) number(n["to"], key + ".to", w.to);
    if (w.from > w.to) {
      char text[96];
      std::snprintf(text, sizeof text, "from (%g s) is after to (%g s)", w.from, w.to);
      error(n, key, text);
    }
  }

  // `field: x` or `fields: [x, y]` (not both); `reference_field(s)` likewise, defaulting to the same names.
  void field_pair(const YAML::Node& n, const std::string& ctx, const char* one, const char* many,
                  std::vector<std::string>& out) {
    if (n[one] && n[many]) {
      error(n[many], ctx + many, std::string("give either '") + one + "' or '" + many + "', not both");
      return;
    }
    if (n[one]) {
      std::string s;
      if (string(n[one], ctx + one, s)) out = {s};
    } else if (n[many]) {
      if (strings(n[many], ctx + many, out) && out.empty()) error(n[many], ctx + many, "expected at least one field");
    }
  }

  bool numbers(const YAML::Node& n, const std::string& key, std::vector<double>& out) {
    if (!n.IsSequence() || n.size() == 0) {
      error(n, key, "expected a non-empty list of numbers, found " + describe(n));
      return false;
    }
    out.assign(n.size(), 0.0);
    bool ok = true;
    for (std::size_t i = 0; i < n.size(); ++i) ok = number(n[i], key + "." + std::to_string(i), out[i]) && ok;
    return ok;
  }

  // frequency_response_error: the excitation's lines and period, and the model to compare with.
  void response_keys(const YAML::Node& n, const std::string& ctx, MetricSpec& m) {
    for (const char* k : {"frequencies", "period", "numerator", "denominator"})
      if (!n[k]) error(n, ctx + k, "missing: kind frequency_response_error needs frequencies, period, numerator and denominator");
    if (n["frequencies"] && numbers(n["frequencies"], ctx + "frequencies", m.frequencies))
      for (double f : m.frequencies)
        if (!(f > 0)) error(n["frequencies"], ctx + "frequencies", "every line is a frequency > 0 Hz");
    if (n["period"] && number(n["period"], ctx + "period", m.period) && !(m.period > 0))
      error(n["period"], ctx + "period", "expected the excitation's period in seconds, > 0");
    if (n["numerator"]) numbers(n["numerator"], ctx + "numerator", m.numerator);
    if (n["denominator"] && numbers(n["denominator"], ctx + "denominator", m.denominator) &&
        std::all_of(m.denominator.begin(), m.denominator.end(), [](double a) { return a == 0; }))
      error(n["denominator"], ctx + "denominator", "the denominator is zero");
    double skip = 1;
    if (n["skip_periods"] && number(n["skip_periods"], ctx + "skip_periods", skip)) {
      if (skip < 0 || skip != std::floor(skip)) error(n["skip_periods"], ctx + "skip_periods", "expected a whole number >= 0");
      m.skip_periods = static_cast<int>(skip);
    }
    if (n["delay"]) number(n["delay"], ctx + "delay", m.delay);
    if (n["max_frequency"]) number(n["max_frequency"], ctx + "max_frequency", m.max_frequency);
    if (m.fields.size() > 1) error(n["fields"], ctx + "fields", "a frequency response has one output field");
  }

  void record_where(const YAML::Node& n, std::map<std::string, ExperimentWhere>& key_where) {
    for (auto it = n.begin(); it != n.end(); ++it) key_where[it->first.Scalar()] = where_of(file_, it->second);
  }

  // Keys that the kind does not use are errors: a forgotten `reference` on a max_abs would
  // otherwise be silently ignored.
  void only_for(const YAML::Node& n, const std::string& ctx, const std::string& key, const std::string& kind,
                const std::vector<std::string>& kinds) {
    if (n[key] && !contains(kinds, kind))
      error(n[key], ctx + key, "not used by kind " + kind + "; it applies to: " + join(kinds));
  }

  void metric(const YAML::Node& n, const std::string& ctx, MetricSpec& m) {
    m.where = where_of(file_, n);
    record_where(n, m.key_where);
    check_keys(n, ctx, kMetricKeys, "a metric");
    std::string kind;
    if (!n["kind"]) error(n, ctx + "kind", "missing; valid: " + join(kMetricKinds));
    else if (string(n["kind"], ctx + "kind", kind) && !contains(kMetricKinds, kind))
      error(n["kind"], ctx + "kind", "unknown metric kind '" + kind + "'; " + valid_list(kind, kMetricKinds));
    for (std::size_t i = 0; i < kMetricKinds.size(); ++i)
      if (kind == kMetricKinds[i]) m.kind = static_cast<MetricKind>(i);
    if (!n["topic"]) error(n, ctx + "topic", "missing: the recorded topic the metric is computed on");
    else if (string(n["topic"], ctx + "topic", m.topic) && m.topic[0] != '/')
      error(n["topic"], ctx + "topic", "a topic name starts with '/', found '" + m.topic + "'");
    field_pair(n, ctx, "field", "fields", m.fields);
    if (m.fields.empty() && !n["field"] && !n["fields"])
      error(n, ctx + "fields", "missing: the column(s) of the topic, e.g. field: position.0 or fields: [value.0, value.1]");
    if (n["unit"]) string(n["unit"], ctx + "unit", m.unit);
    if (n["description"]) string(n["description"], ctx + "description", m.description);
    if (n["window"]) window(n["window"], ctx + "window", m.window);
    if (kind.empty() || !contains(kMetricKinds, kind)) return;
    m.worst_is_min = m.kind == MetricKind::min;
    std::string worst;
    if (n["worst"] && string(n["worst"], ctx + "worst", worst)) {
      if (worst != "min" && worst != "max") error(n["worst"], ctx + "worst", "unknown '" + worst + "'; " + valid_list(worst, {"min", "max"}));
      m.worst_is_min = worst == "min";
    }

    if (n["scale"]) number(n["scale"], ctx + "scale", m.scale);
    std::vector<std::string> error_kinds;
    for (std::size_t i = 0; i < kMetricKinds.size(); ++i)
      if (is_error_metric(static_cast<MetricKind>(i))) error_kinds.push_back(kMetricKinds[i]);
    for (const char* k : {"reference", "reference_field", "reference_fields"}) only_for(n, ctx, k, kind, error_kinds);
    only_for(n, ctx, "threshold", kind, {"any_abs_at_least"});
    for (const auto& k : kResponseKeys) only_for(n, ctx, k, kind, {"frequency_response_error"});
    if (m.kind == MetricKind::frequency_response_error) response_keys(n, ctx, m);
    if (is_error_metric(m.kind)) {
      if (!n["reference"]) error(n, ctx + "reference", "missing: kind " + kind + " compares topic with a reference topic");
      else if (string(n["reference"], ctx + "reference", m.reference) && m.reference[0] != '/')
        error(n["reference"], ctx + "reference", "a topic name starts with '/', found '" + m.reference + "'");
      field_pair(n, ctx, "reference_field", "reference_fields", m.reference_fields);
      if (m.reference_fields.empty()) m.reference_fields = m.fields;
      if (m.reference_fields.size() != m.fields.size())
        error(n["reference_fields"] ? n["reference_fields"] : n, ctx + "reference_fields",
              std::to_string(m.reference_fields.size()) + " reference fields for " + std::to_string(m.fields.size()) +
                  " fields; they are paired in order");
    }
    if (m.kind == MetricKind::any_abs_at_least) {
      if (!n["threshold"]) error(n, ctx + "threshold", "missing: any_abs_at_least needs a threshold");
      else number(n["threshold"], ctx + "threshold", m.threshold);
    }
  }

  // kind: bode draws a frequency_response_error metric (checked once every metric is parsed).
  void bode_plot(const YAML::Node& n, const std::string& ctx, PlotSpec& p) {
    check_keys(n, ctx, kBodeKeys, "a bode plot");
    if (!n["metric"]) error(n, ctx + "metric", "missing: the frequency_response_error metric whose lines are drawn");
    else string(n["metric"], ctx + "metric", p.metric);
    std::string panel = "magnitude";
    if (n["panel"] && string(n["panel"], ctx + "panel", panel) && panel != "magnitude" && panel != "phase")
      error(n["panel"], ctx + "panel", "unknown panel '" + panel + "'; " + valid_list(panel, {"magnitude", "phase"}));
    p.phase = panel == "phase";
    for (const char* k : {"title", "xlabel", "ylabel"}) {
      if (!n[k]) continue;
      std::string v;
      string(n[k], ctx + k, v);
      (std::string(k) == "title" ? p.title : std::string(k) == "xlabel" ? p.xlabel : p.ylabel) = v;
    }
    if (p.title.empty()) p.title = p.name;
    if (n["runs"] && !(n["runs"].IsScalar() && n["runs"].Scalar() == "all")) strings(n["runs"], ctx + "runs", p.runs);
  }

  void plot(const YAML::Node& n, const std::string& ctx, PlotSpec& p) {
    p.where = where_of(file_, n);
    record_where(n, p.key_where);
    std::string kind = "time";
    if (n["kind"] && string(n["kind"], ctx + "kind", kind) && !contains(kPlotKinds, kind))
      error(n["kind"], ctx + "kind", "unknown plot kind '" + kind + "'; " + valid_list(kind, kPlotKinds));
    for (std::size_t i = 0; i < kPlotKinds.size(); ++i)
      if (kind == kPlotKinds[i]) p.kind = static_cast<PlotKind>(i);
    if (p.kind == PlotKind::box || p.kind == PlotKind::scatter) return experiment_yaml::parse_study_plot(*this, n, ctx, p);
    if (p.kind == PlotKind::bode) return bode_plot(n, ctx, p);
    check_keys(n, ctx, kPlotKeys, "a plot");
    if (!n["topic"]) error(n, ctx + "topic", "missing: the recorded topic to draw");
    else if (string(n["topic"], ctx + "topic", p.topic) && p.topic[0] != '/')
      error(n["topic"], ctx + "topic", "a topic name starts with '/', found '" + p.topic + "'");
    if (n["reference_label"]) string(n["reference_label"], ctx + "reference_label", p.reference_label);
    for (const char* k : {"title", "xlabel", "ylabel", "unit"}) {
      if (!n[k]) continue;
      std::string v;
      string(n[k], ctx + k, v);
      if (std::string(k) == "title") p.title = v;
      else if (std::string(k) == "xlabel") p.xlabel = v;
      else if (std::string(k) == "ylabel") p.ylabel = v;
      else p.unit = v;
    }
    if (p.title.empty()) p.title = p.name;
    if (n["window"]) window(n["window"], ctx + "window", p.window);
    if (n["runs"]) {
      const YAML::Node r = n["runs"];
      if (!(r.IsScalar() && r.Scalar() == "all")) strings(r, ctx + "runs", p.runs);
    }
    if (!contains(kPlotKinds, kind)) return;
    only_for(n, ctx, "x_field", kind, {"xy"});
    only_for(n, ctx, "y_field", kind, {"xy"});
    only_for(n, ctx, "field", kind, {"time", "error"});
    only_for(n, ctx, "fields", kind, {"time", "error"});
    only_for(n, ctx, "labels", kind, {"time", "error"});
    if (p.kind == PlotKind::xy) {
      for (const char* k : {"x_field", "y_field"}) {
        if (!n[k]) error(n, ctx + k, "missing: an xy plot draws y_field against x_field, e.g. x_field: pose.0, y_field: pose.2");
        else string(n[k], ctx + k, std::string(k) == "x_field" ? p.x_field : p.y_field);
      }
      only_for(n, ctx, "reference_field", kind, {"time", "error"});
      only_for(n, ctx, "reference_fields", kind, {"time", "error"});
    } else {
      field_pair(n, ctx, "field", "fields", p.fields);
      if (!n["field"] && !n["fields"]) error(n, ctx + "fields", "missing: the column(s) to draw, e.g. fields: [position.0]");
      if (n["labels"] && strings(n["labels"], ctx + "labels", p.labels) && p.labels.size() != p.fields.size())
        error(n["labels"], ctx + "labels",
              std::to_string(p.labels.size()) + " labels for " + std::to_string(p.fields.size()) + " fields");
      field_pair(n, ctx, "reference_field", "reference_fields", p.reference_fields);
      if (p.reference_fields.empty()) p.reference_fields = p.fields;
      if ((n["reference_field"] || n["reference_fields"]) && !n["reference"])
        error(n, ctx + "reference", "missing: reference fields were given without a reference topic");
      if (p.reference_fields.size() != p.fields.size())
        error(n, ctx + "reference_fields", std::to_string(p.reference_fields.size()) + " reference fields for " +
                                               std::to_string(p.fields.size()) + " fields; they are paired in order");
    }
    if (n["reference_label"] && !n["reference"])
      error(n["reference_label"], ctx + "reference_label", "there is no reference topic to label");
    if (p.kind == PlotKind::error && !n["reference"])
      error(n, ctx + "reference", "missing: an error plot draws reference - topic");
    if (n["reference"] && string(n["reference"], ctx + "reference", p.reference) && p.reference[0] != '/')
      error(n["reference"], ctx + "reference", "a topic name starts with '/', found '" + p.reference + "'");
  }

  // A list of maps, each with a unique, file-safe name.
  template <class Spec, class Fn>
  void entries(const YAML::Node& list, const std::string& key, std::vector<Spec>& out, Fn&& parse_one) {
    if (!list.IsSequence()) {
      error(list, key, "expected a list of maps, each with a name (- {name: ..., ...}), found " + describe(list));
      return;
    }
    std::set<std::string> seen;
    std::size_t i = 0;
    for (const auto& item : list) {
      const std::string ctx = key + "[" + std::to_string(i++) + "].";
      if (!item.IsMap()) {
        error(item, ctx.substr(0, ctx.size() - 1), "expected a map with a name, found " + describe(item));
        continue;
      }
      Spec s;
      if (!item["name"]) {
        error(item, ctx + "name", "missing: every entry of " + key + " has a name");
      } else if (string(item["name"], ctx + "name", s.name)) {
        if (!safe_name(s.name))
          error(item["name"], ctx + "name", "'" + s.name + "': use letters, digits, '_', '-' and '.' (it names a file)");
        else if (!seen.insert(s.name).second)
          error(item["name"], ctx + "name", "'" + s.name + "' is used twice in " + key);
      }
      parse_one(item, s.name.empty() ? ctx : key + "." + s.name + ".", s);
      out.push_back(std::move(s));
    }
  }

};

}  // namespace

ExperimentSpec load_experiment(const std::string& path) {
  Diagnostics diag;
  ExperimentSpec x;
  x.file = path;
  x.name = fs::path(path).stem().string();
  YAML::Node root;
  if (!load_yaml_file(path, {path, 0, 0}, root, diag)) throw ExperimentError(diag.format());
  Parser p(path, diag);
  if (!root.IsMap()) {
    p.error(root, "", "an experiment file is a map with 'graph', 'runs', 'metrics' and 'plots'");
    throw ExperimentError(diag.format());
  }
  p.check_keys(root, "", kTopKeys, "an experiment file");
  if (root["experiment"]) p.string(root["experiment"], "experiment", x.name);
  if (root["description"]) p.string(root["description"], "description", x.description);
  if (!root["graph"]) {
    p.error(root, "graph", "missing: the graph file the runs are made of (relative to this file)");
  } else if (p.string(root["graph"], "graph", x.graph)) {
    fs::path g = fs::path(x.graph).is_absolute() ? fs::path(x.graph) : fs::path(path).parent_path() / x.graph;
    if (!fs::exists(g))
      p.error(root["graph"], "graph",
              "cannot open '" + x.graph + "'" + (g.string() != x.graph ? " (looked for " + g.string() + ")" : "") +
                  ": no such file (the graph is relative to the experiment file)");
    x.graph = g.lexically_normal().string();
  }
  if (root["variants"]) p.strings(root["variants"], "variants", x.variants);
  if (root["sets"]) p.sets(root["sets"], "sets", x.sets);

  if (!root["runs"]) {
    p.error(root, "runs", "missing: a list of runs, e.g. - {name: baseline}");
  } else {
    p.entries(root["runs"], "runs", x.runs, [&](const YAML::Node& n, const std::string& ctx, RunSpec& r) {
      r.where = where_of(path, n);
      p.check_keys(n, ctx, kRunKeys, "a run");
      if (n["description"]) p.string(n["description"], ctx + "description", r.description);
      if (n["variants"]) p.strings(n["variants"], ctx + "variants", r.variants);
      if (n["sets"]) p.sets(n["sets"], ctx + "sets", r.sets);
      if (r.name == "all") p.error(n["name"], ctx + "name", "'all' is reserved (a plot's runs: all)");
    });
    if (x.runs.empty() && root["runs"].IsSequence()) p.error(root["runs"], "runs", "expected at least one run");
  }
  experiment_yaml::parse_study(p, root, x);
  if (root["metrics"])
    p.entries(root["metrics"], "metrics", x.metrics,
              [&](const YAML::Node& n, const std::string& ctx, MetricSpec& m) { p.metric(n, ctx, m); });
  if (root["plots"])
    p.entries(root["plots"], "plots", x.plots, [&](const YAML::Node& n, const std::string& ctx, PlotSpec& s) { p.plot(n, ctx, s); });

  // Cross references: paper values name metrics, plots name runs.
  std::vector<std::string> metric_names, run_names;
  for (const auto& m : x.metrics)
    if (!contains(metric_names, m.name)) metric_names.push_back(m.name);
  for (const auto& r : x.runs)
    if (!contains(run_names, r.name)) run_names.push_back(r.name);
  if (root["runs"] && root["runs"].IsSequence()) {
    std::size_t i = 0;
    for (const auto& n : root["runs"]) {
      if (!n.IsMap() || i >= x.runs.size()) continue;  // entries() kept only the maps
      RunSpec& r = x.runs[i++];
      const YAML::Node paper = n["paper"];
      if (!paper) continue;
      const std::string ctx = "runs." + r.name + ".paper";
      if (!paper.IsMap()) {
        p.error(paper, ctx, "expected a map metric -> value, e.g. paper: {max_err_j1: 0.0008}");
        continue;
      }
      for (auto it = paper.begin(); it != paper.end(); ++it) {
        std::string metric = it->first.Scalar();
        double v = 0;
        if (!contains(metric_names, metric))
          p.error(it->first, ctx + "." + metric, "no metric '" + metric + "'; " + valid_list(metric, metric_names));
        else if (p.number(it->second, ctx + "." + metric, v))
          r.paper[metric] = v;
      }
    }
  }
  if (root["plots"] && root["plots"].IsSequence()) {
    // In a study a recording plot may also name single runs (hybrid-s0007).
    std::vector<std::string> planned;
    if (x.study.active()) planned = planned_run_names(x);
    std::size_t i = 0;
    for (const auto& n : root["plots"]) {
      if (!n.IsMap() || i >= x.plots.size()) continue;
      const PlotSpec& s = x.plots[i++];
      if (s.kind == PlotKind::box || s.kind == PlotKind::scatter) continue;
      if (s.kind == PlotKind::bode && !s.metric.empty()) {
        std::vector<std::string> responses;
        for (const auto& m : x.metrics)
          if (m.kind == MetricKind::frequency_response_error) responses.push_back(m.name);
        if (!contains(responses, s.metric))
          p.error(n["metric"], "plots." + s.name + ".metric",
                  "no frequency_response_error metric '" + s.metric + "'; " + valid_list(s.metric, responses));
      }
      for (const auto& r : s.runs)
        if (!contains(run_names, r) && !std::binary_search(planned.begin(), planned.end(), r))
          p.error(n["runs"], "plots." + s.name + ".runs",
                  "no run '" + r + "'; " + valid_list(r, run_names) + " (or all" +
                      (planned.empty() ? std::string(")") : "; or one run of the study, e.g. " + planned.front() + ")"));
    }
    experiment_yaml::check_study_plots(p, root["plots"], x);
  }
  if (!diag.ok()) throw ExperimentError(diag.format());
  return x;
}

}  // namespace servoflow
