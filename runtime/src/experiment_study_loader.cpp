// The study sections of an experiment file: `sweep:`, `monte_carlo:`, `recordings:` and the
// study plots (box, scatter). Checked strictly, every problem collected at its file:line:col;
// what needs the graph (do the keys exist, what are their nominal values) is plan_runs()' job.

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>

#include <statistics/parameter_distribution.hpp>

#include "experiment_parser.hpp"

namespace servoflow::experiment_yaml {

namespace {

const std::vector<std::string> kSweepKeys = {"combine", "parameters"};
const std::vector<std::string> kSweepValueKeys = {"values", "from", "to", "steps", "step", "spacing", "relative"};
const std::vector<std::string> kMonteCarloKeys = {"samples", "seed", "parameters"};
const std::vector<std::string> kRandomKeys = {"distribution", "relative", "from", "to", "mean", "std", "min", "max", "with"};
const std::vector<std::string> kDistributions = {"uniform", "normal", "log_uniform"};  // StudyDistribution's order
const std::vector<std::string> kBoxKeys = {"name", "kind", "title", "metric", "runs", "ylabel", "unit"};
const std::vector<std::string> kScatterKeys = {"name", "kind", "title", "metric", "parameter", "runs", "xlabel", "ylabel", "unit"};
constexpr std::size_t kMaxRuns = 1000000;
constexpr std::size_t kMaxSweepValues = 100000;

std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A whole scalar as a finite number ("1e-3", "20"); false for "1kHz", "abc", "".
bool as_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

// "20%", "20 %" -> 0.2; a plain number as it is.
bool fraction_or_percent(const std::string& text, double& out) {
  std::string t = text;
  while (!t.empty() && t.back() == ' ') t.pop_back();
  if (!t.empty() && t.back() == '%') {
    t.pop_back();
    while (!t.empty() && t.back() == ' ') t.pop_back();
    if (!as_number(t, out)) return false;
    out /= 100.0;
    return true;
  }
  return as_number(t, out);
}

// "±20%", "+-20 %" -> 0.2 (the short form of a relative uniform draw).
bool plus_minus_percent(const std::string& text, double& out) {
  std::string t = text;
  for (const char* sign : {"\u00b1", "+-", "+/-"}) {
    const std::string s(sign);
    if (t.compare(0, s.size(), s) == 0) {
      t = t.substr(s.size());
      while (!t.empty() && t.front() == ' ') t.erase(0, 1);
      return t.find('%') != std::string::npos && fraction_or_percent(t, out);
    }
  }
  return false;
}

// A --set key: head.rest, no '=' or spaces, no empty part.
bool set_key(const std::string& k) {
  if (k.find_first_of("= \t") != std::string::npos || k.find('.') == std::string::npos) return false;
  return k.front() != '.' && k.back() != '.' && k.find("..") == std::string::npos;
}

std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

class StudyParser {
 public:
  StudyParser(ExperimentParser& p, StudySpec& st) : p_(p), st_(st) {}

  void key(const YAML::Node& k, const std::string& ctx, std::string& out) {
    out = k.IsScalar() ? k.Scalar() : "";
    if (!set_key(out)) {
      p_.error(k, ctx, "'" + out + "': expected a --set key, node.param[.sub] (or definition.key, clock.key; a list element by index: controller.k.0)");
      out.clear();
      return;
    }
    auto [it, fresh] = seen_.emplace(out, where_of(p_.file(), k));
    if (!fresh)
      p_.error(k, ctx, "'" + out + "' is given twice (also at line " + std::to_string(it->second.line) + ")");
  }

  void sweep(const YAML::Node& n) {
    if (!n.IsMap()) return p_.error(n, "sweep", "expected a map {combine: product | zip, parameters: {key: values}}, found " + p_.describe(n));
    st_.where = where_of(p_.file(), n);
    p_.check_keys(n, "sweep.", kSweepKeys, "sweep");
    std::string combine = "product";
    if (n["combine"] && p_.string(n["combine"], "sweep.combine", combine) && combine != "product" && combine != "zip")
      p_.error(n["combine"], "sweep.combine", "unknown '" + combine + "'; " + valid_list(combine, {"product", "zip"}));
    st_.zip = combine == "zip";
    const YAML::Node params = n["parameters"];
    if (!params || !params.IsMap() || params.size() == 0)
      return p_.error(params ? params : n, "sweep.parameters", "expected a map of --set keys to values, e.g. controller.k.0: [80, 100, 120]");
    for (auto it = params.begin(); it != params.end(); ++it) {
      SweepParameter sp;
      const std::string ctx = "sweep.parameters." + (it->first.IsScalar() ? it->first.Scalar() : std::string("?"));
      key(it->first, ctx, sp.key);
      sp.where = where_of(p_.file(), it->first);
      sweep_values(it->second, ctx, sp);
      if (!sp.key.empty()) st_.sweep.push_back(std::move(sp));
    }
    if (st_.zip) check_zip(params);
  }

  void monte_carlo(const YAML::Node& n) {
    if (!n.IsMap()) return p_.error(n, "monte_carlo", "expected a map {samples: N, seed: S, parameters: {key: distribution}}, found " + p_.describe(n));
    if (st_.where.line == 0) st_.where = where_of(p_.file(), n);
    p_.check_keys(n, "monte_carlo.", kMonteCarloKeys, "monte_carlo");
    double samples = 0;
    if (!n["samples"]) p_.error(n, "monte_carlo.samples", "missing: how many samples to draw, e.g. samples: 1000");
    else if (p_.number(n["samples"], "monte_carlo.samples", samples) &&
             (samples < 1 || samples != std::floor(samples) || samples > static_cast<double>(kMaxRuns)))
      p_.error(n["samples"], "monte_carlo.samples", "expected a whole number 1.." + std::to_string(kMaxRuns));
    else st_.samples = static_cast<std::size_t>(samples);
    if (!n["seed"]) {
      p_.error(n, "monte_carlo.seed", "missing: the seed the samples are drawn with (a whole number >= 0), e.g. seed: 1");
    } else {
      const std::string s = n["seed"].IsScalar() ? n["seed"].Scalar() : "";
      auto r = std::from_chars(s.data(), s.data() + s.size(), st_.seed);
      if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
        p_.error(n["seed"], "monte_carlo.seed", "expected a whole number 0.." + std::to_string(UINT64_MAX) + ", found " + p_.describe(n["seed"]));
    }
    const YAML::Node params = n["parameters"];
    if (!params || !params.IsMap() || params.size() == 0)
      return p_.error(params ? params : n, "monte_carlo.parameters", "expected a map of --set keys to distributions, e.g. plant.arm.m1: ±20%");
    for (auto it = params.begin(); it != params.end(); ++it) {
      RandomParameter rp;
      const std::string ctx = "monte_carlo.parameters." + (it->first.IsScalar() ? it->first.Scalar() : std::string("?"));
      key(it->first, ctx, rp.key);
      rp.where = where_of(p_.file(), it->first);
      distribution(it->second, ctx, rp);
      if (!rp.key.empty()) st_.random.push_back(std::move(rp));
    }
  }

 private:
  void sweep_values(const YAML::Node& v, const std::string& ctx, SweepParameter& sp) {
    if (v.IsSequence()) {
      for (const auto& item : v) sp.values.push_back(text_of(item));
    } else if (v.IsMap()) {
      p_.check_keys(v, ctx + ".", kSweepValueKeys, "a sweep parameter");
      if (v["relative"]) {
        try {
          sp.relative = v["relative"].as<bool>();
        } catch (const YAML::Exception&) {
          p_.error(v["relative"], ctx + ".relative", "expected true or false (the values are factors of the nominal value)");
        }
      }
      if (v["values"]) {
        if (!v["values"].IsSequence()) p_.error(v["values"], ctx + ".values", "expected a list of values");
        else for (const auto& item : v["values"]) sp.values.push_back(text_of(item));
        for (const char* k : {"from", "to", "steps", "step", "spacing"})
          if (v[k]) p_.error(v[k], ctx + "." + k, "give either values or a range (from, to, steps or step), not both");
      } else {
        range(v, ctx, sp);
      }
    } else {
      return p_.error(v, ctx, "expected a list of values or a range {from, to, steps: N} (or step: S), found " + p_.describe(v));
    }
    if (sp.values.empty() && v.IsSequence()) p_.error(v, ctx, "expected at least one value");
    bool numeric = !sp.values.empty();
    for (const auto& t : sp.values) {
      double x = 0;
      if (as_number(t, x)) sp.numbers.push_back(x);
      else numeric = false;
    }
    if (!numeric) sp.numbers.clear();
    if (sp.relative && !numeric && !sp.values.empty())
      p_.error(v, ctx, "relative values are factors of the nominal value: every value must be a number");
  }

  void range(const YAML::Node& v, const std::string& ctx, SweepParameter& sp) {
    double from = 0, to = 0, step = 0, steps = 0;
    bool ok = true;
    for (const char* k : {"from", "to"}) {
      if (v[k]) continue;
      ok = false;
      p_.error(v, ctx + "." + k, "missing: a range needs from, to and steps (or step)");
    }
    ok = ok && p_.number(v["from"], ctx + ".from", from) && p_.number(v["to"], ctx + ".to", to);
    std::string spacing = "linear";
    if (v["spacing"] && p_.string(v["spacing"], ctx + ".spacing", spacing) && spacing != "linear" && spacing != "log")
      p_.error(v["spacing"], ctx + ".spacing", "unknown '" + spacing + "'; " + valid_list(spacing, {"linear", "log"}));
    if (!v["steps"] == !v["step"])
      return p_.error(v, ctx, "give steps (the number of values, ends included) or step (their spacing), one of them");
    if (!ok) return;
    if (v["step"]) {
      if (!p_.number(v["step"], ctx + ".step", step)) return;
      if (spacing == "log") return p_.error(v["step"], ctx + ".step", "a log range is given by steps, not step");
      const double n = std::floor((to - from) / step + 1e-9) + 1;
      if (!(step > 0) || !(to > from)) return p_.error(v["step"], ctx + ".step", "needs from < to and step > 0");
      if (n > static_cast<double>(kMaxSweepValues)) return p_.error(v["step"], ctx + ".step", "gives more than " + std::to_string(kMaxSweepValues) + " values");
      for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) sp.values.push_back(shortest(from + static_cast<double>(i) * step));
      return;
    }
    if (!p_.number(v["steps"], ctx + ".steps", steps)) return;
    if (steps < 2 || steps != std::floor(steps) || steps > static_cast<double>(kMaxSweepValues))
      return p_.error(v["steps"], ctx + ".steps", "expected a whole number 2.." + std::to_string(kMaxSweepValues) + " (ends included)");
    if (spacing == "log" && !(from > 0 && to > 0)) return p_.error(v, ctx, "a log range needs from > 0 and to > 0");
    const std::size_t n = static_cast<std::size_t>(steps);
    for (std::size_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(n - 1);
      double x = spacing == "log" ? std::exp(std::log(from) + t * (std::log(to) - std::log(from))) : from + t * (to - from);
      if (i == 0) x = from;
      if (i + 1 == n) x = to;  // the ends exactly as written
      sp.values.push_back(shortest(x));
    }
  }

  void check_zip(const YAML::Node& params) {
    std::string sizes;
    bool equal = true;
    for (const auto& sp : st_.sweep) {
      sizes += (sizes.empty() ? "" : ", ") + sp.key + ": " + std::to_string(sp.values.size());
      equal = equal && sp.values.size() == st_.sweep.front().values.size();
    }
    if (!equal) p_.error(params, "sweep.parameters", "combine: zip pairs the i-th values of every key, so every key needs as many values (" + sizes + ")");
  }

  void distribution(const YAML::Node& v, const std::string& ctx, RandomParameter& rp) {
    double r = 0;
    if (v.IsScalar()) {
      if (!plus_minus_percent(v.Scalar(), r))
        return p_.error(v, ctx, "expected ±N% (a uniform factor of the nominal value) or a map {distribution, ...}, found " + p_.describe(v));
      rp.relative = true;
      rp.a = 1 - r, rp.b = 1 + r;
      return check_relative(v, ctx, r, rp);
    }
    if (!v.IsMap()) return p_.error(v, ctx, "expected ±N% or a map {distribution: uniform | normal | log_uniform, ...}, found " + p_.describe(v));
    p_.check_keys(v, ctx + ".", kRandomKeys, "a Monte Carlo parameter");
    std::string kind = "uniform";
    if (v["distribution"] && p_.string(v["distribution"], ctx + ".distribution", kind) && !contains(kDistributions, kind))
      return p_.error(v["distribution"], ctx + ".distribution", "unknown distribution '" + kind + "'; " + valid_list(kind, kDistributions));
    for (std::size_t i = 0; i < kDistributions.size(); ++i)
      if (kind == kDistributions[i]) rp.distribution = static_cast<StudyDistribution>(i);
    if (v["with"]) with(v["with"], ctx + ".with", rp);
    const bool normal = rp.distribution == StudyDistribution::normal;
    for (const char* k : {"from", "to"})
      if (v[k] && normal) p_.error(v[k], ctx + "." + k, "not used by a normal distribution (mean, std or relative)");
    for (const char* k : {"mean", "std", "min", "max"})
      if (v[k] && !normal) p_.error(v[k], ctx + "." + k, "not used by a " + kind + " distribution (from, to or relative)");
    if (v["relative"]) {
      if (!v["relative"].IsScalar() || !fraction_or_percent(v["relative"].Scalar(), r))
        return p_.error(v["relative"], ctx + ".relative", "expected a fraction or a percentage (0.2 or 20%), found " + p_.describe(v["relative"]));
      rp.relative = true;
      for (const char* k : {"from", "to", "mean", "std"})
        if (v[k]) p_.error(v[k], ctx + "." + k, "give either relative or absolute values (" + std::string(normal ? "mean, std" : "from, to") + "), not both");
      if (normal) rp.a = 1, rp.b = r;
      else rp.a = 1 - r, rp.b = 1 + r;
    } else if (normal) {
      if (!v["std"]) return p_.error(v, ctx + ".std", "missing: a normal distribution needs std (and mean, default the nominal value) or relative");
      p_.number(v["std"], ctx + ".std", rp.b);
      rp.mean_is_nominal = !v["mean"];
      if (v["mean"]) p_.number(v["mean"], ctx + ".mean", rp.a);
    } else {
      for (const char* k : {"from", "to"})
        if (!v[k]) return p_.error(v, ctx + "." + k, "missing: a " + kind + " distribution needs from and to, or relative (±)");
      p_.number(v["from"], ctx + ".from", rp.a);
      p_.number(v["to"], ctx + ".to", rp.b);
    }
    if (v["min"]) p_.number(v["min"], ctx + ".min", rp.min);
    if (v["max"]) p_.number(v["max"], ctx + ".max", rp.max);
    if (rp.relative) return check_relative(v["relative"], ctx + ".relative", r, rp);
    if (const char* why = invalid(rp); *why) p_.error(v, ctx, kind + " " + why);
  }

  void check_relative(const YAML::Node& at, const std::string& ctx, double r, const RandomParameter& rp) {
    if (rp.distribution == StudyDistribution::normal) {
      if (!(r > 0)) p_.error(at, ctx, "a relative standard deviation must be > 0");
      else if (const char* why = invalid(rp); *why) p_.error(at, ctx, std::string("normal ") + why + " (relative: min and max are factors)");
    } else if (!(r > 0 && r < 1)) {
      p_.error(at, ctx, "a relative range ±r needs 0 < r < 1 (100 % or more would reach zero or change the sign)");
    }
  }

  void with(const YAML::Node& n, const std::string& ctx, RandomParameter& rp) {
    std::vector<std::string> keys;
    if (!p_.strings(n, ctx, keys)) return;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      std::string checked;
      key(n.IsSequence() ? n[i] : n, ctx, checked);
      if (!checked.empty()) rp.with.push_back(checked);
    }
  }

  // What is wrong with the distribution's numbers, "" if nothing (the statistics component's
  // checks); a mean that is the nominal value is checked once plan_runs() knows it.
  static const char* invalid(const RandomParameter& rp) {
    statistics::Distribution d;
    d.kind = static_cast<statistics::DistributionKind>(rp.distribution);
    d.a = rp.mean_is_nominal ? 0.0 : rp.a;
    d.b = rp.b;
    if (!rp.mean_is_nominal) d.lower = rp.min, d.upper = rp.max;
    return d.invalid();
  }

  ExperimentParser& p_;
  StudySpec& st_;
  std::map<std::string, ExperimentWhere> seen_;
};

}  // namespace

void parse_study(ExperimentParser& p, const YAML::Node& root, ExperimentSpec& x) {
  StudyParser sp(p, x.study);
  if (root["sweep"]) sp.sweep(root["sweep"]);
  if (root["monte_carlo"]) sp.monte_carlo(root["monte_carlo"]);
  x.recordings = x.study.active() || root["monte_carlo"] || root["sweep"] ? KeepRecordings::failed : KeepRecordings::all;
  if (const YAML::Node r = root["recordings"]) {
    const std::vector<std::string> valid = {"all", "failed", "none"};
    std::string v;
    if (p.string(r, "recordings", v) && !contains(valid, v))
      p.error(r, "recordings", "unknown '" + v + "'; " + valid_list(v, valid) + " (which runs keep their CSVs)");
    else if (v == "all") x.recordings = KeepRecordings::all;
    else if (v == "none") x.recordings = KeepRecordings::none;
    else if (v == "failed") x.recordings = KeepRecordings::failed;
  }
}

void parse_study_plot(ExperimentParser& p, const YAML::Node& n, const std::string& ctx, PlotSpec& s) {
  const bool box = s.kind == PlotKind::box;
  p.check_keys(n, ctx, box ? kBoxKeys : kScatterKeys, box ? "a box plot" : "a scatter plot");
  if (!n["metric"]) p.error(n, ctx + "metric", "missing: the metric whose distribution is drawn");
  else p.string(n["metric"], ctx + "metric", s.metric);
  if (!box) {
    if (!n["parameter"]) p.error(n, ctx + "parameter", "missing: the study key on the x axis, e.g. parameter: plant.arm.m1");
    else p.string(n["parameter"], ctx + "parameter", s.parameter);
  }
  for (const char* k : {"title", "xlabel", "ylabel", "unit"}) {
    if (!n[k]) continue;
    std::string v;
    p.string(n[k], ctx + k, v);
    (std::string(k) == "title" ? s.title : std::string(k) == "xlabel" ? s.xlabel : std::string(k) == "ylabel" ? s.ylabel : s.unit) = v;
  }
  if (s.title.empty()) s.title = s.name;
  if (n["runs"] && !(n["runs"].IsScalar() && n["runs"].Scalar() == "all")) p.strings(n["runs"], ctx + "runs", s.runs);
}

void check_study_plots(ExperimentParser& p, const YAML::Node& plots, const ExperimentSpec& x) {
  std::vector<std::string> metrics, keys = x.study.keys(), cases;
  for (const auto& m : x.metrics) metrics.push_back(m.name);
  for (const auto& r : x.runs) cases.push_back(r.name);
  std::size_t i = 0;
  for (const auto& n : plots) {
    if (!n.IsMap() || i >= x.plots.size()) continue;
    const PlotSpec& s = x.plots[i++];
    if (s.kind != PlotKind::box && s.kind != PlotKind::scatter) continue;
    const std::string ctx = "plots." + s.name + ".";
    if (!x.study.active())
      p.error(n["kind"], ctx + "kind", std::string(plot_kind_name(s.kind)) + " plots draw a study's runs: the file needs a sweep: or monte_carlo: section");
    if (!s.metric.empty() && !contains(metrics, s.metric))
      p.error(n["metric"], ctx + "metric", "no metric '" + s.metric + "'; " + valid_list(s.metric, metrics));
    if (!s.parameter.empty() && x.study.active() && !contains(keys, s.parameter))
      p.error(n["parameter"], ctx + "parameter", "'" + s.parameter + "' is not a key of the study; " + valid_list(s.parameter, keys));
    for (const auto& r : s.runs)
      if (!contains(cases, r)) p.error(n["runs"], ctx + "runs", "no run '" + r + "'; " + valid_list(r, cases) + " (or all)");
  }
}

}  // namespace servoflow::experiment_yaml
