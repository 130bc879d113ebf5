// plan_runs(): an experiment's runs, expanded over its study (sweep points times Monte Carlo
// samples) after every study key has been found in the graph as each case builds it.

#include <yaml-cpp/yaml.h>

#include <statistics/parameter_distribution.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <set>

#include "diagnostics.hpp"
#include "graph_spec.hpp"
#include "servoflow/experiment.hpp"
#include "servoflow/runner.hpp"

namespace servoflow {

GraphSpec load_for_run(const GraphOptions& opt);

static_assert(static_cast<int>(StudyDistribution::log_uniform) == static_cast<int>(statistics::DistributionKind::kLogUniform) &&
                  static_cast<int>(StudyDistribution::normal) == static_cast<int>(statistics::DistributionKind::kNormal),
              "StudyDistribution and DistributionKind list the distributions in the same order");

std::size_t StudySpec::points() const {
  if (sweep.empty()) return 1;
  if (zip) return sweep.front().values.size();
  std::size_t n = 1;
  for (const auto& p : sweep) n *= p.values.size();
  return n;
}

std::vector<std::string> StudySpec::keys() const {
  std::vector<std::string> k;
  for (const auto& p : sweep) k.push_back(p.key);
  for (const auto& r : random) {
    k.push_back(r.key);
    k.insert(k.end(), r.with.begin(), r.with.end());
  }
  return k;
}

namespace {

std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool as_number(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  out = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(out);
}

std::vector<std::string> split_dots(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t d; (d = key.find('.', start)) != std::string::npos; start = d + 1) parts.push_back(key.substr(start, d - start));
  parts.push_back(key.substr(start));
  return parts;
}

std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool is_index(const std::string& s) {
  return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// The nominal values of one case: the graph as that run builds it (variants and sets applied).
class Nominals {
 public:
  Nominals(const GraphOptions& o) : spec_(load_for_run(o)), params_(graph_parameters(o)) {}

  // The key's value as YAML text; false with `error` saying what exists instead.
  bool lookup(const std::string& key, std::string& text, std::string& error) const {
    const std::vector<std::string> parts = split_dots(key);
    const std::string& head = parts[0];
    if (head == "clock") return walk(spec_.resolved["clock"], parts, 1, "clock", text, error) || clock_default(parts, text, error);
    if (const NodeSpec* n = spec_.find_node(head)) {
      std::string yaml_error;
      if (n->params && walk(n->params, parts, 1, head, text, yaml_error)) return true;
      return from_schema(*n, parts, text, error);
    }
    if (spec_.definitions.file_of_key.count(head))
      return walk(spec_.definitions.root[head], parts, 1, "definition '" + head + "' (" + spec_.definitions.file_of_key.at(head) + ")",
                  text, error);
    std::vector<std::string> names;
    for (const auto& n : spec_.nodes) names.push_back(n.name);
    for (const auto& [k, f] : spec_.definitions.file_of_key) names.push_back(k);
    names.push_back("clock");
    error = "names no node or definition '" + head + "'; " + valid_list(head, names);
    return false;
  }

 private:
  // parts[i..] below `n`, through ${references} and list indices.
  bool walk(YAML::Node n, const std::vector<std::string>& parts, std::size_t i, const std::string& what, std::string& text,
            std::string& error) const {
    std::string walked = what;
    for (; i < parts.size(); ++i) {
      const YAML::Node cur = resolve_reference(spec_.definitions, n);
      const std::string& part = parts[i];
      YAML::Node next;  // a default Node is null, and defined: `found` says whether there is one
      bool found = false;
      if (cur.IsSequence() && is_index(part) && std::stoul(part) < cur.size()) next = cur[std::stoul(part)], found = true;
      else if (cur.IsMap() && cur[part]) next = cur[part], found = true;
      if (!found) {
        std::vector<std::string> names;
        if (cur.IsMap())
          for (auto it = cur.begin(); it != cur.end(); ++it) names.push_back(it->first.Scalar());
        error = cur.IsSequence() ? walked + " is a list of " + std::to_string(cur.size()) + "; '" + part + "' is not an index of it"
                                 : walked + " has no '" + part + "'; " + valid_list(part, names);
        return false;
      }
      n.reset(next);
      walked += "." + part;
    }
    text = text_of(resolve_reference(spec_.definitions, n));
    return true;
  }

  // A parameter the graph leaves at its plugin's default: its bound value.
  bool from_schema(const NodeSpec& n, const std::vector<std::string>& parts, std::string& text, std::string& error) const {
    std::string rest;
    for (std::size_t i = 1; i < parts.size(); ++i) rest += (i > 1 ? "." : "") + parts[i];
    const NodeParameters* np = nullptr;
    for (const auto& p : params_)
      if (p.name == n.name) np = &p;
    std::vector<std::string> keys;
    if (np) {
      for (const auto& [k, v] : np->values) {
        keys.push_back(k);
        if (k == rest) return (text = v), true;
        const std::size_t dot = rest.rfind('.');
        if (dot != std::string::npos && k == rest.substr(0, dot) && is_index(rest.substr(dot + 1))) {
          const YAML::Node list = YAML::Load(v);
          const std::size_t i = std::stoul(rest.substr(dot + 1));
          if (list.IsSequence() && i < list.size()) return (text = text_of(list[i])), true;
        }
        if (k.compare(0, rest.size() + 1, rest + ".") == 0) return (text = "{...}"), true;  // a group of keys
      }
    }
    error = "node '" + n.name + "' (" + n.plugin + ") has no parameter '" + rest + "'; " + valid_list(rest, keys);
    return false;
  }

  bool clock_default(const std::vector<std::string>& parts, std::string& text, std::string& error) const {
    const std::vector<std::string> keys = {"mode", "period", "duration"};
    if (parts.size() == 2 && std::find(keys.begin(), keys.end(), parts[1]) != keys.end()) {
      text = parts[1] == "mode" ? (spec_.clock.mode == ClockMode::lockstep ? "lockstep" : "realtime")
                                : shortest((parts[1] == "period" ? spec_.clock.period_ns : spec_.clock.duration_ns) * 1e-9) + "s";
      return true;
    }
    error = "clock has no '" + (parts.size() > 1 ? parts[1] : std::string()) + "'; " + valid_list(parts.size() > 1 ? parts[1] : "", keys);
    return false;
  }

  GraphSpec spec_;
  std::vector<NodeParameters> params_;
};

struct KeyUse {
  std::string key;
  ExperimentWhere where;
  bool needs_number = false;  // relative values, or a normal whose mean is the nominal value
  std::string why;            // for the message
};

std::vector<KeyUse> key_uses(const StudySpec& st) {
  std::vector<KeyUse> uses;
  for (const auto& p : st.sweep) uses.push_back({p.key, p.where, p.relative, "its values are relative"});
  for (const auto& r : st.random) {
    const bool num = r.relative || r.mean_is_nominal;
    const char* why = r.relative ? "its distribution is relative" : "its mean is the nominal value";
    uses.push_back({r.key, r.where, num, why});
    for (const auto& w : r.with) uses.push_back({w, r.where, r.relative, "it takes the relative draw of " + r.key});
  }
  return uses;
}

using NominalTable = std::vector<std::map<std::string, double>>;  // per case: key -> number (where numeric)

GraphOptions case_options(const ExperimentSpec& x, const RunSpec& r, const std::vector<std::string>& extra) {
  GraphOptions o;
  o.graph_file = x.graph;
  o.variants = x.variants;
  o.variants.insert(o.variants.end(), r.variants.begin(), r.variants.end());
  o.sets = x.sets;
  o.sets.insert(o.sets.end(), r.sets.begin(), r.sets.end());
  o.sets.insert(o.sets.end(), extra.begin(), extra.end());
  return o;
}

// Every key of the study in every case's graph; the numbers of those that must be numbers.
NominalTable check_keys(const ExperimentSpec& x, const std::vector<std::string>& extra) {
  Diagnostics diag;
  NominalTable table(x.runs.size());
  const auto uses = key_uses(x.study);
  std::set<std::string> reported;
  for (std::size_t c = 0; c < x.runs.size(); ++c) {
    const RunSpec& r = x.runs[c];
    std::unique_ptr<Nominals> nominal;
    try {
      nominal = std::make_unique<Nominals>(case_options(x, r, extra));
    } catch (const std::exception& e) {
      diag.error({x.file, r.where.line, r.where.column}, "", "runs." + r.name,
                 "the study checks its keys against this run's graph, which does not build:\n" + std::string(e.what()));
      continue;
    }
    for (const auto& u : uses) {
      std::string text, error;
      double v = 0;
      if (!nominal->lookup(u.key, text, error)) {
        if (reported.insert(u.key).second)
          diag.error({x.file, u.where.line, u.where.column}, "", u.key, "in run '" + r.name + "': " + error);
      } else if (as_number(text, v)) {
        table[c][u.key] = v;
      } else if (u.needs_number && reported.insert(u.key).second) {
        diag.error({x.file, u.where.line, u.where.column}, "", u.key,
                   "in run '" + r.name + "': the nominal value is '" + text + "', not a number, and " + u.why);
      }
    }
  }
  if (!diag.ok()) throw ExperimentError(diag.format());
  return table;
}

statistics::Distribution distribution_of(const RandomParameter& r, double nominal) {
  statistics::Distribution d;
  d.kind = static_cast<statistics::DistributionKind>(r.distribution);
  d.a = r.mean_is_nominal ? nominal : r.a;
  d.b = r.b;
  d.lower = r.min;
  d.upper = r.max;
  return d;
}

// draws[sample][parameter]: a factor (relative) or a value, the same for every case.
std::vector<std::vector<double>> draw_samples(const ExperimentSpec& x, const NominalTable& nominal) {
  const StudySpec& st = x.study;
  std::vector<statistics::Distribution> dists;
  Diagnostics diag;
  for (const auto& r : st.random) {
    double mean = 0;
    if (r.mean_is_nominal) {
      mean = nominal.front().at(r.key);
      for (std::size_t c = 1; c < nominal.size(); ++c)
        if (nominal[c].at(r.key) != mean)
          diag.error({x.file, r.where.line, r.where.column}, "", r.key,
                     "its mean is the nominal value, which differs between runs '" + x.runs[0].name + "' and '" + x.runs[c].name +
                         "': give mean, or make it relative");
    }
    dists.push_back(distribution_of(r, mean));
    if (const char* why = dists.back().invalid(); *why)
      diag.error({x.file, r.where.line, r.where.column}, "", r.key, std::string("normal ") + why);
  }
  if (!diag.ok()) throw ExperimentError(diag.format());
  std::vector<std::vector<double>> draws(st.samples);
  for (std::size_t s = 0; s < st.samples; ++s) {
    sources::RandomStream stream(statistics::sample_seed(st.seed, s));
    for (const auto& d : dists) draws[s].push_back(d.draw(stream));
  }
  return draws;
}

// The values of sweep point `point`, odometer order (the last key changes fastest) or zipped.
std::vector<std::size_t> point_indices(const StudySpec& st, std::size_t point) {
  std::vector<std::size_t> idx(st.sweep.size());
  for (std::size_t k = st.sweep.size(); k-- > 0;) {
    const std::size_t n = st.sweep[k].values.size();
    idx[k] = st.zip ? point : point % n;
    if (!st.zip) point /= n;
  }
  return idx;
}

// v with leading zeros to at least min_width digits, or as many as count - 1 has.
std::string padded(long v, std::size_t count, std::size_t min_width) {
  const std::size_t width = std::max(min_width, std::to_string(count > 0 ? count - 1 : 0).size());
  const std::string s = std::to_string(v);
  return std::string(width > s.size() ? width - s.size() : 0, '0') + s;
}

std::string run_name(const ExperimentSpec& x, std::size_t c, long point, long sample) {
  std::string n = x.runs[c].name;
  if (point >= 0) n += "-p" + padded(point, x.study.points(), 3);
  if (sample >= 0) n += "-s" + padded(sample, x.study.samples, 4);
  return n;
}

// The study's values of one run: sweep values, then each draw for its key and `with` keys.
void add_values(const ExperimentSpec& x, const std::map<std::string, double>& nominal, const std::vector<std::size_t>& idx,
                const std::vector<double>* draw, PlannedRun& run) {
  const StudySpec& st = x.study;
  auto scaled = [&](const std::string& key, double factor) { return shortest(nominal.at(key) * factor); };
  for (std::size_t k = 0; k < st.sweep.size(); ++k) {
    const SweepParameter& p = st.sweep[k];
    run.values.emplace_back(p.key, p.relative ? scaled(p.key, p.numbers[idx[k]]) : p.values[idx[k]]);
  }
  if (!draw) return;
  for (std::size_t j = 0; j < st.random.size(); ++j) {
    const RandomParameter& r = st.random[j];
    const double d = (*draw)[j];
    run.values.emplace_back(r.key, r.relative ? scaled(r.key, d) : shortest(d));
    for (const auto& w : r.with) run.values.emplace_back(w, r.relative ? scaled(w, d) : shortest(d));
  }
}

}  // namespace

std::vector<std::string> planned_run_names(const ExperimentSpec& x) {
  std::vector<std::string> names;
  const bool sweep = !x.study.sweep.empty(), mc = x.study.samples > 0;
  for (std::size_t c = 0; c < x.runs.size(); ++c)
    for (std::size_t p = 0; p < x.study.points(); ++p)
      for (std::size_t s = 0; s < std::max<std::size_t>(1, x.study.samples); ++s)
        names.push_back(run_name(x, c, sweep ? static_cast<long>(p) : -1, mc ? static_cast<long>(s) : -1));
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<PlannedRun> plan_runs(const ExperimentSpec& x, const std::vector<std::string>& extra) {
  std::vector<PlannedRun> out;
  const StudySpec& st = x.study;
  if (st.points() * std::max<std::size_t>(1, st.samples) * x.runs.size() > 1000000)
    throw ExperimentError(x.diagnostic(st.where, "", "the study makes more than 1000000 runs"));
  const NominalTable nominal = st.active() ? check_keys(x, extra) : NominalTable(x.runs.size());
  const std::vector<std::vector<double>> draws = st.samples > 0 ? draw_samples(x, nominal) : std::vector<std::vector<double>>{};
  const bool sweep = !st.sweep.empty(), mc = st.samples > 0;
  for (std::size_t c = 0; c < x.runs.size(); ++c) {
    const RunSpec& r = x.runs[c];
    const GraphOptions o = case_options(x, r, {});
    for (std::size_t p = 0; p < st.points(); ++p) {
      for (std::size_t s = 0; s < std::max<std::size_t>(1, st.samples); ++s) {
        PlannedRun run;
        run.run = c;
        run.point = sweep ? static_cast<long>(p) : -1;
        run.sample = mc ? static_cast<long>(s) : -1;
        run.name = run_name(x, c, run.point, run.sample);
        run.group = sweep && mc ? run_name(x, c, run.point, -1) : r.name;
        run.variants = o.variants;
        run.sets = o.sets;
        add_values(x, nominal[c], point_indices(st, p), mc ? &draws[s] : nullptr, run);
        for (const auto& [k, v] : run.values) run.sets.push_back(k + "=" + v);
        run.sets.insert(run.sets.end(), extra.begin(), extra.end());
        out.push_back(std::move(run));
      }
    }
  }
  return out;
}

}  // namespace servoflow
