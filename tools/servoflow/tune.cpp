// servoflow tune; see tune.hpp.

#include "tune.hpp"
#include "temp_dir.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "control/ziegler_nichols.hpp"
#include "plot.hpp"
#include "servoflow/recording.hpp"
#include "servoflow/runner.hpp"

namespace fs = std::filesystem;

namespace servoflow {
namespace {

using control::ZnController;
using control::ZnGains;

constexpr double kPi = 3.14159265358979323846;

std::string num(double x, int digits = 4) {
  if (!std::isfinite(x)) return "-";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What tune needs to know about the loop node, for either PID block.
struct Loop {
  std::string node;
  std::string plugin;
  bool dual = false;             // control.dual_pid
  std::string reference_port;    // reference | drum_reference
  std::string reference_topic, measured_topic, feedforward_topic, command_topic;
  std::string field;             // position | velocity
  int channels = 1;
  double kp = 1.0;
  double out_min = -INFINITY, out_max = INFINITY;
  std::string in_unit, out_unit;  // of the signals (measured port, command port)
  // Gains are measured in out_unit per in_unit; the block reads them in its own units:
  // gain_block = gain_signal * gain_scale (dual_pid: percent x 100, per deg x pi/180).
  double gain_scale = 1.0;
  std::string gain_out, gain_in;  // unit names of the block's gains
  double period_s = 0;
};

std::string param_text(const NodeInfo& n, const std::string& key, const std::string& fallback = "") {
  const ParamInfo* p = n.param(key);
  return p ? p->value : fallback;
}
double param_number(const NodeInfo& n, const std::string& key, double fallback) {
  const ParamInfo* p = n.param(key);
  if (!p) return fallback;
  try {
    return std::stod(p->value);
  } catch (...) {
    return fallback;
  }
}

// "1" (a duty fraction) reads badly after a number.
std::string shown(const std::string& unit) { return unit == "1" ? "fraction" : unit; }

bool is_pid_plugin(const std::string& plugin) { return plugin == "control.pid" || plugin == "control.dual_pid"; }

Loop find_loop(const GraphInfo& g, const std::string& spec, int channel) {
  std::string name = spec, sub;
  if (!g.node(name)) {
    const auto dot = spec.rfind('.');
    if (dot != std::string::npos) {
      name = spec.substr(0, dot);
      sub = spec.substr(dot + 1);
    }
  }
  const NodeInfo* n = g.node(name);
  std::string pids, all;
  for (const auto& x : g.nodes) {
    all += (all.empty() ? "" : ", ") + x.name;
    if (is_pid_plugin(x.plugin)) pids += (pids.empty() ? "" : ", ") + x.name + " (" + x.plugin + ")";
  }
  if (pids.empty()) pids = "none";
  if (!n)
    throw UsageError("--loop " + spec + ": graph '" + g.name + "' has no node '" + name + "'; its PID nodes: " + pids +
                     " (all nodes: " + all + ")");
  if (!is_pid_plugin(n->plugin))
    throw UsageError("--loop " + spec + ": node '" + name + "' runs " + n->plugin +
                     ", not a PID (control.pid or control.dual_pid); the PID nodes: " + pids);
  Loop l;
  l.node = name;
  l.plugin = n->plugin;
  l.dual = n->plugin == "control.dual_pid";
  if (!sub.empty() && !(l.dual && sub == "speed"))
    throw UsageError("--loop " + spec + ": '" + sub + "' is not a loop of " + n->plugin + "; use --loop " + name +
                     (l.dual ? " or --loop " + name + ".speed (Eq. 18's speed loop; the torque loop is not tuned)" : ""));
  l.reference_port = l.dual ? "drum_reference" : "reference";
  const PortInfo* ref = n->input(l.reference_port);
  const PortInfo* meas = n->input("measured");
  const PortInfo* ff = n->input("feedforward");
  const PortInfo* cmd = n->output("command");
  if (!ref || ref->topic.empty() || !meas || meas->topic.empty() || !cmd || cmd->topic.empty())
    throw UsageError("--loop " + spec + ": node '" + name + "' must have its " + l.reference_port +
                     ", measured and command ports connected to topics");
  l.reference_topic = ref->topic;
  l.measured_topic = meas->topic;
  l.feedforward_topic = ff ? ff->topic : "";
  l.command_topic = cmd->topic;
  l.channels = cmd->size;
  if (channel < 0 || channel >= l.channels)
    throw UsageError("--channel " + std::to_string(channel) + ": node '" + name + "' has channels 0.." +
                     std::to_string(l.channels - 1));
  l.field = l.dual ? "position" : param_text(*n, "controlled", "position");
  l.kp = param_number(*n, "kp", 1.0);
  l.out_min = param_number(*n, "output_min", -INFINITY);
  l.out_max = param_number(*n, "output_max", INFINITY);
  l.in_unit = meas->unit;
  l.out_unit = cmd->unit;
  l.period_s = n->period_s;
  if (l.dual) {
    const bool percent = param_text(*n, "pid_units.pwm") == "percent";
    const bool deg = param_text(*n, "pid_units.angle") == "deg";
    l.gain_scale = (percent ? 100.0 : 1.0) * (deg ? kPi / 180.0 : 1.0);
    l.gain_out = percent ? "%" : "fraction";
    l.gain_in = deg ? "deg" : "rad";
  } else {
    l.gain_out = shown(l.out_unit);
    l.gain_in = l.in_unit;
  }
  return l;
}

// --- running the graph -------------------------------------------------------------------------

struct RunResult {
  RunReport report;
  std::vector<double> t;       // s, at the reference's samples (error) or the measured's (output)
  std::vector<double> error;   // reference - measured, the channel's field
  std::vector<double> output_t, output;  // the measured field at its own samples
  std::vector<double> command_t, command;  // the loop node's command, the channel
  bool diverged = false;
  std::string note;
};

class Runner {
 public:
  Runner(const TuneOptions& o, const Loop& loop) : o_(o), loop_(loop) {
    if (!o.out_dir.empty()) {
      keep_ = true;
      root_ = fs::path(o.out_dir) / "runs";
    } else {
      root_ = tools::make_temp_dir("servoflow_tune_");  // the runs' recordings, removed at the end
    }
    fs::create_directories(root_);
  }
  ~Runner() {
    std::error_code ec;
    if (!keep_) fs::remove_all(root_, ec);
  }
  fs::path dir(const std::string& name) const { return root_ / name; }

  // Runs the graph with these overrides; the loop node's own --set overrides are dropped when the
  // node is replaced (they name the PID's parameters).
  RunResult run(const std::string& name, const std::vector<std::string>& sets, const std::vector<std::string>& overlays,
                double duration, bool replaced) {
    RunOptions r;
    r.graph_file = o_.graph;
    r.variants = o_.variants;
    for (const auto& s : o_.sets)
      if (!(replaced && s.rfind(loop_.node + ".", 0) == 0)) r.sets.push_back(s);
    r.sets.insert(r.sets.end(), sets.begin(), sets.end());
    r.overlays = overlays;
    r.mode = "lockstep";
    r.duration_s = duration;
    r.domain = o_.domain;
    r.progress = false;
    const fs::path d = dir(name);
    std::error_code ec;
    fs::remove_all(d, ec);
    r.record_dir = d.string();
    r.record_topics = {loop_.reference_topic, loop_.measured_topic, loop_.command_topic};
    r.command_line = "servoflow tune (run " + name + ")";
    RunResult out;
    const auto level = spdlog::get_level();
    // The runs' own log lines (one per run, and every fault) would bury the result; a fault is
    // reported in the trial's note. --log-level debug keeps them.
    if (level != spdlog::level::debug && level != spdlog::level::trace) spdlog::set_level(spdlog::level::off);
    out.report = run_graph(r);
    spdlog::set_level(level);
    if (out.report.exit_code != kExitOk) {
      if (out.report.wall_s == 0) throw std::runtime_error(out.report.message);  // the graph did not build
      out.diverged = true;
      out.note = out.report.message;
    }
    const std::string ch = "." + std::to_string(o_.channel);
    const std::string f = loop_.field + ch;
    try {
      const TopicRecording meas = read_topic(d.string(), loop_.measured_topic);
      const TopicRecording ref = read_topic(d.string(), loop_.reference_topic);
      const ErrorSeries e = tracking_error(meas, f, ref, f);
      for (std::size_t i = 0; i < e.t_ns.size(); ++i) {
        out.t.push_back(static_cast<double>(e.t_ns[i]) * 1e-9);
        out.error.push_back(e.error[i]);
      }
      const TopicRecording cmd = read_topic(d.string(), loop_.command_topic);
      const auto& c = cmd.column("value" + ch);
      for (std::size_t i = 0; i < cmd.rows(); ++i) {
        out.command_t.push_back(static_cast<double>(cmd.t_ns[i]) * 1e-9);
        out.command.push_back(c[i]);
      }
      // The measured field at its own samples (the reaction curve).
      const auto& m = meas.column(f);
      for (std::size_t i = 0; i < meas.rows(); ++i) {
        out.output_t.push_back(static_cast<double>(meas.t_ns[i]) * 1e-9);
        out.output.push_back(m[i]);
      }
    } catch (const RecordingError& e) {
      if (!out.diverged) throw;
    }
    for (double v : out.error)
      if (!std::isfinite(v)) {
        out.diverged = true;
        out.note = "non-finite error";
        out.error.clear();
        out.t.clear();
        break;
      }
    return out;
  }

 private:
  const TuneOptions& o_;
  const Loop& loop_;
  fs::path root_;
  bool keep_ = false;
};

// --- the three experiments ---------------------------------------------------------------------

struct MethodResult {
  std::string name;                 // ultimate | relay | reaction
  std::string title;                // for the table
  bool ran = false, ok = false;
  std::string error;
  std::string detail;               // what was measured, one or two lines
  double ku = NAN, pu = NAN;        // signal units (command unit per measured unit), s
  std::optional<control::ReactionCurve> curve;
  double wall_s = 0;
  ZnGains gains[3];                 // P, PI, PID in signal units
  plot::Figure figure;
  std::string figure_file;
};

std::string yaml_text(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string exact(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

double larger_limit(const Loop& l) {
  double m = 0;
  if (std::isfinite(l.out_min)) m = std::max(m, std::abs(l.out_min));
  if (std::isfinite(l.out_max)) m = std::max(m, std::abs(l.out_max));
  return m > 0 ? m : 1.0;
}

// Smallest non-zero change of a recorded signal: the encoder's quantum, when there is one.
double quantum(const std::vector<double>& y) {
  double q = INFINITY;
  for (std::size_t i = 1; i < y.size(); ++i) {
    const double d = std::abs(y[i] - y[i - 1]);
    if (d > 1e-12 * (1.0 + std::abs(y[i]))) q = std::min(q, d);
  }
  return std::isfinite(q) ? q : 0.0;
}

class Progress {
 public:
  explicit Progress(bool on) : on_(on), start_(std::chrono::steady_clock::now()) {}
  void show(const std::string& text) {
    if (!on_) return;
    std::fprintf(stderr, "\r\033[Ktune: %s (%.1f s)", text.c_str(), elapsed());
    std::fflush(stderr);
  }
  void finish() {
    if (on_) std::fputs("\r\033[K", stderr);
  }
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

 private:
  bool on_;
  std::chrono::steady_clock::time_point start_;
};

void fill_gains(MethodResult& m) {
  const ZnController types[3] = {ZnController::kP, ZnController::kPI, ZnController::kPID};
  for (int i = 0; i < 3; ++i)
    m.gains[i] = m.curve ? control::zn_reaction_gains(m.curve->reaction_rate, m.curve->lag, types[i])
                         : control::zn_ultimate_gains(m.ku, m.pu, types[i]);
}

MethodResult ultimate_method(Runner& runner, const Loop& l, const TuneOptions& o, double duration, Progress& progress) {
  MethodResult m;
  m.name = "ultimate";
  m.title = "ultimate";
  m.ran = true;
  control::UltimateSearchOptions so;
  so.initial_kp = o.kp_start > 0 ? o.kp_start : (l.kp > 0 ? l.kp : 1.0);
  so.kp_min = o.kp_min > 0 ? o.kp_min : so.initial_kp / 1000.0;
  so.kp_max = o.kp_max > 0 ? o.kp_max : so.initial_kp * 1000.0;
  if (!(so.kp_min < so.kp_max) || so.initial_kp < so.kp_min || so.initial_kp > so.kp_max)
    throw UsageError("the kp range needs --kp-min < --kp-start < --kp-max (got " + num(so.kp_min) + ", " +
                     num(so.initial_kp) + ", " + num(so.kp_max) + ")");
  so.tolerance = o.tolerance;
  so.max_trials = o.max_runs;
  std::vector<std::pair<double, RunResult>> runs;
  int index = 0;
  const auto search = control::find_ultimate_gain(
      [&](double kp) {
        ++index;
        progress.show("ultimate sensitivity, run " + std::to_string(index) + ": kp = " + num(kp));
        std::vector<std::string> sets = {l.node + ".kp=" + exact(kp), l.node + ".ki=0", l.node + ".kd=0"};
        if (l.dual)
          for (const char* k : {"torque.kp", "torque.ki", "torque.kd"}) sets.push_back(l.node + "." + k + "=0");
        char name[32];
        std::snprintf(name, sizeof name, "ultimate_%02d", index);
        RunResult rr = runner.run(name, sets, {}, duration, false);
        control::LoopTrial t;
        t.diverged = rr.diverged;
        t.note = rr.note;
        if (rr.t.size() >= 3) {
          control::OscillationOptions oo;
          oo.from = o.from_s;
          const double q = quantum(rr.output);
          oo.min_band = 3.0 * q;
          oo.min_amplitude = o.min_amplitude >= 0 ? o.min_amplitude : 5.0 * q;
          t.oscillation = control::analyze_oscillation(rr.t, rr.error, oo);
        }
        runs.emplace_back(kp, std::move(rr));
        return t;
      },
      so);
  std::string trials;
  for (const auto& t : search.trials) {
    trials += "  kp " + num(t.kp, 6) + ": ";
    if (t.diverged) trials += "diverged (" + t.note + ")";
    else trials += "decay ratio " + num(t.oscillation.decay_ratio, 3) + ", " + std::to_string(t.oscillation.cycles) +
                   " cycles, period " + num(t.oscillation.period) + " s";
    trials += t.unstable() ? "  -> unstable\n" : "  -> stable\n";
  }
  m.detail = "kp search (P only: ki = kd = 0" + std::string(l.dual ? ", torque loop off" : "") + "), " +
             std::to_string(search.trials.size()) + " runs of " + num(duration) + " s:\n" + trials;
  if (!search.found) {
    m.error = search.message;
    return m;
  }
  m.ku = search.ku / l.gain_scale;  // the search set kp in the block's units
  m.pu = search.pu;
  m.ok = true;
  m.detail += "  Ku between " + num(search.kp_stable, 6) + " and " + num(search.kp_unstable, 6) + " (" + l.gain_out +
              "/" + l.gain_in + ")";
  if (!search.message.empty()) m.detail += "; " + search.message;
  fill_gains(m);
  // The two ends of the bracket, for the plot.
  m.figure.title = "ultimate sensitivity: error of " + l.node + " channel " + std::to_string(o.channel) +
                   " at the bracket's ends (Ku = " + num(search.ku) + ", Pu = " + num(m.pu) + " s)";
  m.figure.xlabel = "t [s]";
  m.figure.ylabel = plot::axis_label("reference - measured " + l.field, l.in_unit);
  for (const auto& [kp, rr] : runs) {
    if (kp != search.kp_stable && kp != search.kp_unstable) continue;
    plot::Series s;
    s.label = "kp = " + num(kp, 6) + (kp == search.kp_stable ? " (decays)" : " (grows)");
    s.x = rr.t;
    s.y = rr.error;
    m.figure.series.push_back(std::move(s));
  }
  m.figure_file = "ultimate.png";
  return m;
}

MethodResult relay_method(Runner& runner, const Loop& l, const TuneOptions& o, double duration, Progress& progress) {
  MethodResult m;
  m.name = "relay";
  m.title = "relay";
  m.ran = true;
  const double d = o.relay_amplitude > 0 ? o.relay_amplitude : 0.1 * larger_limit(l);
  const int relay_channel = o.relay_all ? -1 : o.channel;
  std::string params = "{channels: " + std::to_string(l.channels) + ", channel: " + std::to_string(relay_channel) +
                       ", amplitude: " + exact(d) +
                       ", hysteresis: " + exact(o.relay_hysteresis) + ", controlled: " + l.field +
                       ", input_unit: " + yaml_text(l.in_unit) + ", output_unit: " + yaml_text(l.out_unit);
  if (std::isfinite(l.out_min)) params += ", output_min: " + exact(l.out_min);
  if (std::isfinite(l.out_max)) params += ", output_max: " + exact(l.out_max);
  params += "}";
  std::string inputs = "reference: " + yaml_text(l.reference_topic) + ", measured: " + yaml_text(l.measured_topic);
  if (!l.feedforward_topic.empty()) inputs += ", feedforward: " + yaml_text(l.feedforward_topic);
  if (l.dual) inputs += ", drum_reference: null, tension_reference: null";
  const std::string overlay =
      "{nodes: {" + l.node + ": {plugin: control.relay, params: " + params + ", inputs: {" + inputs + "}}}}";
  progress.show("relay experiment");
  RunResult rr = runner.run("relay", {}, {overlay}, duration, true);
  control::OscillationOptions oo;
  oo.from = o.from_s;
  oo.skip = 4;
  oo.min_band = std::max(3.0 * quantum(rr.output), 0.5 * o.relay_hysteresis);
  const auto a = rr.t.size() >= 3 ? control::analyze_oscillation(rr.t, rr.error, oo) : control::OscillationAnalysis{};
  m.detail = (o.relay_all ? std::string("relay on every channel") : "relay on channel " + std::to_string(o.channel) + " (the others: feedforward only)") + ", d = " + num(d) + " " + shown(l.out_unit) + ", hysteresis " + num(o.relay_hysteresis) + " " + l.in_unit +
             (l.feedforward_topic.empty() ? "" : ", on top of the feedforward") + ", one run of " + num(duration) +
             " s: " + std::to_string(a.cycles) + " cycles, error amplitude " + num(a.amplitude) + " " + l.in_unit +
             " (fundamental " + num(a.fundamental_amplitude) + "), period " + num(a.period) + " s, amplitude ratio " +
             num(a.decay_ratio, 3) + " per period";
  if (rr.diverged) m.detail += "; the run stopped early: " + rr.note;
  if (!a.oscillating() || !(a.fundamental_amplitude > 0)) {
    m.error = "the relay (d = " + num(d) + " " + shown(l.out_unit) + ") did not make channel " + std::to_string(o.channel) +
              " oscillate (" + std::to_string(a.cycles) +
              " cycles): raise --relay-amplitude (a dead band larger than d holds the motor) or lengthen the run";
    return m;
  }
  if (rr.diverged) {
    m.error = "the relay run stopped early (" + rr.note + "): lower --relay-amplitude";
    return m;
  }
  if (a.cycles < 3 || !(a.decay_ratio >= 0.8 && a.decay_ratio <= 1.25)) {
    m.error = "the relay oscillation did not settle into a limit cycle (" + std::to_string(a.cycles) +
              " cycles, amplitude ratio " + num(a.decay_ratio, 3) +
              " per period): change --relay-amplitude or --relay-hysteresis, or lengthen the run";
    return m;
  }
  m.ku = control::relay_ultimate_gain(d, a.fundamental_amplitude);
  m.pu = a.period;
  m.ok = true;
  fill_gains(m);
  m.figure.title = "relay experiment: " + l.node + " channel " + std::to_string(o.channel) + " (Ku = " +
                   num(m.ku * l.gain_scale) + ", Pu = " + num(m.pu) + " s)";
  m.figure.xlabel = "t [s]";
  m.figure.ylabel = plot::axis_label("reference - measured " + l.field, l.in_unit);
  plot::Series s;
  s.label = "error";
  s.x = rr.t;
  s.y = rr.error;
  m.figure.series.push_back(std::move(s));
  m.figure_file = "relay.png";
  return m;
}

MethodResult reaction_method(Runner& runner, const Loop& l, const TuneOptions& o, double duration, Progress& progress) {
  MethodResult m;
  m.name = "reaction";
  m.title = "reaction";
  m.ran = true;
  const double du = o.step > 0 ? o.step : 0.2 * larger_limit(l);
  // The replaced node only acts at its own ticks: the step starts at the first tick at or after
  // the time asked for (else L would include the wait for that tick).
  const double ts_asked = o.step_time >= 0 ? o.step_time : 0.1 * duration;
  const double ts = l.period_s > 0 ? std::ceil(ts_asked / l.period_s - 1e-9) * l.period_s : ts_asked;
  const std::string overlay = "{nodes: {" + l.node + ": {plugin: control.constant, params: {channels: " +
                              std::to_string(l.channels) + ", channel: " + std::to_string(o.channel) +
                              ", value: " + exact(du) + ", start_time: " + exact(ts) + ", unit: " +
                              yaml_text(l.out_unit) + "}, inputs: null}}}";
  progress.show("reaction curve (loop opened)");
  RunResult rr = runner.run("reaction", {}, {overlay}, duration, true);
  m.detail = "loop opened: " + l.node + " replaced by a step of " + num(du) + " " + shown(l.out_unit) + " on channel " +
             std::to_string(o.channel) + " at t = " + num(ts) + " s (other channels 0), one run of " + num(duration) +
             " s";
  if (rr.diverged) m.detail += "; the run stopped early (" + rr.note + "), the recording up to there is fitted";
  try {
    m.curve = control::fit_reaction_curve(rr.output_t, rr.output, ts, du);
  } catch (const std::exception& e) {
    m.error = std::string("reaction curve: ") + e.what();
    return m;
  }
  const auto& c = *m.curve;
  m.detail += "\n  tangent at t = " + num(c.t_inflection) + " s: slope " + num(c.slope) + " " + l.in_unit +
              "/s, R = " + num(c.reaction_rate) + " " + l.in_unit + "/s per " + shown(l.out_unit) + ", L = " + num(c.lag) +
              " s; " +
              (c.settled ? "settled: K = " + num(c.gain) + " " + l.in_unit + "/" + shown(l.out_unit) + ", T = " +
                               num(c.time_constant) + " s"
                         : "integrating (no final value: K, T undefined; the rule uses R and L)");
  try {
    m.ok = true;
    fill_gains(m);
  } catch (const std::exception& e) {
    m.ok = false;
    m.error = std::string("reaction curve: ") + e.what();
    return m;
  }
  m.figure.title = "reaction curve: " + l.measured_topic + " " + l.field + "." + std::to_string(o.channel) +
                   " after a step of " + num(du) + " " + shown(l.out_unit) + " (R = " + num(c.reaction_rate) + ", L = " +
                   num(c.lag) + " s)";
  m.figure.xlabel = "t [s]";
  m.figure.ylabel = plot::axis_label("measured " + l.field, l.in_unit);
  plot::Series s;
  s.label = "measured";
  s.x = rr.output_t;
  s.y = rr.output;
  m.figure.series.push_back(s);
  plot::Series tan;
  tan.label = "tangent at the steepest slope";
  tan.dashed = true;
  const double t0 = ts + c.lag;
  const double t1 = rr.output_t.empty() ? t0 : rr.output_t.back();
  tan.x = {t0, t1};
  tan.y = {c.baseline, c.baseline + c.slope * (t1 - t0)};
  m.figure.series.push_back(std::move(tan));
  m.figure_file = "reaction.png";
  return m;
}

// --- the report --------------------------------------------------------------------------------

std::string report(const Loop& l, const TuneOptions& o, const GraphInfo& g, const std::vector<MethodResult>& ms) {
  std::ostringstream s;
  s << "servoflow tune: graph '" << g.name << "' (" << o.graph << "), loop " << l.node << " (" << l.plugin;
  if (l.dual) s << ": Eq. 18's speed loop, P and I on the drum angle, D on the drum speed";
  else s << ", error on " << l.field;
  s << "), channel " << o.channel << ", control period " << num(l.period_s * 1e3) << " ms\n";
  if (!o.variants.empty()) {
    s << "variants:";
    for (const auto& v : o.variants) s << " " << v;
    s << "\n";
  }
  for (const auto& m : ms) {
    s << "\n" << m.title << " (" << num(m.wall_s, 3) << " s wall): " << m.detail << "\n";
    if (!m.ok) s << "  FAILED: " << m.error << "\n";
    else if (!m.curve)
      s << "  Ku = " << num(m.ku * l.gain_scale) << " " << l.gain_out << "/" << l.gain_in << ", Pu = " << num(m.pu)
        << " s\n";
  }
  const std::string u_kp = l.gain_out + "/" + l.gain_in;
  const std::string u_ki = l.gain_out + "/(" + l.gain_in + "*s)";
  const std::string u_kd = l.gain_out + "*s/" + l.gain_in;
  s << "\nZiegler-Nichols gains in " << l.node << "'s units:\n";
  char line[256];
  std::snprintf(line, sizeof line, "  %-24s", "");
  s << line;
  for (const auto& m : ms) {
    std::snprintf(line, sizeof line, " %14s", m.title.substr(0, 14).c_str());
    s << line;
  }
  if (l.dual) s << "   | paper Table 4: ultimate  transient  final";
  s << "\n";
  struct Row {
    const char* label;
    int type;
    int gain;  // 0 kp, 1 ki, 2 kd
    std::string unit;
    double paper[3];
  };
  const Row rows[] = {{"PID kp", 2, 0, u_kp, {0.035, 0.03, 0.035}},  {"PID ki", 2, 1, u_ki, {0.02, 0.025, 0.02}},
                      {"PID kd", 2, 2, u_kd, {0.004, 0.006, 0.004}}, {"PI kp", 1, 0, u_kp, {NAN, NAN, NAN}},
                      {"PI ki", 1, 1, u_ki, {NAN, NAN, NAN}},        {"P kp", 0, 0, u_kp, {NAN, NAN, NAN}}};
  for (const auto& r : rows) {
    std::snprintf(line, sizeof line, "  %-24s", (std::string(r.label) + " [" + r.unit + "]").c_str());
    s << line;
    for (const auto& m : ms) {
      const ZnGains& g = m.gains[r.type];
      const double v = r.gain == 0 ? g.kp : r.gain == 1 ? g.ki : g.kd;
      std::snprintf(line, sizeof line, " %14s", m.ok ? num(v * l.gain_scale).c_str() : "failed");
      s << line;
    }
    if (l.dual && std::isfinite(r.paper[0])) {
      std::snprintf(line, sizeof line, "   | %22s %10s %6s", num(r.paper[0]).c_str(), num(r.paper[1]).c_str(),
                    num(r.paper[2]).c_str());
      s << line;
    }
    s << "\n";
  }
  if (l.dual)
    s << "(the paper gives no units; servoflow reads Table 4 in the block's pid_units, here " << u_kp
      << ", docs/papers.md)\n";
  return s.str();
}

}  // namespace

int tune_loop(const TuneOptions& o) {
  const bool all = o.method == "all";
  const bool want_ultimate = all || o.method == "ultimate";
  const bool want_relay = all || o.method == "relay";
  const bool want_reaction = all || o.method == "reaction";
  if (!want_ultimate && !want_relay && !want_reaction) {
    std::fprintf(stderr, "tune: --method %s: valid: ultimate, relay, reaction, all\n", o.method.c_str());
    return kExitUsage;
  }
  GraphOptions go;
  go.graph_file = o.graph;
  go.variants = o.variants;
  go.sets = o.sets;
  GraphInfo g;
  Loop l;
  try {
    g = describe_graph(go);
    l = find_loop(g, o.loop, o.channel);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tune: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    std::fputs(e.what(), stderr);
    if (*e.what() && std::string(e.what()).back() != '\n') std::fputc('\n', stderr);
    return kExitError;
  }
  const double duration = o.duration_s > 0 ? o.duration_s : g.duration_s;
  const double reaction_duration = o.reaction_duration_s > 0 ? o.reaction_duration_s : duration;
  Progress progress(o.progress && isatty(STDERR_FILENO));
  std::vector<MethodResult> results;
  int rc = kExitOk;
  try {
    Runner runner(o, l);
    auto timed = [&](auto&& method, double d) {
      const double t0 = progress.elapsed();
      MethodResult m = method(runner, l, o, d, progress);
      m.wall_s = progress.elapsed() - t0;
      if (!m.ok) rc = kExitError;
      results.push_back(std::move(m));
    };
    if (want_ultimate) timed(ultimate_method, duration);
    if (want_relay) timed(relay_method, duration);
    if (want_reaction) {
      timed(reaction_method, reaction_duration);
      // The open-loop step does not see the controller's sampling; a zero-order hold adds about
      // half a period of dead time to the loop. When that matters, show the rule with L + T/2.
      const MethodResult& r = results.back();
      if (r.ok && r.curve && l.period_s > 0.2 * r.curve->lag) {
        MethodResult z = r;
        z.name = "reaction_zoh";
        z.title = "reaction+T/2";
        z.curve->lag += 0.5 * l.period_s;
        z.detail = "the reaction curve's L plus half the control period (" + num(0.5 * l.period_s) +
                   " s, the zero-order hold's delay): L = " + num(z.curve->lag) + " s";
        z.figure.series.clear();
        z.wall_s = 0;
        fill_gains(z);
        results.push_back(std::move(z));
      }
    }
  } catch (const UsageError& e) {
    progress.finish();
    std::fprintf(stderr, "tune: %s\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    progress.finish();
    std::fprintf(stderr, "tune: %s\n", e.what());
    return kExitError;
  }
  progress.finish();
  const std::string text = report(l, o, g, results);
  std::fputs(text.c_str(), stdout);
  for (const auto& m : results)
    if (!m.ok) std::fprintf(stderr, "tune: %s failed: %s\n", m.title.c_str(), m.error.c_str());
  if (!o.out_dir.empty()) {
    std::ofstream(fs::path(o.out_dir) / "tune.md") << "```\n" << text << "```\n";
    // Machine-readable: one row per method; Ku and the gains in the node's units (PID rule),
    // R in measured unit/s per command unit, L in s.
    std::ofstream csv(fs::path(o.out_dir) / "tune.csv");
    csv << "method,status,ku,pu,reaction_rate,lag,kp,ki,kd\n";
    for (const auto& m : results) {
      const ZnGains& pid = m.gains[2];
      csv << m.name << "," << (m.ok ? "ok" : "failed") << "," << exact(m.ku * l.gain_scale) << "," << exact(m.pu)
          << "," << exact(m.curve ? m.curve->reaction_rate : NAN) << "," << exact(m.curve ? m.curve->lag : NAN) << ","
          << exact(m.ok ? pid.kp * l.gain_scale : NAN) << "," << exact(m.ok ? pid.ki * l.gain_scale : NAN) << ","
          << exact(m.ok ? pid.kd * l.gain_scale : NAN) << "\n";
    }
    std::vector<std::pair<plot::Figure, std::string>> figures;
    for (const auto& m : results)
      if (m.ok && !m.figure.series.empty())
        figures.emplace_back(m.figure, (fs::path(o.out_dir) / m.figure_file).string());
    const auto errors = plot::render_all(figures);
    for (std::size_t i = 0; i < errors.size(); ++i)
      if (!errors[i].empty()) std::fprintf(stderr, "tune: plot %s: %s\n", figures[i].second.c_str(), errors[i].c_str());
    std::printf("\nwrote %s/tune.md, tune.csv, the plots and the runs' recordings (%s/runs/)\n", o.out_dir.c_str(),
                o.out_dir.c_str());
  }
  return rc;
}

}  // namespace servoflow
