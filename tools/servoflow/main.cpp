// servoflow: run, check, inspect and draw dataflow graphs.
// Exit codes: 0 success, 1 graph or runtime error, 2 usage error.

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "board_emu.hpp"
#include "cli_checks.hpp"
#include "compare_command.hpp"
#include "experiment_runner.hpp"
#include "fit_command.hpp"
#include "jog_command.hpp"
#include "plot.hpp"
#include "replay_command.hpp"
#include "tune.hpp"
#include "servoflow/monitor.hpp"
#include "servoflow/network.hpp"
#include "servoflow/runner.hpp"

namespace {

void add_graph_options(CLI::App* cmd, servoflow::GraphOptions& o) {
  cmd->add_option("graph", o.graph_file, "graph YAML file")->required()->check(CLI::ExistingFile);
  cmd->add_option("--variant,-V", o.variants, "apply a named variant of the graph (repeatable, in order)");
  cmd->add_option("--set,-s", o.sets, "override a parameter: node.param=value (YAML value; repeatable); "
                                      "also clock.period=1ms, clock.duration=5s, clock.mode=realtime");
}

using servoflow::tools::domain_range;
using servoflow::tools::in_existing_folder;
using servoflow::tools::non_negative;
using servoflow::tools::positive;
using servoflow::tools::whole_in;

void print_report(const servoflow::RunReport& r, bool realtime) {
  double rtf = r.wall_s > 0 ? r.simulated_s / r.wall_s : 0;
  long long skipped = 0;
  for (const auto& g : r.groups) skipped += g.skipped;
  char longest[64];
  std::snprintf(longest, sizeof longest, "%.1f ms", r.longest_gap_ms);
  const std::string skips = skipped > 0 ? "; " + std::to_string(skipped) + " ticks skipped (the loop fell behind; longest " +
                                              "stall " + longest + ")"
                                        : "";
  std::fprintf(stderr, "run: %s; %.3f s simulated in %.3f s wall (%.1fx real time)%s\n", r.message.c_str(), r.simulated_s,
               r.wall_s, rtf, skips.c_str());
  if (!realtime) return;
  std::fprintf(stderr, "  %10s %10s %9s %12s %12s %12s %9s\n", "group", "ticks", "overruns", "jitter mean", "jitter p99",
               "jitter max", "skipped");
  for (const auto& g : r.groups)
    std::fprintf(stderr, "  %7.0f Hz %10lld %9lld %9.1f us %9.1f us %9.1f us %9lld\n", g.rate_hz,
                 static_cast<long long>(g.ticks), static_cast<long long>(g.overruns), g.jitter_mean_us,
                 g.jitter_p99_us, g.jitter_max_us, static_cast<long long>(g.skipped));
}

// A monitor that cannot join the domain (credentials refused, an unsupported combination, a
// file it cannot write) says why and exits 1 instead of aborting on the exception.
template <class F> int reported(F&& verb) {
  try {
    return verb();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return servoflow::kExitError;
  }
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("servoflow"));
  spdlog::set_pattern("%^[%l]%$ %v");

  // Named here, not from argv[0], so that --help reads the same from any path (docs/cli.md).
  CLI::App app{"servoflow: component dataflow for model-based motor control.\n"
               "Blocks are plugins, edges are Fast DDS topics, graphs are YAML files.",
               "servoflow"};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "help for every command");
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "debug | info | warn | error")
      ->check(CLI::IsMember({"debug", "info", "warn", "error"}));

  servoflow::RunOptions run;
  auto* run_cmd = app.add_subcommand("run", "run a graph (lockstep simulation or realtime)");
  add_graph_options(run_cmd, run);
  run_cmd->add_option("--process,-p", run.process, "run only this process's nodes (see the graph's processes map)");
  run_cmd->add_option("--record,-r", run.record_dir, "write the recording (see --format) and run.yaml into this folder");
  auto* run_record = run_cmd->get_option("--record");
  run_cmd->add_option("--format", run.record_format, "recording format: csv (one file per topic) | mcap (run.mcap)")
      ->check(CLI::IsMember({"csv", "mcap"}))
      ->needs(run_record);
  run_cmd->add_option("--record-topic", run.record_topics, "record only these topics (repeatable)");
  run_cmd->add_option("--mode", run.mode, "override clock.mode")->check(CLI::IsMember({"lockstep", "realtime"}));
  run_cmd->add_option("--duration", run.duration_s, "override clock.duration, seconds")->check(positive("seconds"));
  run_cmd->add_option("--domain", run.domain, "DDS domain id 0..232 (default: the graph's, else 0)")
      ->check(domain_range());
  run_cmd->add_option("--discovery-server", run.discovery_servers,
                      "IPv4[:PORT] of a discovery server (servoflow discovery) instead of multicast (repeatable; "
                      "default: the graph's discovery: key)")
      ->allow_extra_args(false);
  run_cmd->add_option("--security", run.security_dir,
                      "DDS Security with the credentials of `servoflow security init` in this folder (identity: the "
                      "--process, or 'all'; default: the graph's security: key)");
  run_cmd->add_flag("--no-progress", [&](std::int64_t) { run.progress = false; }, "no progress line");
  run_cmd->add_flag("--fifo", run.realtime_fifo, "realtime: SCHED_FIFO priority 80 for the executor thread");
  run_cmd->add_flag("--mlock", run.lock_memory, "realtime: lock all memory (mlockall)");
  run_cmd->add_option("--cpu", run.cpu, "pin to this CPU: realtime, the executor thread; lockstep, the whole process "
                                        "(processes of one graph on one host: give them the same CPU)")
      ->check(whole_in(0, 1023, "a CPU number"));

  servoflow::GraphOptions check;
  auto* check_cmd = app.add_subcommand("check", "load and validate a graph without running it");
  add_graph_options(check_cmd, check);

  std::string plugin_name;
  auto* plugins_cmd = app.add_subcommand("plugins", "list plugins and their blocks; with NAME, its ports and parameters");
  plugins_cmd->add_option("name", plugin_name, "a block name (control.pid) or a library name (control)");
  bool plugins_markdown = false;
  plugins_cmd->add_flag("--markdown", plugins_markdown, "every block's ports and parameters as Markdown (docs/blocks.md)");

  servoflow::GraphOptions dot;
  std::string dot_out;
  bool dot_flag = false;
  auto* version_cmd = app.add_subcommand("version", "versions (runtime, plugin SDK, ABI) and where plugins, the view "
                                                      "page and the graphs are found");
  app.set_version_flag("--version", std::string("servoflow ") + servoflow::runtime_info().version);

  auto* graph_cmd = app.add_subcommand("graph", "print a graph's nodes and topics");
  add_graph_options(graph_cmd, dot);
  graph_cmd->add_flag("--dot", dot_flag, "Graphviz output (the default and only format)");
  graph_cmd->add_option("--out,-o", dot_out, "write to this file instead of stdout")->check(in_existing_folder());

  // Monitoring: any graph on the domain, from another terminal or host.
  auto add_domain = [](CLI::App* cmd, servoflow::MonitorOptions& o) {
    cmd->add_option("--domain,-d", o.domain, "DDS domain id 0..232")->check(domain_range());
    cmd->add_option("--discovery-server", o.discovery_servers, "IPv4[:PORT] of a discovery server instead of multicast")
        ->allow_extra_args(false);
    cmd->add_option("--security", o.security_dir, "join a secured graph with the observer identity of this folder "
                                                  "(servoflow security init)");
    cmd->add_option("--discovery", o.discovery_s, "seconds to wait for discovery")->check(positive("seconds"));
    cmd->add_option("--nice", o.nice, "run at this nice value, so the graph's loop gets the CPU first")
        ->check(CLI::Range(0, 19));
  };
  servoflow::MonitorOptions topics;
  double measure_s = 1.0;
  auto* topics_cmd = app.add_subcommand("topics", "list the servoflow topics on a domain: type, writers, readers, rate");
  add_domain(topics_cmd, topics);
  topics_cmd->add_option("--measure", measure_s, "seconds over which rates are measured")->check(positive("seconds"));

  servoflow::EchoOptions echo;
  auto* echo_cmd = app.add_subcommand("echo", "print samples of a topic (type found by discovery)");
  add_domain(echo_cmd, echo);
  echo_cmd->add_option("topic", echo.topic, "topic, e.g. /motor/plant_state")->required();
  echo_cmd->add_option("-n,--count", echo.count, "stop after N samples (default: until Ctrl-C)")
      ->check(whole_in(1, 1000000000, "a number of samples"));
  echo_cmd->add_option("--field,-f", echo.field, "print only 't value' of one field, e.g. position.1");
  echo_cmd->add_flag("--json", echo.json, "JSON lines");

  servoflow::HzOptions hz;
  auto* hz_cmd = app.add_subcommand("hz", "rate, period, jitter and latency of a topic");
  add_domain(hz_cmd, hz);
  hz_cmd->add_option("topic", hz.topic, "topic")->required();
  hz_cmd->add_option("--window,-w", hz.window_s, "seconds per report")->check(positive("seconds"));
  hz_cmd->add_flag("--repeat", hz.repeat, "keep reporting every window until Ctrl-C");

  servoflow::RecordOptions rec;
  auto* record_cmd = app.add_subcommand("record", "record topics of a running graph (the layout of run --record)");
  add_domain(record_cmd, rec);
  record_cmd->add_option("topics", rec.topics, "topics to record");
  record_cmd->add_flag("--all,-a", rec.all, "every servoflow topic with a writer");
  record_cmd->add_option("--out,-o", rec.out_dir, "output folder")->required();
  record_cmd->add_option("--format", rec.format, "recording format: csv (one file per topic) | mcap (run.mcap)")
      ->check(CLI::IsMember({"csv", "mcap"}));
  record_cmd->add_option("--duration", rec.duration_s, "stop after this many seconds (default: Ctrl-C)")
      ->check(positive("seconds"));

  servoflow::ExperimentOptions exp;
  auto* exp_cmd = app.add_subcommand(
      "experiment", "run every run of an experiment file, compute its metrics, write summary.csv, summary.md and plots");
  exp_cmd->add_option("file", exp.file, "experiment YAML file (docs/experiments.md)")->required()->check(CLI::ExistingFile);
  exp_cmd->add_option("--out,-o", exp.out_dir, "output folder: runs/<run>/ recordings, summary.csv, summary.md, <plot>.png")
      ->required();
  exp_cmd->add_option("--jobs,-j", exp.jobs, "runs at a time (default: the number of cores)")
      ->check(whole_in(1, 256, "a number of runs at a time"));
  exp_cmd->add_option("--domain", exp.domain,
                      "first DDS domain id (process executor, --observe): concurrent runs use domain .. domain+jobs-1 (default 0)")
      ->check(domain_range());
  // One value per flag, so `--set a=1 FILE` does not take FILE for a second override.
  exp_cmd->add_option("--set,-s", exp.sets, "override for every run, after the file's own: node.param=value (repeatable)")
      ->allow_extra_args(false);
  exp_cmd->add_option("--run", exp.only, "make only this run (repeatable; default: all)")->allow_extra_args(false);
  exp_cmd->add_flag("--keep-going,-k", exp.keep_going,
                    "exit 0 even when some runs failed (they still run to the end and are marked failed in the summary)");
  exp_cmd->add_flag("--no-progress", [&](std::int64_t) { exp.progress = false; }, "no progress line");
  exp_cmd->add_option("--executor,-e", exp.executor,
                      "local: batch workers, --jobs of them, each making run after run in one process (default); process: "
                      "one `servoflow run` per run; slurm: a Slurm job array of batch workers")
      ->check(CLI::IsMember({"local", "process", "slurm"}));
  exp_cmd->add_option("--partition", exp.partition, "slurm: the partition (sbatch --partition)");
  exp_cmd->add_option("--batch", exp.batch, "slurm: runs per array task (default 25)")
      ->check(whole_in(1, 1000000, "a number of runs per task"));
  exp_cmd->add_option("--poll", exp.poll_s, "slurm: seconds between looks at the queue (default 2)")
      ->check(positive("seconds"));
  exp_cmd->add_flag("--resume", exp.resume,
                    "keep the runs that have a result made with today's settings (failed ones too) and make the others");
  exp_cmd->add_option("--samples", exp.samples,
                      "make only the first N Monte Carlo samples of the study (the same values as in the full study)")
      ->check(whole_in(1, 100000000, "a number of samples"));
  exp_cmd->add_flag("--retry-failed", exp.retry_failed, "with --resume: make the failed runs again as well");
  exp_cmd->add_option("--recordings", exp.recordings,
                      "which runs keep their CSVs: all | failed | none (default: the file's recordings:, else all, or "
                      "failed for a study)")
      ->check(CLI::IsMember({"all", "failed", "none"}));
  exp_cmd->add_flag("--observe", exp.observe,
                    "local: batched runs publish on DDS (worker i on --domain + i) for servoflow view, echo, record");
  exp_cmd->add_flag("--worker", exp.worker, "internal: be a batch worker (run names on stdin)")->group("");

  servoflow::plot::PlotOptions plot;
  auto* plot_cmd = app.add_subcommand("plot", "plot recorded topics (servoflow run --record DIR) to a PNG or SVG file");
  plot_cmd->add_option("dirs", plot.dirs, "recording folder(s); with several, one line per folder, named after it")
      ->required()
      ->check(CLI::ExistingDirectory);
  plot_cmd->add_option("--out,-o", plot.out, "output file, .png or .svg")->required()->check(in_existing_folder());
  plot_cmd->add_option("--topics,-t", plot.topics, "topics to plot (default: every recorded topic)");
  plot_cmd->add_option("--fields,-f", plot.fields, "fields to plot, e.g. position.0 value.1 (default: all)");
  plot_cmd->add_option("--xy", plot.xy, "x_field,y_field: a path plot (e.g. pose.0,pose.2 for x-z) instead of time plots");
  plot_cmd->add_option("--error", plot.error_reference, "plot REFERENCE - topic (same field names), joined by time stamp");
  plot_cmd->add_option("--reference", plot.reference, "also draw this topic's same fields dashed (from the first folder)");
  plot_cmd->add_option("--title", plot.title, "plot title (default: the topics)");
  plot_cmd->add_option("--ylabel", plot.ylabel, "y axis text (default: the fields)");
  plot_cmd->add_option("--unit", plot.unit, "unit of the plotted values, shown on the axis as [unit]");
  plot_cmd->add_option("--from", plot.from, "start of the time window, s")->check(non_negative("seconds"));
  plot_cmd->add_option("--to", plot.to, "end of the time window, s")->check(positive("seconds"));
  servoflow::tools::FitOptions fit;
  auto* fit_cmd = servoflow::tools::add_fit_command(app, fit);

  servoflow::tools::CompareCommandOptions compare;
  auto* compare_cmd = servoflow::tools::add_compare_command(app, compare);

  servoflow::tools::ReplayCommandOptions replay;
  auto* replay_cmd = servoflow::tools::add_replay_command(app, replay);

  servoflow::TuneOptions tune;
  auto* tune_cmd = app.add_subcommand(
      "tune",
      "Ziegler-Nichols tuning of one PID loop of a graph (lockstep, in this process): ultimate gain by raising kp, a "
      "relay experiment, the open-loop reaction curve; prints the gains of each method side by side in the node's units");
  tune_cmd->footer(
      "The loop node is a control.pid or control.dual_pid (for the latter, Eq. 18's speed loop: --loop NODE or "
      "NODE.speed; its torque PID is off in every run). --channel picks the channel that is analysed (0-based, as "
      "the recorded fields position.0, ...); every channel of the node gets the same kp; the relay acts on the analysed channel only. Each run is the "
      "graph's clock.duration unless --duration. --out DIR keeps every run's recording in DIR/runs/, writes "
      "DIR/tune.md and ultimate.png, relay.png, reaction.png.");
  tune_cmd->add_option("graph", tune.graph, "graph YAML file")->required()->check(CLI::ExistingFile);
  tune_cmd->add_option("--loop,-l", tune.loop, "the PID node to tune (NODE, or NODE.speed for a control.dual_pid)")
      ->required();
  tune_cmd->add_option("--variant,-V", tune.variants, "apply a named variant of the graph (repeatable, in order)");
  tune_cmd->add_option("--set,-s", tune.sets, "override a parameter for every run: node.param=value (repeatable)")
      ->allow_extra_args(false);
  tune_cmd->add_option("--method,-m", tune.method, "ultimate | relay | reaction | all")
      ->check(CLI::IsMember({"ultimate", "relay", "reaction", "all"}));
  tune_cmd->add_option("--channel,-c", tune.channel, "channel analysed (0-based)")->check(whole_in(0, 1023, "a channel"));
  tune_cmd->add_option("--out,-o", tune.out_dir, "write tune.md, plots and every run's recording here");
  tune_cmd->add_option("--domain", tune.domain, "DDS domain id of the runs (default: the graph's)")->check(domain_range());
  tune_cmd->add_option("--duration", tune.duration_s, "seconds per closed-loop run (default: clock.duration)")
      ->check(positive("seconds"));
  tune_cmd->add_option("--reaction-duration", tune.reaction_duration_s, "seconds of the open-loop run (default: --duration)")
      ->check(positive("seconds"));
  tune_cmd->add_option("--from", tune.from_s, "oscillations are analysed from this time on, s")->check(non_negative("seconds"));
  tune_cmd->add_option("--kp-start", tune.kp_start, "first kp of the search (default: the node's kp)")->check(positive("a gain"));
  tune_cmd->add_option("--kp-min", tune.kp_min, "lowest kp tried (default: start / 1000)")->check(positive("a gain"));
  tune_cmd->add_option("--kp-max", tune.kp_max, "highest kp tried (default: start * 1000)")->check(positive("a gain"));
  tune_cmd->add_option("--min-amplitude", tune.min_amplitude,
                       "error oscillations smaller than this (input unit) count as noise (default: 5 quanta of the measured signal)")
      ->check(positive("an amplitude"));
  tune_cmd->add_option("--tolerance", tune.tolerance, "stop bisecting when kp_unstable / kp_stable - 1 <= this")
      ->check(positive("a ratio"));
  tune_cmd->add_option("--max-runs", tune.max_runs, "most runs of the kp search")->check(whole_in(1, 10000, "a number of runs"));
  tune_cmd->add_option("--relay-amplitude", tune.relay_amplitude,
                       "relay half-swing d, output unit (default: 10 % of the larger output limit)")
      ->check(positive("an amplitude"));
  tune_cmd->add_option("--relay-hysteresis", tune.relay_hysteresis, "relay hysteresis band, input unit (default 0)")
      ->check(non_negative("a band"));
  tune_cmd->add_flag("--relay-all", tune.relay_all, "relay on every channel of the node (default: the analysed channel only)");
  tune_cmd->add_option("--step", tune.step, "reaction-curve step, output unit (default: 20 % of the larger output limit)")
      ->check(positive("a step"));
  tune_cmd->add_option("--step-time", tune.step_time, "when the step is applied, s (default: 10 % of the run)")
      ->check(non_negative("seconds"));
  tune_cmd->add_flag("--no-progress", [&](std::int64_t) { tune.progress = false; }, "no progress line");

  servoflow::tools::BoardEmuOptions emu;
  auto* emu_cmd = servoflow::tools::add_board_emu_command(app, emu);

  servoflow::tools::JogOptions jog;
  auto* jog_cmd = servoflow::tools::add_jog_command(app, jog);

  servoflow::ViewOptions view;
  auto* view_cmd = app.add_subcommand("view", "web page on this machine: the graphs on a domain and live plots of topics");
  add_domain(view_cmd, view);
  view_cmd->add_option("--port", view.port, "HTTP port (0: any free one; the URL is printed)")->check(CLI::Range(0, 65535));
  view_cmd->add_option("--bind", view.bind, "listen address (default loopback only: the page has no authentication)");
  view_cmd->add_option("--window", view.window_s, "seconds kept per topic and plotted")->check(CLI::Range(0.1, 3600.0));
  view_cmd->add_option("--watch", view.watch, "topics not plotted are read: survey (1 s in 10: rates, nodes), all, plotted (never)")
      ->check(CLI::IsMember({"survey", "all", "plotted"}));
  view_cmd->add_option("--assets", view.assets_dir, "folder with index.html, view.js and uPlot (default: build or install tree)");

  servoflow::BridgeOptions bridge;
  double bridge_queue_mb = 4;
  auto* bridge_cmd = app.add_subcommand("bridge", "Foxglove WebSocket bridge: Foxglove or Lichtblick shows the live topics "
                                                 "of a domain (docs/monitoring.md)");
  add_domain(bridge_cmd, bridge);
  bridge_cmd->add_option("--port", bridge.port, "WebSocket port (default 8765, Foxglove's; 0: any free one, printed)")
      ->check(CLI::Range(0, 65535));
  bridge_cmd->add_option("--bind", bridge.bind, "listen address (default loopback only: the protocol has no "
                                                "authentication)");
  bridge_cmd->add_option("--queue-mb", bridge_queue_mb, "per-client send buffer in MB; a slow client loses what "
                                                        "exceeds it (default 4)")
      ->check(positive("MB"));

  servoflow::DiscoveryServerOptions ds;
  auto* ds_cmd = app.add_subcommand("discovery", "a Fast DDS discovery server: graphs on hosts that multicast does not "
                                                 "reach find each other through it (run/monitors: --discovery-server)");
  ds_cmd->add_option("--listen,-l", ds.listen, "IPv4[:PORT] to listen on, an address of this host (PORT default 11811)")
      ->required();
  ds_cmd->add_option("--id", ds.id, "server id 0..255 (the GUID prefix `fastdds discovery -i ID` uses)");

  auto* sec_cmd = app.add_subcommand("security", "DDS Security credentials of a graph");
  sec_cmd->require_subcommand(1);
  servoflow::SecurityInitOptions sec;
  auto* sec_init = sec_cmd->add_subcommand(
      "init", "make a CA, one identity per process of the graph plus 'all' and 'observer', the governance and "
              "per-process permissions (publish what its nodes write, subscribe what they read), all signed");
  sec_init->add_option("dir", sec.dir, "output folder (an existing CA in it is kept)")->required();
  sec_init->add_option("--graph,-g", sec.graph_file, "graph YAML file")->required()->check(CLI::ExistingFile);
  sec_init->add_option("--variant,-V", sec.variants, "apply a named variant of the graph (repeatable, in order)");
  sec_init->add_option("--set,-s", sec.sets, "override as in run (e.g. a variant's processes)")->allow_extra_args(false);
  sec_init->add_option("--days", sec.days, "validity of the identities, days")->check(CLI::Range(1, 36500));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = app.exit(e);
    return rc == 0 ? 0 : servoflow::kExitUsage;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));

  if (*run_cmd) {
    std::string cl;
    for (int i = 0; i < argc; ++i) cl += (i ? " " : "") + std::string(argv[i]);
    run.command_line = cl;
    servoflow::RunReport r = servoflow::run_graph(run);
    if (r.exit_code != servoflow::kExitOk && r.wall_s == 0) {
      std::fputs(r.message.c_str(), stderr);
      if (!r.message.empty() && r.message.back() != '\n') std::fputc('\n', stderr);
      return r.exit_code;
    }
    print_report(r, run.mode == "realtime" || (!r.groups.empty() && r.groups[0].jitter_max_us > 0));
    return r.exit_code;
  }
  if (*check_cmd) return servoflow::check_graph(check);
  if (*ds_cmd) return servoflow::run_discovery_server(ds);
  if (*sec_init) return servoflow::security_init(sec);
  if (*topics_cmd) return reported([&] { return servoflow::print_topics(topics, measure_s); });
  if (*echo_cmd) return reported([&] { return servoflow::echo_topic(echo); });
  if (*hz_cmd) return reported([&] { return servoflow::hz_topic(hz); });
  if (*view_cmd) return reported([&] { return servoflow::view_graphs(view); });
  if (*bridge_cmd) {
    bridge.client_queue_bytes = static_cast<std::size_t>(bridge_queue_mb * (1 << 20));
    return reported([&] { return servoflow::bridge_topics(bridge); });
  }
  if (*record_cmd) {
    if (rec.topics.empty() == !rec.all) {
      std::fprintf(stderr, "record: give topics or --all (not both)\n");
      return servoflow::kExitUsage;
    }
    std::string cl;
    for (int i = 0; i < argc; ++i) cl += (i ? " " : "") + std::string(argv[i]);
    rec.command_line = cl;
    return reported([&] { return servoflow::record_topics(rec); });
  }
  if (*emu_cmd) return servoflow::tools::run_board_emu(emu);
  if (*jog_cmd) {
    std::string cl;
    for (int i = 0; i < argc; ++i) cl += (i ? " " : "") + std::string(argv[i]);
    bool realtime = false;
    servoflow::RunReport r = servoflow::tools::run_jog(jog, cl, realtime);
    if (r.exit_code != servoflow::kExitOk && r.wall_s == 0) {
      std::fputs(r.message.c_str(), stderr);
      if (!r.message.empty() && r.message.back() != '\n') std::fputc('\n', stderr);
      return r.exit_code;
    }
    print_report(r, realtime);
    return r.exit_code;
  }
  if (*plugins_cmd) {
    if (plugins_markdown && !plugin_name.empty()) {
      std::fprintf(stderr, "plugins: --markdown prints every block; give no NAME\n");
      return servoflow::kExitUsage;
    }
    return plugins_markdown ? servoflow::print_plugins_markdown() : servoflow::print_plugins(plugin_name);
  }
  if (*version_cmd) return servoflow::print_version();
  if (*graph_cmd) return servoflow::print_graph_dot(dot, dot_out);
  if (*exp_cmd) return servoflow::run_experiment(exp);
  if (*tune_cmd) return servoflow::tune_loop(tune);
  if (*plot_cmd) return servoflow::plot::plot_recordings(plot);
  if (*fit_cmd) return servoflow::tools::run_fit(fit);
  if (*compare_cmd) return servoflow::tools::run_compare(compare);
  if (*replay_cmd) {
    std::string cl;
    for (int i = 0; i < argc; ++i) cl += (i ? " " : "") + std::string(argv[i]);
    return servoflow::tools::run_replay(replay, cl);
  }
  return servoflow::kExitUsage;
}
