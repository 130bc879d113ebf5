#include "experiment_runner.hpp"
#include "table_cells.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <thread>

#include "experiment_executors.hpp"
#include "plot.hpp"
#include "servoflow/experiment.hpp"
#include "servoflow/runner.hpp"
#include "study_summary.hpp"

namespace fs = std::filesystem;

namespace servoflow {

namespace experiment {

// kExitOk, or the exit code after printing what is wrong.
int load_and_plan(const ExperimentOptions& o, ExperimentSpec& x, std::vector<PlannedRun>& plan) {
  try {
    x = load_experiment(o.file);
    if (o.recordings == "all") x.recordings = KeepRecordings::all;
    else if (o.recordings == "failed") x.recordings = KeepRecordings::failed;
    else if (o.recordings == "none") x.recordings = KeepRecordings::none;
    if (o.samples > 0) {
      if (x.study.samples == 0) {
        std::fprintf(stderr, "error: --samples %ld: %s has no monte_carlo: section\n", o.samples, o.file.c_str());
        return kExitUsage;
      }
      x.study.samples = static_cast<std::size_t>(o.samples);  // per-sample seeds: the first N of the same study
    }
    plan = plan_runs(x, o.sets);
  } catch (const ExperimentError& e) {
    std::fputs(e.what(), stderr);
    return kExitError;
  }
  return kExitOk;
}

}  // namespace experiment

namespace {

using experiment::RunState;
using experiment::RunStatus;
using experiment::status_name;

std::string self_exe() {
  char buf[4096];
  ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return "/proc/self/exe";
  return std::string(buf, static_cast<std::size_t>(n));
}

std::string shortest(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

using tools::csv_cell;
using tools::md_cell;

std::string header_with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

void write_summary_csv(const fs::path& file, const ExperimentSpec& x, const std::vector<RunState>& runs) {
  std::ofstream f(file);
  f << "run,status";
  for (const auto& m : x.metrics) f << ',' << csv_cell(m.name);
  f << "\n";
  for (const auto& r : runs) {
    f << csv_cell(r.run->name) << ',' << status_name(r.status);
    for (std::size_t i = 0; i < x.metrics.size(); ++i) {
      f << ',';
      if (i < r.result.metrics.size() && r.result.metrics[i].ok) f << shortest(r.result.metrics[i].value);
    }
    f << "\n";
  }
}

std::string metric_cell(const MetricSpec& m, const MetricValue& v) {
  if (!v.ok) return "error";
  if (m.kind == MetricKind::any_abs_at_least) return v.value != 0 ? "yes" : "no";
  return short_number(v.value);
}

// The table alone (also printed to stdout).
std::string summary_table(const ExperimentSpec& x, const std::vector<RunState>& runs) {
  std::set<std::string> with_paper;
  for (const auto& r : runs)
    for (const auto& [k, v] : x.runs[r.run->run].paper) with_paper.insert(k);
  std::string head = "| run | status |", rule = "|:---|:---|";
  for (const auto& m : x.metrics) {
    head += " " + md_cell(header_with_unit(m.name, m.kind == MetricKind::any_abs_at_least ? "" : m.unit)) + " |";
    rule += "---:|";
    if (with_paper.count(m.name)) {
      head += " " + md_cell(header_with_unit(m.name + " paper", m.unit)) + " |";
      rule += "---:|";
    }
  }
  std::string out = head + "\n" + rule + "\n";
  for (const auto& r : runs) {
    const RunSpec& spec = x.runs[r.run->run];
    out += "| " + md_cell(r.run->name) + " | " + status_name(r.status) + " |";
    for (std::size_t i = 0; i < x.metrics.size(); ++i) {
      const MetricSpec& m = x.metrics[i];
      out += " " + (i < r.result.metrics.size() ? md_cell(metric_cell(m, r.result.metrics[i])) : std::string("—")) + " |";
      if (with_paper.count(m.name)) {
        auto it = spec.paper.find(m.name);
        out += " " + (it != spec.paper.end() ? short_number(it->second) : std::string("")) + " |";
      }
    }
    out += "\n";
  }
  return out;
}

std::string list_or_none(const std::vector<std::string>& v) {
  if (v.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + ("`" + v[i] + "`");
  return s;
}

std::string describe_metric(const MetricSpec& m) {
  std::string fields, ref;
  for (std::size_t i = 0; i < m.fields.size(); ++i) fields += (i ? ", " : "") + m.fields[i];
  for (std::size_t i = 0; i < m.reference_fields.size(); ++i) ref += (i ? ", " : "") + m.reference_fields[i];
  std::string s = std::string(metric_kind_name(m.kind)) + " of `" + m.topic + "` " + fields;
  if (is_error_metric(m.kind)) s += " against `" + m.reference + "` " + ref;
  if (m.kind == MetricKind::any_abs_at_least) s += ", threshold " + short_number(m.threshold);
  const bool from = m.window.from > -1e300, to = m.window.to < 1e300;
  if (from && to) s += ", " + short_number(m.window.from) + " s <= t <= " + short_number(m.window.to) + " s";
  else if (from) s += ", t >= " + short_number(m.window.from) + " s";
  else if (to) s += ", t <= " + short_number(m.window.to) + " s";
  if (!m.description.empty()) s += " — " + m.description;
  return s;
}

// The runs --run asks for (a listed run, a study's case, or one run of a study); all without --run.
bool select_runs(const ExperimentOptions& o, const ExperimentSpec& x, const std::vector<PlannedRun>& plan,
                 std::vector<RunState>& out) {
  for (const auto& name : o.only) {
    bool found = x.find_run(name) != nullptr;
    for (const auto& p : plan) found = found || p.name == name;
    if (!found) {
      std::string list;
      for (const auto& r : x.runs) list += (list.empty() ? "" : ", ") + r.name;
      std::fprintf(stderr, "error: --run %s: no such run in %s; valid: %s%s\n", name.c_str(), o.file.c_str(), list.c_str(),
                   x.study.active() ? (" (or one run of the study, e.g. " + plan.front().name + ")").c_str() : "");
      return false;
    }
  }
  for (const auto& p : plan) {
    const std::string& case_name = x.runs[p.run].name;
    if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), p.name) == o.only.end() &&
        std::find(o.only.begin(), o.only.end(), case_name) == o.only.end())
      continue;
    RunState s;
    s.run = &p;
    out.push_back(std::move(s));
  }
  return true;
}

// --resume: runs with a result.yaml made with the same variants and sets are kept (failed ones
// too, unless --retry-failed: a deterministic run fails again); the others are made.
void resume_runs(const ExperimentOptions& o, const ExperimentSpec& x, const fs::path& out, std::vector<RunState>& runs) {
  std::size_t kept = 0, stale = 0, retried = 0;
  for (auto& r : runs) {
    std::string why;
    if (!experiment::read_result(experiment::run_dir(out, *r.run), x, *r.run, r.result, why)) {
      stale += why != "no result";
      continue;
    }
    if (r.result.status == RunStatus::failed && o.retry_failed) {
      ++retried;
      continue;
    }
    r.status = r.result.status;
    r.resumed = true;
    ++kept;
  }
  std::fprintf(stderr, "resume: %zu of %zu runs kept%s%s\n", kept, runs.size(),
               stale ? (", " + std::to_string(stale) + " made again (their settings changed)").c_str() : "",
               retried ? (", " + std::to_string(retried) + " failed ones made again").c_str() : "");
}

// Every finished run's result.yaml (what the executor knew of it stays otherwise).
void collect_results(const ExperimentSpec& x, const fs::path& out, std::vector<RunState>& runs) {
  for (auto& r : runs) {
    if (r.resumed || (r.status != RunStatus::ok && r.status != RunStatus::failed)) continue;
    experiment::RunResult res;
    std::string why;
    if (experiment::read_result(experiment::run_dir(out, *r.run), x, *r.run, res, why)) {
      r.result = res;
      r.status = res.status;
    } else if (r.status == RunStatus::ok) {
      r.status = RunStatus::failed;
      r.result.message = "no result.yaml (" + why + ")";
    }
  }
}

struct PlotOutcome {
  std::vector<std::string> files;
  bool errors = false;
};

// Recording plots (time, error, xy) from the completed runs' CSVs, box and scatter plots from the
// study's results; all through one gnuplot.
PlotOutcome draw_plots(const ExperimentSpec& x, const std::vector<RunState>& runs, const fs::path& out,
                       std::vector<std::string>& messages) {
  PlotOutcome result;
  std::vector<std::pair<plot::Figure, std::string>> figures;
  std::vector<const PlotSpec*> drawn;
  auto plot_error = [&](const PlotSpec& p, const std::string& message) {
    auto w = p.key_where.count("topic") ? p.key_where.at("topic") : p.where;
    messages.push_back(x.diagnostic(w, "plots." + p.name, message));
    result.errors = true;
  };
  const auto stats = x.study.active() ? experiment::study_statistics(x, runs) : std::vector<std::vector<experiment::GroupStatistics>>{};
  for (const PlotSpec& p : x.plots) {
    try {
      if (p.kind == PlotKind::box || p.kind == PlotKind::scatter) {
        figures.emplace_back(experiment::study_figure(p, x, runs, stats), (out / (p.name + ".png")).string());
        drawn.push_back(&p);
        continue;
      }
      std::vector<plot::RunRecording> recs;
      for (const auto& r : runs) {
        if (r.status != RunStatus::ok) continue;
        const std::string& case_name = x.runs[r.run->run].name;
        if (!p.runs.empty() && std::find(p.runs.begin(), p.runs.end(), r.run->name) == p.runs.end() &&
            std::find(p.runs.begin(), p.runs.end(), case_name) == p.runs.end())
          continue;
        recs.push_back({r.run->name, experiment::run_dir(out, *r.run).string()});
      }
      if (recs.empty()) {  // a consequence of failed runs, which are reported already
        messages.push_back(x.file + ":" + std::to_string(p.where.line) + ":" + std::to_string(p.where.column) +
                           ": note: plot '" + p.name + "' not drawn: none of its runs completed");
        continue;
      }
      plot::Figure fig;
      if (p.kind == PlotKind::bode) {
        const auto m = std::find_if(x.metrics.begin(), x.metrics.end(), [&](const MetricSpec& s) { return s.name == p.metric; });
        plot::build_bode(p, *m, recs, fig);  // the loader checked that the metric exists
      } else {
        plot::build_series(p, recs, fig);
      }
      figures.emplace_back(std::move(fig), (out / (p.name + ".png")).string());
      drawn.push_back(&p);
    } catch (const std::exception& e) {
      plot_error(p, e.what());
    }
  }
  std::vector<std::string> plot_errors = plot::render_all(figures);
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    if (plot_errors[i].empty()) result.files.push_back(drawn[i]->name + ".png");
    else plot_error(*drawn[i], plot_errors[i]);
  }
  return result;
}

// Metrics that could not be computed, each message once (a study repeats them for every run).
bool metric_errors(const std::vector<RunState>& runs, std::vector<std::string>& messages) {
  bool errors = false;
  std::set<std::string> seen;
  for (const auto& r : runs) {
    if (r.status != RunStatus::ok) continue;
    for (const auto& m : r.result.metrics) {
      if (m.ok) continue;
      errors = true;
      if (seen.insert(m.error).second) messages.push_back(m.error + " (run '" + r.run->name + "')");
    }
  }
  return errors;
}

std::string case_line(const ExperimentSpec& x, const RunSpec& spec, const std::string& name) {
  std::vector<std::string> variants = x.variants, sets = x.sets;
  variants.insert(variants.end(), spec.variants.begin(), spec.variants.end());
  sets.insert(sets.end(), spec.sets.begin(), spec.sets.end());
  std::string s = "- **" + name + "**";
  if (!spec.description.empty()) s += ": " + spec.description;
  return s + " (variants " + list_or_none(variants) + "; sets " + list_or_none(sets) + ")";
}

// Every run of an experiment; a study's cases, then its failed runs (the first 20).
void write_runs_section(std::ofstream& md, const ExperimentSpec& x, const std::vector<RunState>& runs) {
  const bool study = x.study.active();
  md << (study ? "\n## Cases\n\n" : "\n## Runs\n\n");
  if (study)
    for (const auto& spec : x.runs) md << case_line(x, spec, spec.name) << "\n";
  std::size_t failures = 0;
  for (const auto& r : runs) {
    if (study && r.status == RunStatus::ok) continue;
    if (study && ++failures == 1) md << "\n## Runs that did not complete\n\n";
    if (study && failures > 20) continue;
    md << (study ? "- **" + r.run->name + "**" : case_line(x, x.runs[r.run->run], r.run->name));
    if (r.status == RunStatus::failed)
      md << " — **failed** (exit " << r.result.exit_code << "): `" << md_cell(r.result.message) << "` (see `runs/" << r.run->name
         << "/servoflow.log`)";
    else if (r.status != RunStatus::ok)
      md << " — " << status_name(r.status);
    md << "\n";
  }
  if (failures > 20) md << "- ... and " << failures - 20 << " more (summary.csv lists every run)\n";
}

void write_summary_md(const fs::path& file, const ExperimentOptions& o, const ExperimentSpec& x,
                      const std::vector<RunState>& runs, const std::string& table, const std::vector<std::string>& plots) {
  std::ofstream md(file);
  md << "# " << x.name << "\n\n";
  if (!x.description.empty()) md << x.description << "\n\n";
  md << "Experiment `" << o.file << "`, graph `" << x.graph << "`; " << runs.size() << " runs, recorded in `runs/<run>/`";
  if (!o.sets.empty()) md << "; every run with " << list_or_none(o.sets);
  md << ".\n\n";
  if (x.study.active())
    md << "## Study\n\n" << experiment::describe_study(x) << "\nEach case's runs, per metric (statistics.csv has p25, p75, min and max too; "
       << "summary.csv every run and its values):\n\n";
  md << table;
  write_runs_section(md, x, runs);
  if (!x.metrics.empty()) {
    md << "\n## Metrics\n\n";
    for (const auto& m : x.metrics) md << "- **" << m.name << "**: " << describe_metric(m) << "\n";
  }
  if (!plots.empty()) {
    md << "\n## Plots\n\n";
    for (const auto& f : plots) md << "![" << fs::path(f).stem().string() << "](" << f << ")\n\n";
  }
}

bool prepare_out_dir(const ExperimentOptions& o) {
  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot make %s: %s\n", (out / "runs").c_str(), ec.message().c_str());
    return false;
  }
  if (!fs::equivalent(o.file, out / "experiment.yaml", ec))  // not when re-run from the copy itself
    fs::copy_file(o.file, out / "experiment.yaml", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot copy %s into %s: %s\n", o.file.c_str(), o.out_dir.c_str(), ec.message().c_str());
    return false;
  }
  return true;
}

bool execute(const ExperimentOptions& o, const ExperimentSpec& x, std::vector<RunState>& runs) {
  experiment::ExecutorContext c{x, o, {}, fs::path(o.out_dir), self_exe()};
  c.settings.keep = x.recordings;
  c.settings.record_topics = experiment::needed_topics(x);
  if (o.executor == "process") return experiment::run_processes(c, runs);
  if (o.executor == "slurm") return experiment::run_slurm(c, runs);
  return experiment::run_local(c, runs);
}

}  // namespace

int run_experiment(const ExperimentOptions& options) {
  if (options.worker) return experiment::run_worker(options);
  ExperimentOptions o = options;
  ExperimentSpec x;
  std::vector<PlannedRun> plan;
  if (int rc = experiment::load_and_plan(o, x, plan); rc != kExitOk) return rc;
  std::vector<RunState> runs;
  if (!select_runs(o, x, plan, runs)) return kExitUsage;
  o.jobs = std::min<int>(o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                         static_cast<int>(std::max<std::size_t>(1, runs.size())));
  if ((o.executor == "process" || o.observe) && (o.domain < 0 || o.domain + o.jobs - 1 > 232)) {
    std::fprintf(stderr, "error: --domain %d with %d jobs needs DDS domains %d..%d; valid ids are 0..232\n", o.domain, o.jobs,
                 o.domain, o.domain + o.jobs - 1);
    return kExitUsage;
  }
  if (!prepare_out_dir(o)) return kExitError;
  const fs::path out(o.out_dir);
  if (o.resume) resume_runs(o, x, out, runs);

  const auto t0 = std::chrono::steady_clock::now();
  bool completed = false;
  try {
    completed = execute(o, x, runs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return kExitError;
  }
  for (auto& r : runs)
    if (r.status == RunStatus::pending || r.status == RunStatus::running) r.status = RunStatus::skipped;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  collect_results(x, out, runs);

  const auto t_plots = std::chrono::steady_clock::now();
  std::vector<std::string> messages;
  const bool errors = metric_errors(runs, messages);
  const PlotOutcome plots = draw_plots(x, runs, out, messages);
  const double plot_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_plots).count();

  std::string table;
  if (x.study.active()) {
    const auto stats = experiment::study_statistics(x, runs);
    experiment::write_study_summary_csv(out / "summary.csv", x, runs);
    experiment::write_statistics_csv(out / "statistics.csv", x, stats);
    table = experiment::statistics_tables(x, stats);
  } else {
    write_summary_csv(out / "summary.csv", x, runs);
    table = summary_table(x, runs);
  }
  write_summary_md(out / "summary.md", o, x, runs, table, plots.files);

  std::fputs(table.c_str(), stdout);
  std::size_t failed = 0, reported = 0;
  for (const auto& r : runs) {
    if (r.status != RunStatus::failed) continue;
    if (++failed > 10) continue;
    ++reported;
    std::fprintf(stderr, "run '%s' failed (exit %d): %s\n  log: %s\n", r.run->name.c_str(), r.result.exit_code,
                 r.result.message.c_str(), (experiment::run_dir(out, *r.run) / "servoflow.log").c_str());
  }
  if (failed > reported) std::fprintf(stderr, "... and %zu more failed runs (see summary.csv)\n", failed - reported);
  for (const auto& m : messages) std::fprintf(stderr, "%s\n", m.c_str());
  const std::string how = o.executor == "slurm" ? "through Slurm" : o.executor + " executor, " + std::to_string(o.jobs) + " jobs";
  std::fprintf(stderr, "experiment %s: %zu runs (%zu failed) in %.2f s wall (%s), plots %.2f s; wrote %s/summary.csv%s, summary.md, %zu plots\n",
               x.name.c_str(), runs.size(), failed, wall, how.c_str(), plot_s, o.out_dir.c_str(),
               x.study.active() ? ", statistics.csv" : "", plots.files.size());
  if (!completed) {
    std::fprintf(stderr, "interrupted: the summary covers the runs that completed; --resume makes the others\n");
    return kExitError;
  }
  if (errors || plots.errors) return kExitError;
  if (failed > 0 && !o.keep_going) return kExitError;
  return kExitOk;
}

}  // namespace servoflow
