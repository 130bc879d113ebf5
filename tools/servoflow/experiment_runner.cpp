#include "experiment_runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "plot.hpp"
#include "servoflow/experiment.hpp"
#include "servoflow/runner.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace servoflow {

namespace {

volatile sig_atomic_t g_stop = 0;
void on_stop(int) { g_stop = 1; }
void on_tick(int) {}

enum class RunStatus { pending, running, ok, failed, interrupted, skipped };

const char* status_name(RunStatus s) {
  switch (s) {
    case RunStatus::pending: return "pending";
    case RunStatus::running: return "running";
    case RunStatus::ok: return "ok";
    case RunStatus::failed: return "failed";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::skipped: return "skipped";
  }
  return "?";
}

struct RunState {
  const RunSpec* spec = nullptr;
  RunStatus status = RunStatus::pending;
  pid_t pid = -1;
  int slot = -1;
  int exit_code = 0;
  std::string why;  // failed: the child's last error line
  double wall_s = 0;
  std::chrono::steady_clock::time_point started;
  fs::path dir;
  std::vector<MetricValue> metrics;
};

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

// A CSV cell: quoted when it holds a comma or a quote.
std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string md_cell(std::string s) {
  for (std::size_t i = 0; (i = s.find('|', i)) != std::string::npos; i += 2) s.replace(i, 1, "\\|");
  return s;
}

// The last line of a child's log that says what went wrong.
std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos) last_error = line;
  }
  return last_error.empty() ? last : last_error;
}

std::string header_with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

class Progress {
 public:
  Progress(bool on, std::string name, std::size_t total) : on_(on), name_(std::move(name)), total_(total) {
    start_ = std::chrono::steady_clock::now();
  }
  void show(const std::vector<RunState>& runs) {
    if (!on_) return;
    std::size_t done = 0, failed = 0;
    std::string running;
    for (const auto& r : runs) {
      if (r.status == RunStatus::ok || r.status == RunStatus::failed || r.status == RunStatus::interrupted) ++done;
      if (r.status == RunStatus::failed) ++failed;
      if (r.status == RunStatus::running) running += (running.empty() ? "" : ", ") + r.spec->name;
    }
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r\033[K%s: %zu/%zu runs done%s, %.1f s%s%s", name_.c_str(), done, total_,
                 failed ? (", " + std::to_string(failed) + " failed").c_str() : "", t,
                 running.empty() ? "" : "; running: ", running.c_str());
    std::fflush(stderr);
  }
  void note(const char* what) {
    if (!on_) return;
    std::fprintf(stderr, "; %s", what);
    std::fflush(stderr);
  }
  void finish() {
    if (on_) std::fputs("\n", stderr);
  }

 private:
  bool on_;
  std::string name_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
};

pid_t spawn_run(const std::string& exe, const ExperimentSpec& x, const ExperimentOptions& o, RunState& r, int domain,
                std::string& error) {
  std::vector<std::string> args{exe, "run", x.graph};
  auto add_all = [&](const char* flag, const std::vector<std::string>& items) {
    for (const auto& i : items) {
      args.push_back(flag);
      args.push_back(i);
    }
  };
  add_all("--variant", x.variants);
  add_all("--variant", r.spec->variants);
  add_all("--set", x.sets);
  add_all("--set", r.spec->sets);
  add_all("--set", o.sets);
  args.insert(args.end(), {"--record", r.dir.string(), "--domain", std::to_string(domain), "--no-progress"});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const std::string log = (r.dir / "servoflow.log").string();
  {
    std::ofstream cmd(log);
    cmd << "#";
    for (const auto& a : args) cmd << ' ' << a;
    cmd << "\n";
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log.c_str(), O_WRONLY | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  pid_t pid = -1;
  int rc = posix_spawn(&pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    error = "cannot start " + exe + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

void write_summary_csv(const fs::path& file, const ExperimentSpec& x, const std::vector<RunState>& runs) {
  std::ofstream f(file);
  f << "run,status";
  for (const auto& m : x.metrics) f << ',' << csv_cell(m.name);
  f << "\n";
  for (const auto& r : runs) {
    f << csv_cell(r.spec->name) << ',' << status_name(r.status);
    for (std::size_t i = 0; i < x.metrics.size(); ++i) {
      f << ',';
      if (i < r.metrics.size() && r.metrics[i].ok) f << shortest(r.metrics[i].value);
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
    for (const auto& [k, v] : r.spec->paper) with_paper.insert(k);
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
    out += "| " + md_cell(r.spec->name) + " | " + status_name(r.status) + " |";
    for (std::size_t i = 0; i < x.metrics.size(); ++i) {
      const MetricSpec& m = x.metrics[i];
      out += " " + (i < r.metrics.size() ? md_cell(metric_cell(m, r.metrics[i])) : std::string("—")) + " |";
      if (with_paper.count(m.name)) {
        auto it = r.spec->paper.find(m.name);
        out += " " + (it != r.spec->paper.end() ? short_number(it->second) : std::string("")) + " |";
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

}  // namespace

int run_experiment(const ExperimentOptions& o) {
  ExperimentSpec x;
  try {
    x = load_experiment(o.file);
  } catch (const ExperimentError& e) {
    std::fputs(e.what(), stderr);
    return kExitError;
  }
  for (const auto& name : o.only) {
    if (!x.find_run(name)) {
      std::vector<std::string> names;
      for (const auto& r : x.runs) names.push_back(r.name);
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      std::fprintf(stderr, "error: --run %s: no such run in %s; valid: %s\n", name.c_str(), o.file.c_str(), list.c_str());
      return kExitUsage;
    }
  }
  std::vector<RunState> runs;
  for (const auto& r : x.runs)
    if (o.only.empty() || std::find(o.only.begin(), o.only.end(), r.name) != o.only.end()) {
      RunState s;
      s.spec = &r;
      s.dir = fs::path(o.out_dir) / "runs" / r.name;
      runs.push_back(std::move(s));
    }

  int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min<int>(jobs, static_cast<int>(runs.size()));
  if (o.domain < 0 || o.domain + jobs - 1 > 232) {
    std::fprintf(stderr, "error: --domain %d with %d jobs needs DDS domains %d..%d; valid ids are 0..232\n", o.domain, jobs,
                 o.domain, o.domain + jobs - 1);
    return kExitUsage;
  }

  const fs::path out(o.out_dir);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot make %s: %s\n", (out / "runs").c_str(), ec.message().c_str());
    return kExitError;
  }
  if (!fs::equivalent(o.file, out / "experiment.yaml", ec))  // not when re-run from the copy itself
    fs::copy_file(o.file, out / "experiment.yaml", fs::copy_options::overwrite_existing, ec);
  if (ec) {
    std::fprintf(stderr, "error: cannot copy %s into %s: %s\n", o.file.c_str(), o.out_dir.c_str(), ec.message().c_str());
    return kExitError;
  }

  struct sigaction sa {};
  sa.sa_handler = on_stop;  // no SA_RESTART: waitpid() returns on a signal
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {}, old_term {}, old_alrm {};
  g_stop = 0;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  const bool show = o.progress && isatty(STDERR_FILENO);
  Progress progress(show, x.name, runs.size());
  itimerval tick{};
  if (show) {
    struct sigaction st {};
    st.sa_handler = on_tick;
    sigemptyset(&st.sa_mask);
    sigaction(SIGALRM, &st, &old_alrm);
    tick.it_interval.tv_usec = 500000;
    tick.it_value.tv_usec = 500000;
    setitimer(ITIMER_REAL, &tick, nullptr);
  }

  const std::string exe = self_exe();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<bool> slot_busy(static_cast<std::size_t>(jobs), false);
  std::size_t next = 0;
  int running = 0;
  bool interrupted = false;
  progress.show(runs);
  while (true) {
    if (g_stop && !interrupted) {
      interrupted = true;
      for (auto& r : runs)
        if (r.status == RunStatus::running) kill(r.pid, SIGINT);  // the terminal may have sent it already
    }
    while (!interrupted && running < jobs && next < runs.size()) {
      RunState& r = runs[next++];
      int slot = static_cast<int>(std::find(slot_busy.begin(), slot_busy.end(), false) - slot_busy.begin());
      fs::remove_all(r.dir, ec);
      fs::create_directories(r.dir, ec);
      std::string error;
      r.started = std::chrono::steady_clock::now();
      r.pid = spawn_run(exe, x, o, r, o.domain + slot, error);
      if (r.pid < 0) {
        r.status = RunStatus::failed;
        r.why = error;
        continue;
      }
      r.status = RunStatus::running;
      r.slot = slot;
      slot_busy[static_cast<std::size_t>(slot)] = true;
      ++running;
      progress.show(runs);
    }
    if (running == 0) break;
    int status = 0;
    pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) {
        progress.show(runs);
        continue;
      }
      break;  // ECHILD: nothing left (should not happen while running > 0)
    }
    auto it = std::find_if(runs.begin(), runs.end(), [&](const RunState& r) { return r.pid == pid && r.status == RunStatus::running; });
    if (it == runs.end()) continue;
    RunState& r = *it;
    --running;
    slot_busy[static_cast<std::size_t>(r.slot)] = false;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.started).count();
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    if (interrupted) r.status = RunStatus::interrupted;
    else if (r.exit_code == 0) r.status = RunStatus::ok;
    else {
      r.status = RunStatus::failed;
      r.why = last_error_line(r.dir / "servoflow.log");
    }
    progress.show(runs);
  }
  for (auto& r : runs)
    if (r.status == RunStatus::pending) r.status = RunStatus::skipped;
  if (show) {
    tick = {};
    setitimer(ITIMER_REAL, &tick, nullptr);
    sigaction(SIGALRM, &old_alrm, nullptr);
  }
  progress.show(runs);
  progress.note("metrics and plots");
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Metrics.
  const auto t_metrics = std::chrono::steady_clock::now();
  bool errors = false;
  std::vector<std::string> messages;
  for (auto& r : runs) {
    if (r.status != RunStatus::ok) continue;
    r.metrics = evaluate_metrics(x, r.dir.string());
    for (const auto& m : r.metrics)
      if (!m.ok) {
        errors = true;
        messages.push_back(m.error + " (run '" + r.spec->name + "')");
      }
  }

  // Plots, from the runs that completed.
  std::vector<std::string> plot_files;
  std::vector<std::pair<plot::Figure, std::string>> figures;
  std::vector<const PlotSpec*> drawn;
  auto plot_error = [&](const PlotSpec& p, const std::string& message) {
    auto w = p.key_where.count("topic") ? p.key_where.at("topic") : p.where;
    messages.push_back(x.diagnostic(w, "plots." + p.name, message));
    errors = true;
  };
  for (const PlotSpec& p : x.plots) {
    std::vector<plot::RunRecording> recs;
    for (const auto& r : runs) {
      if (r.status != RunStatus::ok) continue;
      if (!p.runs.empty() && std::find(p.runs.begin(), p.runs.end(), r.spec->name) == p.runs.end()) continue;
      recs.push_back({r.spec->name, r.dir.string()});
    }
    if (recs.empty()) {  // a consequence of failed runs, which are reported already
      messages.push_back(x.file + ":" + std::to_string(p.where.line) + ":" + std::to_string(p.where.column) +
                         ": note: plot '" + p.name + "' not drawn: none of its runs completed");
      continue;
    }
    try {
      plot::Figure fig;
      plot::build_series(p, recs, fig);
      figures.emplace_back(std::move(fig), (out / (p.name + ".png")).string());
      drawn.push_back(&p);
    } catch (const std::exception& e) {
      plot_error(p, e.what());
    }
  }
  const auto t_gnuplot = std::chrono::steady_clock::now();
  std::vector<std::string> plot_errors = plot::render_all(figures);
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    if (plot_errors[i].empty()) plot_files.push_back(drawn[i]->name + ".png");
    else plot_error(*drawn[i], plot_errors[i]);
  }

  const auto t_end = std::chrono::steady_clock::now();
  auto seconds = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  // Summaries.
  write_summary_csv(out / "summary.csv", x, runs);
  const std::string table = summary_table(x, runs);
  {
    std::ofstream md(out / "summary.md");
    md << "# " << x.name << "\n\n";
    if (!x.description.empty()) md << x.description << "\n\n";
    md << "Experiment `" << o.file << "`, graph `" << x.graph << "`; " << runs.size() << " runs, recorded in `runs/<run>/`";
    if (!o.sets.empty()) md << "; every run with " << list_or_none(o.sets);
    md << ".\n\n" << table << "\n## Runs\n\n";
    for (const auto& r : runs) {
      std::vector<std::string> variants = x.variants, sets = x.sets;
      variants.insert(variants.end(), r.spec->variants.begin(), r.spec->variants.end());
      sets.insert(sets.end(), r.spec->sets.begin(), r.spec->sets.end());
      md << "- **" << r.spec->name << "**";
      if (!r.spec->description.empty()) md << ": " << r.spec->description;
      md << " (variants " << list_or_none(variants) << "; sets " << list_or_none(sets) << ")";
      if (r.status == RunStatus::failed)
        md << " — **failed** (exit " << r.exit_code << "): `" << md_cell(r.why) << "` (see `runs/" << r.spec->name
           << "/servoflow.log`)";
      else if (r.status != RunStatus::ok)
        md << " — " << status_name(r.status);
      md << "\n";
    }
    if (!x.metrics.empty()) {
      md << "\n## Metrics\n\n";
      for (const auto& m : x.metrics) md << "- **" << m.name << "**: " << describe_metric(m) << "\n";
    }
    if (!plot_files.empty()) {
      md << "\n## Plots\n\n";
      for (const auto& f : plot_files) md << "![" << fs::path(f).stem().string() << "](" << f << ")\n\n";
    }
  }

  progress.finish();
  std::fputs(table.c_str(), stdout);
  std::size_t failed = 0;
  for (const auto& r : runs) {
    if (r.status == RunStatus::failed) {
      ++failed;
      std::fprintf(stderr, "run '%s' failed (exit %d): %s\n  log: %s\n", r.spec->name.c_str(), r.exit_code, r.why.c_str(),
                   (r.dir / "servoflow.log").c_str());
    }
  }
  for (const auto& m : messages) std::fprintf(stderr, "%s\n", m.c_str());
  std::fprintf(stderr,
               "experiment %s: %zu runs (%zu failed) in %.2f s wall with %d jobs, metrics and plot data %.2f s, gnuplot "
               "%.2f s; wrote %s/summary.csv, summary.md, %zu plots\n",
               x.name.c_str(), runs.size(), failed, wall, jobs, seconds(t_metrics, t_gnuplot), seconds(t_gnuplot, t_end),
               o.out_dir.c_str(), plot_files.size());
  if (interrupted) {
    std::fprintf(stderr, "interrupted: the summary covers the runs that completed\n");
    return kExitError;
  }
  if (errors) return kExitError;
  if (failed > 0 && !o.keep_going) return kExitError;
  return kExitOk;
}

}  // namespace servoflow
