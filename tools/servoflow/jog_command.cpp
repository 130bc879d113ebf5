// `servoflow jog`; see jog_command.hpp.

#include "jog_command.hpp"

#include "cli_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

namespace servoflow::tools {
namespace {

namespace fs = std::filesystem;
// A jog is a hand-held test of one motor: longer than this is a typo (1e9 was accepted once).
constexpr double kLongestJog = 600.0;

std::string default_graph() {
  const std::string local = "graphs/examples/jog.yaml";
  if (fs::exists(local)) return local;
  return SERVOFLOW_DEFAULT_JOG_GRAPH;
}

// "2s", "2 s", "500ms", "1.5" (seconds) -> seconds; false on anything else.
bool parse_seconds(const std::string& text, double& s) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str()) return false;
  std::string unit(end);
  unit.erase(std::remove(unit.begin(), unit.end(), ' '), unit.end());
  if (unit.empty() || unit == "s") s = v;
  else if (unit == "ms") s = v * 1e-3;
  else if (unit == "us") s = v * 1e-6;
  else if (unit == "min") s = v * 60;
  else return false;
  return std::isfinite(s);
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
std::string pct(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%g %%", v);
  return b;
}

bool number_of(const NodeParameters& n, const std::string& key, double& v) {
  const std::string* t = n.find(key);
  if (!t) return false;
  char* end = nullptr;
  v = std::strtod(t->c_str(), &end);
  return end != t->c_str();
}

}  // namespace

CLI::App* add_jog_command(CLI::App& app, JogOptions& o) {
  auto* c = app.add_subcommand("jog", "run one motor at a given PWM for a while, then stop (through the jog graph)");
  c->footer(
      "Runs GRAPH (default graphs/examples/jog.yaml) through the normal runner with its jog node set to\n"
      "--pwm on --channel for --for, then 0. Before anything runs, the request is checked against the graph's\n"
      "driver: a channel it does not drive, or a PWM beyond its min/max, is refused (exit 2, nothing sent);\n"
      "--clamp jogs at the limit instead. During the run the driver refuses any out-of-limit command before\n"
      "the wire, and the board's watchdog (driver.watchdog_timeout) zeroes the outputs if this process dies.\n"
      "Examples:\n"
      "  servoflow jog --channel 3 --pwm 15 --for 2s                 # dry run through driver.sim\n"
      "  servoflow board-emu --motors 6 --model drum > emu.out &     # dev=$(head -1 emu.out)\n"
      "  servoflow jog --variant hw --set board.device=$dev \\\n"
      "      --channel 3 --pwm 15 --for 2s --record out/jog");
  c->add_option("--graph,-g", o.graph, "the jog graph (default: graphs/examples/jog.yaml)")->check(CLI::ExistingFile);
  c->add_option("--variant,-V", o.variants, "apply a named variant of the graph (hw: the board)");
  c->add_option("--set,-s", o.sets, "override a parameter: node.param=value, or a definition (e.g. board.device=/dev/ttyUSB0)");
  c->add_option("--channel,-c", o.channel, "the output to drive, 0-based (channel 3 is the ICaSbot's motor 4)")->required();
  c->add_option("--pwm,-p", o.pwm_percent, "signed duty in percent of full PWM (the sign is the direction)")->required();
  c->add_option("--for,-t", o.for_text, "how long: 2s, 500ms, 1.5 (seconds)");
  c->add_option("--tail", o.tail_s, "seconds the run goes on at 0 after the jog, so the stop is recorded")
      ->check(CLI::Range(0.0, 60.0));
  c->add_flag("--clamp", o.clamp, "a PWM beyond the driver's limits jogs at the limit instead of being refused");
  c->add_option("--node", o.node, "the graph's control.constant node that makes the command");
  c->add_option("--record,-r", o.record_dir, "write one CSV per topic and run.yaml into this folder");
  c->add_option("--domain", o.domain, "DDS domain id 0..232 (default: the graph's, else 0)")->check(servoflow::tools::domain_range());
  c->add_flag("--fifo", o.fifo, "realtime: SCHED_FIFO priority 80 for the executor thread");
  c->add_flag("--no-progress", [&o](std::int64_t) { o.progress = false; }, "no progress line");
  return c;
}

RunReport run_jog(const JogOptions& o, const std::string& command_line, bool& realtime) {
  realtime = false;
  RunReport refused;
  refused.exit_code = kExitUsage;
  auto refuse = [&](const std::string& why) {
    refused.message = "jog: " + why;
    return refused;
  };
  const std::string graph = o.graph.empty() ? default_graph() : o.graph;
  double window = 0;
  if (!parse_seconds(o.for_text, window) || !(window > 0) || window > kLongestJog)
    return refuse("--for '" + o.for_text + "': expected a duration > 0 and at most 10 min, such as 2s, 500ms or 1.5 " +
                  "(seconds)");
  if (!std::isfinite(o.pwm_percent)) return refuse("--pwm must be a finite number of percent");

  GraphOptions g;
  g.graph_file = graph;
  g.variants = o.variants;
  g.sets = o.sets;
  std::vector<NodeParameters> nodes;
  try {
    nodes = graph_parameters(g);
  } catch (const std::exception& e) {
    RunReport r;
    r.exit_code = kExitError;
    r.message = e.what();
    return r;
  }
  const NodeParameters* jog = nullptr;
  std::vector<const NodeParameters*> drivers;
  std::string names;
  for (const auto& n : nodes) {
    names += (names.empty() ? "" : ", ") + n.name;
    if (n.name == o.node) jog = &n;
    if (n.role == "driver") drivers.push_back(&n);
  }
  if (!jog) return refuse(graph + " has no node '" + o.node + "' (--node); its nodes: " + names);
  if (jog->plugin != "control.constant")
    return refuse("node '" + o.node + "' of " + graph + " is a " + jog->plugin + "; jog needs a control.constant node");
  if (drivers.size() != 1)
    return refuse(graph + " has " + std::to_string(drivers.size()) + " driver nodes; jog needs exactly one");
  const NodeParameters& d = *drivers.front();
  double channels = 0, lo = 0, hi = 0;
  if (!number_of(d, "channels", channels) || !number_of(d, "min", lo) || !number_of(d, "max", hi))
    return refuse("driver '" + d.name + "' (" + d.plugin + ") has no channels/min/max parameters to check the jog against");
  const int n = static_cast<int>(channels);
  const std::string who = "driver '" + d.name + "' (" + d.plugin + ") of " + graph;
  if (o.channel < 0 || o.channel >= n)
    return refuse("--channel " + std::to_string(o.channel) + " does not exist: " + who + " drives " + std::to_string(n) +
                  " channel" + (n == 1 ? "" : "s") + ", valid 0.." + std::to_string(n - 1));
  // The driver's unit: a PWM fraction (1, the board's) or percent; a voltage driver is not a PWM jog.
  const std::string* unit = d.find("unit");
  const std::string u = unit ? *unit : "1";
  double per_percent = 0;
  if (u == "1") per_percent = 0.01;
  else if (u == "%") per_percent = 1.0;
  else return refuse(who + " commands in '" + u + "'; --pwm needs a PWM driver (unit 1 or %)");
  double value = o.pwm_percent * per_percent;
  const std::string limits = "[" + pct(lo / per_percent) + ", " + pct(hi / per_percent) + "]";
  if (value < lo || value > hi) {
    if (!o.clamp)
      return refuse("--pwm " + pct(o.pwm_percent) + " is beyond the limits " + limits + " of " + who +
                    "; refused, nothing was sent (--clamp jogs at the limit instead)");
    value = std::clamp(value, lo, hi);
    std::fprintf(stderr, "jog: --pwm %s is beyond the limits %s of %s: clamped to %s\n", pct(o.pwm_percent).c_str(),
                 limits.c_str(), who.c_str(), pct(value / per_percent).c_str());
  }
  double watchdog = 0;
  std::string safety = "limits " + limits;
  if (number_of(d, "watchdog_timeout", watchdog)) {
    char b[64];
    std::snprintf(b, sizeof b, ", board watchdog %g ms", watchdog * 1e3);
    safety += b;
  }
  std::fprintf(stderr, "jog: channel %d at %+g %% for %g s, then 0 for %g s, through %s (%s)\n", o.channel,
               value / per_percent, window, o.tail_s, who.c_str(), safety.c_str());

  RunOptions r;
  r.graph_file = graph;
  r.variants = o.variants;
  r.sets = o.sets;
  for (const std::string& s : {"channel=" + std::to_string(o.channel), "value=" + num(value), std::string("values=[]"),
                               std::string("start_time=0"), "duration=" + num(window)})
    r.sets.push_back(o.node + "." + s);
  r.duration_s = std::round((window + o.tail_s) * 1e6) * 1e-6;  // whole microseconds: "0.35 s", not 0.35000000000000003
  r.record_dir = o.record_dir;
  r.domain = o.domain;
  r.realtime_fifo = o.fifo;
  r.progress = o.progress;
  r.command_line = command_line;
  RunReport rep = run_graph(r);
  realtime = !rep.groups.empty() && rep.groups.front().jitter_max_us > 0;
  return rep;
}

}  // namespace servoflow::tools
