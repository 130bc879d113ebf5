#include "replay_command.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>

#include "cli_checks.hpp"
#include "servoflow/runner.hpp"

namespace servoflow::tools {

namespace {

// A YAML double-quoted scalar (paths and node names may hold anything).
std::string quoted(const std::string& v) {
  std::string s = "\"";
  for (char c : v) s += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
  return s + "\"";
}

std::string yaml_list(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quoted(v[i]);
  return s + "]";
}

}  // namespace

CLI::App* add_replay_command(CLI::App& app, ReplayCommandOptions& o) {
  auto* c = app.add_subcommand("replay", "run a graph in lockstep with some nodes replaced by their recorded outputs "
                                         "(a new controller or estimator against recorded data)");
  c->footer(
      "Each --replace NODE stays in the graph (its ports type its topics) but is neither activated nor stepped: every "
      "topic it writes is published from RECORDING (a run --record folder, or an .mcap) at its recorded stamp and seq, "
      "in its place in the schedule. The other nodes run as usual, with --variant and --set applied. Open loop: what a "
      "replaced node reads from the running nodes does not change what it outputs, so replacing the plant (or a real "
      "rig's driver and estimator) feeds the recorded measurements whatever a changed controller now commands; it "
      "does not re-simulate the rig. A lockstep recording replayed through the unchanged graph is reproduced byte for "
      "byte. Compare the result with: servoflow compare RECORDING DIR.");
  c->add_option("recording", o.recording, "recording folder (run --record) or .mcap file")->required()->check(CLI::ExistingPath);
  c->add_option("graph", o.graph, "graph YAML file the recording was made with")->required()->check(CLI::ExistingFile);
  c->add_option("--replace,-R", o.replace, "a node whose outputs come from the recording (repeatable)")->allow_extra_args(false);
  c->add_option("--variant,-V", o.variants, "apply a named variant of the graph (repeatable, in order)")->allow_extra_args(false);
  c->add_option("--overlay", o.overlays,
                "a variant body as YAML, applied after --variant (repeatable): e.g. a second estimator, \"{nodes: {alt: "
                "{plugin: estimator.encoder, inputs: {sensors: /motor/sensors}, outputs: {estimate: /motor/estimate_alt}}}}\" "
                "(plus processes: when the graph has a processes map)")
      ->allow_extra_args(false);
  c->add_option("--set,-s", o.sets, "override a parameter: node.param=value (repeatable; also clock.duration=...)")
      ->allow_extra_args(false);
  c->add_option("--record,-r", o.record_dir, "write one CSV per topic and run.yaml into this folder");
  c->add_option("--record-topic", o.record_topics, "record only these topics (repeatable)")->allow_extra_args(false);
  c->add_option("--domain", o.domain, "also publish on this DDS domain, for view, echo, record (default: no DDS)")
      ->check(domain_range());
  c->add_flag("--no-progress", [&o](std::int64_t) { o.progress = false; }, "no progress line");
  return c;
}

int run_replay(const ReplayCommandOptions& o, const std::string& command_line) {
  RunOptions r;
  r.graph_file = o.graph;
  r.variants = o.variants;
  r.overlays = o.overlays;
  r.sets = o.sets;
  r.record_dir = o.record_dir;
  r.record_topics = o.record_topics;
  r.mode = "lockstep";
  r.domain = o.domain;
  r.dds = o.domain >= 0;
  r.progress = o.progress;
  r.command_line = command_line;
  r.replay_recording = o.recording;
  r.replay_nodes = o.replace;
  r.run_yaml_extra = "replay:\n  recording: " + quoted(o.recording) + "\n  replaced: " + yaml_list(o.replace) + "\n";
  const RunReport rep = run_graph(r);
  if (rep.exit_code != kExitOk && rep.wall_s == 0) {
    std::fprintf(stderr, "error: %s%s", rep.message.c_str(), !rep.message.empty() && rep.message.back() == '\n' ? "" : "\n");
    return rep.exit_code;
  }
  const double rtf = rep.wall_s > 0 ? rep.simulated_s / rep.wall_s : 0;
  std::fprintf(stderr, "replay: %s; %.3f s replayed in %.3f s wall (%.1fx real time)\n", rep.message.c_str(), rep.simulated_s,
               rep.wall_s, rtf);
  if (!o.record_dir.empty() && rep.exit_code == kExitOk)
    std::fprintf(stderr, "replay: compare with: servoflow compare %s %s\n", o.recording.c_str(), o.record_dir.c_str());
  return rep.exit_code;
}

}  // namespace servoflow::tools
