#include "experiment_runs.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

namespace fs = std::filesystem;

namespace servoflow::experiment {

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

namespace {

std::string shortest(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool parse_number(const std::string& s, double& v) {
  if (s == ".nan") return (v = std::nan("")), true;
  if (s == ".inf" || s == "-.inf") return (v = s[0] == '-' ? -INFINITY : INFINITY), true;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// A recording plot draws this run (by its own name, its case's, or all runs).
bool plotted(const ExperimentSpec& x, const PlannedRun& run) {
  for (const auto& p : x.plots) {
    if (p.kind == PlotKind::box || p.kind == PlotKind::scatter) continue;
    if (p.runs.empty()) return true;
    for (const auto& r : p.runs)
      if (r == run.name || r == x.runs[run.run].name) return true;
  }
  return false;
}

void remove_recordings(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".csv" || e.path().extension() == ".mcap") fs::remove(e.path(), ec);
}

void write_result(const fs::path& dir, const ExperimentSpec& x, const PlannedRun& run, const RunResult& r) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "run" << YAML::Value << run.name;
  e << YAML::Key << "status" << YAML::Value << status_name(r.status);
  e << YAML::Key << "exit_code" << YAML::Value << r.exit_code;
  e << YAML::Key << "message" << YAML::Value << r.message;
  e << YAML::Key << "variants" << YAML::Value << YAML::Flow << run.variants;
  e << YAML::Key << "sets" << YAML::Value << YAML::Flow << run.sets;
  e << YAML::Key << "metrics" << YAML::Value << YAML::BeginMap;
  for (std::size_t i = 0; i < r.metrics.size() && i < x.metrics.size(); ++i) {
    e << YAML::Key << x.metrics[i].name << YAML::Value;
    if (r.metrics[i].ok) e << shortest(r.metrics[i].value);
    else e << YAML::Null;
  }
  e << YAML::EndMap;
  bool any_error = false;
  for (const auto& m : r.metrics) any_error = any_error || !m.ok;
  if (any_error) {
    e << YAML::Key << "metric_errors" << YAML::Value << YAML::BeginMap;
    for (std::size_t i = 0; i < r.metrics.size() && i < x.metrics.size(); ++i)
      if (!r.metrics[i].ok) e << YAML::Key << x.metrics[i].name << YAML::Value << r.metrics[i].error;
    e << YAML::EndMap;
  }
  e << YAML::EndMap;
  const fs::path tmp = dir / "result.yaml.tmp";
  {
    std::ofstream f(tmp);
    f << e.c_str() << "\n";
  }
  fs::rename(tmp, dir / "result.yaml");  // complete or absent, also when the task is killed
}

}  // namespace

fs::path run_dir(const fs::path& out, const PlannedRun& run) { return out / "runs" / run.name; }

std::vector<std::string> needed_topics(const ExperimentSpec& x) {
  if (x.recordings == KeepRecordings::all) return {};
  std::set<std::string> t;
  for (const auto& m : x.metrics) {
    t.insert(m.topic);
    if (!m.reference.empty()) t.insert(m.reference);
  }
  for (const auto& p : x.plots) {
    if (!p.topic.empty()) t.insert(p.topic);
    if (!p.reference.empty()) t.insert(p.reference);
  }
  return {t.begin(), t.end()};
}

std::vector<std::string> run_arguments(const ExperimentSpec& x, const PlannedRun& run, const fs::path& dir,
                                       const RunSettings& s) {
  std::vector<std::string> args{"run", x.graph};
  for (const auto& v : run.variants) args.insert(args.end(), {"--variant", v});
  for (const auto& v : run.sets) args.insert(args.end(), {"--set", v});
  args.insert(args.end(), {"--record", dir.string()});
  for (const auto& t : s.record_topics) args.insert(args.end(), {"--record-topic", t});
  if (s.dds) args.insert(args.end(), {"--domain", std::to_string(s.domain)});
  args.push_back("--no-progress");
  return args;
}

std::string shell_command(const std::vector<std::string>& args) {
  std::string out = "servoflow";
  for (const auto& a : args) {
    const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
                                         std::string::npos;
    if (plain) {
      out += " " + a;
      continue;
    }
    out += " '";
    for (char c : a) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += "'";
  }
  return out;
}

std::string study_yaml(const ExperimentSpec& x, const PlannedRun& run) {
  if (!x.study.active()) return "";
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "study" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "case" << YAML::Value << x.runs[run.run].name;
  if (run.point >= 0) e << YAML::Key << "point" << YAML::Value << run.point;
  if (run.sample >= 0) {
    e << YAML::Key << "sample" << YAML::Value << run.sample;
    e << YAML::Key << "seed" << YAML::Value << x.study.seed;
  }
  e << YAML::Key << "values" << YAML::Value << YAML::BeginMap;
  for (const auto& [k, v] : run.values) e << YAML::Key << k << YAML::Value << YAML::Load(v);
  e << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    last = line;
    if (line.find("error") != std::string::npos) last_error = line;
  }
  return last_error.empty() ? last : last_error;
}

RunResult finish_run(const ExperimentSpec& x, const PlannedRun& run, const fs::path& dir, int exit_code,
                     const std::string& message, const RunSettings& s) {
  RunResult r;
  r.exit_code = exit_code;
  if (exit_code == 0) {
    r.status = RunStatus::ok;
    r.message = message;
    r.metrics = evaluate_metrics(x, dir.string());
  } else {
    r.status = RunStatus::failed;
    r.message = last_error_line(dir / "servoflow.log");
  }
  write_result(dir, x, run, r);
  const bool keep = s.keep == KeepRecordings::all || (s.keep == KeepRecordings::failed && r.status != RunStatus::ok) ||
                    plotted(x, run);
  if (!keep) remove_recordings(dir);
  return r;
}

RunResult run_in_session(RunSession& session, const ExperimentSpec& x, const PlannedRun& run, const fs::path& out,
                         const RunSettings& s) {
  const fs::path dir = run_dir(out, run);
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir, ec);
  RunOptions o;
  o.graph_file = x.graph;
  o.variants = run.variants;
  o.sets = run.sets;
  o.record_dir = dir.string();
  o.record_topics = s.record_topics;
  o.progress = false;
  o.dds = s.dds;
  o.domain = s.dds ? s.domain : -1;
  o.command_line = shell_command(run_arguments(x, run, dir, s));
  o.run_yaml_extra = study_yaml(x, run);

  // The run's output (the runtime's log on stderr) goes to its servoflow.log, as a child's would.
  std::fflush(stdout);
  std::fflush(stderr);
  const int log = open((dir / "servoflow.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int saved_out = dup(STDOUT_FILENO), saved_err = dup(STDERR_FILENO);
  if (log >= 0) {
    const std::string head = "# " + o.command_line + "\n";
    (void)!write(log, head.data(), head.size());
    dup2(log, STDOUT_FILENO);
    dup2(log, STDERR_FILENO);
    close(log);
  }
  RunReport rep = session.run(o);
  if (rep.exit_code != kExitOk && rep.wall_s == 0) std::fprintf(stderr, "%s\n", rep.message.c_str());
  else std::fprintf(stderr, "run: %s; %.3f s simulated in %.3f s wall\n", rep.message.c_str(), rep.simulated_s, rep.wall_s);
  std::fflush(stdout);
  std::fflush(stderr);
  dup2(saved_out, STDOUT_FILENO);
  dup2(saved_err, STDERR_FILENO);
  close(saved_out);
  close(saved_err);
  if (rep.interrupted) {
    RunResult r;
    r.status = RunStatus::interrupted;
    r.message = rep.message;
    return r;  // no result.yaml: a resumed study makes it again
  }
  return finish_run(x, run, dir, rep.exit_code, rep.message, s);
}

bool read_result(const fs::path& dir, const ExperimentSpec& x, const PlannedRun& run, RunResult& r, std::string& why) {
  YAML::Node n;
  try {
    n = YAML::LoadFile((dir / "result.yaml").string());
  } catch (const YAML::Exception&) {
    why = "no result";
    return false;
  }
  if (!n.IsMap() || n["run"].as<std::string>("") != run.name) return (why = "result.yaml of another run"), false;
  if (n["variants"].as<std::vector<std::string>>(std::vector<std::string>{"?"}) != run.variants ||
      n["sets"].as<std::vector<std::string>>(std::vector<std::string>{"?"}) != run.sets)
    return (why = "made with other variants or sets than the experiment now gives it"), false;
  const std::string status = n["status"].as<std::string>("");
  r.status = status == "ok" ? RunStatus::ok : RunStatus::failed;
  r.exit_code = n["exit_code"].as<int>(1);
  r.message = n["message"].as<std::string>("");
  r.metrics.clear();
  if (r.status != RunStatus::ok) return true;
  for (const auto& m : x.metrics) {
    MetricValue v;
    const YAML::Node value = n["metrics"][m.name];
    if (!value) return (why = "no value of metric '" + m.name + "' (added since?)"), false;
    v.ok = value.IsScalar() && parse_number(value.Scalar(), v.value);
    if (!v.ok) v.error = n["metric_errors"][m.name].as<std::string>("metric '" + m.name + "' could not be computed");
    r.metrics.push_back(v);
  }
  return true;
}

}  // namespace servoflow::experiment
