#include "study_summary.hpp"
#include "table_cells.hpp"

#include <statistics/sample_statistics.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

namespace fs = std::filesystem;

namespace servoflow::experiment {

namespace {

std::string shortest(double v) {
  if (std::isnan(v)) return "";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string short_number(double v) {
  if (std::isnan(v)) return "—";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

using tools::csv_cell;
using tools::md_cell;

std::vector<std::string> groups_in_order(const std::vector<RunState>& runs) {
  std::vector<std::string> g;
  for (const auto& r : runs)
    if (g.empty() || g.back() != r.run->group) g.push_back(r.run->group);  // plan order keeps a group together
  return g;
}

bool has_value(const RunState& r, std::size_t metric) {
  return r.status == RunStatus::ok && metric < r.result.metrics.size() && r.result.metrics[metric].ok &&
         !std::isnan(r.result.metrics[metric].value);
}

std::string value_of(const PlannedRun& run, const std::string& key) {
  for (const auto& [k, v] : run.values)
    if (k == key) return v;
  return "";
}

const char* distribution_name(StudyDistribution d) {
  switch (d) {
    case StudyDistribution::uniform: return "uniform";
    case StudyDistribution::normal: return "normal";
    case StudyDistribution::log_uniform: return "log-uniform";
  }
  return "?";
}

std::string describe(const RandomParameter& r) {
  std::string s = distribution_name(r.distribution);
  if (r.relative && r.distribution == StudyDistribution::normal)
    s += " factor of the nominal value, mean 1, std " + short_number(r.b);
  else if (r.relative)
    s += " factor of the nominal value in [" + short_number(r.a) + ", " + short_number(r.b) + "] (±" +
         short_number((r.b - r.a) * 50) + " %)";
  else if (r.distribution == StudyDistribution::normal)
    s += ", mean " + (r.mean_is_nominal ? std::string("the nominal value") : short_number(r.a)) + ", std " + short_number(r.b);
  else
    s += " in [" + short_number(r.a) + ", " + short_number(r.b) + "]";
  if (r.min > -1e300 || r.max < 1e300)
    s += ", truncated to [" + short_number(r.min) + ", " + short_number(r.max) + "]" + (r.relative ? " (factors)" : "");
  if (!r.with.empty()) {
    s += "; the same draw for";
    for (const auto& w : r.with) s += " `" + w + "`";
  }
  return s;
}

}  // namespace

std::vector<std::vector<GroupStatistics>> study_statistics(const ExperimentSpec& x, const std::vector<RunState>& runs) {
  const auto groups = groups_in_order(runs);
  std::vector<std::vector<GroupStatistics>> out;
  for (std::size_t m = 0; m < x.metrics.size(); ++m) {
    std::vector<GroupStatistics> per_group;
    for (const auto& g : groups) {
      GroupStatistics gs;
      gs.group = g;
      std::vector<double> values;
      for (const auto& r : runs) {
        if (r.run->group != g) continue;
        ++gs.runs;
        if (has_value(r, m)) values.push_back(r.result.metrics[m].value);
        else ++gs.failed;
      }
      const statistics::SampleSummary s = statistics::summarise(values);
      gs.n = static_cast<double>(s.n);
      gs.mean = s.mean, gs.std = s.std, gs.min = s.min, gs.max = s.max;
      gs.p5 = s.p5, gs.p25 = s.p25, gs.p50 = s.p50, gs.p75 = s.p75, gs.p95 = s.p95;
      gs.worst = x.metrics[m].worst_is_min ? s.min : s.max;
      per_group.push_back(gs);
    }
    out.push_back(std::move(per_group));
  }
  return out;
}

void write_study_summary_csv(const fs::path& file, const ExperimentSpec& x, const std::vector<RunState>& runs) {
  const bool sweep = !x.study.sweep.empty(), mc = x.study.samples > 0;
  const auto keys = x.study.keys();
  std::ofstream f(file);
  f << "run,status,case";
  if (sweep) f << ",point";
  if (mc) f << ",sample";
  for (const auto& k : keys) f << ',' << csv_cell(k);
  for (const auto& m : x.metrics) f << ',' << csv_cell(m.name);
  f << "\n";
  for (const auto& r : runs) {
    f << csv_cell(r.run->name) << ',' << status_name(r.status) << ',' << csv_cell(x.runs[r.run->run].name);
    if (sweep) f << ',' << r.run->point;
    if (mc) f << ',' << r.run->sample;
    for (const auto& k : keys) f << ',' << csv_cell(value_of(*r.run, k));
    for (std::size_t i = 0; i < x.metrics.size(); ++i) {
      f << ',';
      if (r.status == RunStatus::ok && i < r.result.metrics.size() && r.result.metrics[i].ok) f << shortest(r.result.metrics[i].value);
    }
    f << "\n";
  }
}

void write_statistics_csv(const fs::path& file, const ExperimentSpec& x, const std::vector<std::vector<GroupStatistics>>& stats) {
  std::ofstream f(file);
  f << "group,metric,runs,failed,mean,std,min,p5,p25,p50,p75,p95,max,worst\n";
  for (std::size_t m = 0; m < stats.size(); ++m)
    for (const auto& g : stats[m]) {
      f << csv_cell(g.group) << ',' << csv_cell(x.metrics[m].name) << ',' << g.runs << ',' << g.failed;
      for (double v : {g.mean, g.std, g.min, g.p5, g.p25, g.p50, g.p75, g.p95, g.max, g.worst}) f << ',' << shortest(v);
      f << "\n";
    }
}

std::string statistics_tables(const ExperimentSpec& x, const std::vector<std::vector<GroupStatistics>>& stats) {
  std::string out;
  for (std::size_t m = 0; m < stats.size(); ++m) {
    const MetricSpec& spec = x.metrics[m];
    const std::string unit = spec.kind == MetricKind::any_abs_at_least || spec.unit.empty() ? "" : " [" + spec.unit + "]";
    out += "**" + spec.name + "**" + unit + (spec.kind == MetricKind::any_abs_at_least ? " (1 = yes: the mean is the fraction)" : "") +
           ", worst = " + (spec.worst_is_min ? "min" : "max") + "\n\n";
    out += "| case | runs | failed | mean | std | p5 | p50 | p95 | worst |\n|:---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& g : stats[m]) {
      out += "| " + md_cell(g.group) + " | " + std::to_string(g.runs) + " | " + std::to_string(g.failed);
      for (double v : {g.mean, g.std, g.p5, g.p50, g.p95, g.worst}) out += " | " + short_number(v);
      out += " |\n";
    }
    out += "\n";
  }
  return out;
}

std::string describe_study(const ExperimentSpec& x) {
  const StudySpec& st = x.study;
  std::string s;
  if (!st.sweep.empty()) {
    s += "- sweep (" + std::string(st.zip ? "zipped" : "every combination") + ", " + std::to_string(st.points()) + " points):\n";
    for (const auto& p : st.sweep) {
      s += "  - `" + p.key + "`" + (p.relative ? " (factors of the nominal value)" : "") + ":";
      for (std::size_t i = 0; i < p.values.size(); ++i) s += (i ? ", " : " ") + p.values[i];
      s += "\n";
    }
  }
  if (st.samples > 0) {
    s += "- Monte Carlo: " + std::to_string(st.samples) + " samples, seed " + std::to_string(st.seed) +
         "; every case runs on the same samples:\n";
    for (const auto& r : st.random) s += "  - `" + r.key + "`: " + describe(r) + "\n";
  }
  return s;
}

plot::Figure study_figure(const PlotSpec& p, const ExperimentSpec& x, const std::vector<RunState>& runs,
                          const std::vector<std::vector<GroupStatistics>>& stats) {
  std::size_t m = 0;
  while (m < x.metrics.size() && x.metrics[m].name != p.metric) ++m;
  if (m == x.metrics.size()) throw std::runtime_error("no metric '" + p.metric + "'");
  const MetricSpec& spec = x.metrics[m];
  auto wanted = [&](std::size_t run) {
    return p.runs.empty() || std::find(p.runs.begin(), p.runs.end(), x.runs[run].name) != p.runs.end();
  };
  plot::Figure fig;
  fig.title = p.title.empty() ? p.name : p.title;
  fig.ylabel = plot::axis_label(p.ylabel.empty() ? spec.name : p.ylabel, p.unit.empty() ? spec.unit : p.unit);
  if (p.kind == PlotKind::box) {
    for (const auto& g : stats[m]) {
      const RunState* any = nullptr;
      for (const auto& r : runs)
        if (r.run->group == g.group) any = &r;
      if (!any || !wanted(any->run->run) || g.n == 0) continue;
      fig.boxes.push_back({g.group, g.p5, g.p25, g.p50, g.p75, g.p95, g.worst});
    }
    if (fig.boxes.empty()) throw std::runtime_error("no run of the plot's cases completed");
    return fig;
  }
  fig.xlabel = p.xlabel.empty() ? p.parameter : p.xlabel;
  std::map<std::string, std::size_t> series_of;
  for (const auto& r : runs) {
    if (!wanted(r.run->run) || !has_value(r, m)) continue;
    char* end = nullptr;
    const std::string text = value_of(*r.run, p.parameter);
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0')
      throw std::runtime_error("parameter " + p.parameter + " has the value '" + text + "', not a number: a scatter plot needs numbers");
    const std::string& label = x.runs[r.run->run].name;
    if (!series_of.count(label)) {
      series_of[label] = fig.series.size();
      plot::Series s;
      s.label = label;
      s.points = true;
      fig.series.push_back(s);
    }
    plot::Series& s = fig.series[series_of[label]];
    s.x.push_back(v);
    s.y.push_back(r.result.metrics[m].value);
  }
  if (fig.series.empty()) throw std::runtime_error("no run of the plot's cases completed");
  return fig;
}

}  // namespace servoflow::experiment
